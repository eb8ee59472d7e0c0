// The timeline under the view: keys as diamonds (select, drag to move, Delete), the
// playhead (click to scrub), double-click to key the current pose at a frame.
export class Timeline {
  constructor(root, send, panel) {
    this.send = send; this.panel = panel; this.s = null;
    this.canvas = root.querySelector("#tl-canvas"); this.ctx = this.canvas.getContext("2d");
    this.info = root.querySelector("#tl-info");
    this.frameBox = root.querySelector("#tl-frame"); this.fps = root.querySelector("#tl-fps"); this.loop = root.querySelector("#tl-loop");
    panel.boxes["tl-frame"] = this.frameBox; panel.errs["tl-frame"] = this.info;
    root.querySelector("#tl-key").onclick = () => this.send({ t: "key_insert", frame: this.s?.frame || 1, field: "tl-frame" });
    root.querySelector("#tl-del").onclick = () => this.deleteSelected();
    root.querySelector("#tl-play").onclick = () => this.send({ t: "play", fps: Number(this.fps.value), loop: this.loop.checked, field: "tl-frame" });
    root.querySelector("#tl-stop").onclick = () => this.send({ t: "stop" });
    this.frameBox.addEventListener("change", () => this.send({ t: "frame", k: this.frameBox.value, field: "tl-frame" }));
    const c = this.canvas;
    c.addEventListener("pointerdown", (e) => this.down(e));
    c.addEventListener("pointermove", (e) => this.move(e));
    c.addEventListener("pointerup", (e) => this.up(e));
    c.addEventListener("dblclick", (e) => this.send({ t: "key_insert", frame: Math.max(1, this.frameAt(e)), field: "tl-frame" }));
    this.resize();
  }

  resize() { this.canvas.width = this.canvas.clientWidth || 800; this.draw(); }
  span() { const n = this.s ? Math.max(this.s.n_frames - 1, this.s.frame) : 0; return Math.max(24, Math.ceil(n * 1.08)); }
  x(f) { return 12 + (f / this.span()) * (this.canvas.width - 24); }
  frameAt(e) {
    const r = this.canvas.getBoundingClientRect();
    return Math.max(0, Math.round(((e.clientX - r.left - 12) / (this.canvas.width - 24)) * this.span()));
  }
  keyAt(e) {
    if (!this.s) return null;
    const r = this.canvas.getBoundingClientRect(), x = e.clientX - r.left;
    let best = null, bd = 7;
    this.s.keys.forEach((k, i) => { const d = Math.abs(this.x(k.frame) - x); if (d <= bd) { bd = d; best = i; } });
    return best;
  }
  down(e) {
    this.canvas.setPointerCapture(e.pointerId);
    const i = this.keyAt(e);
    this.drag = i == null ? { scrub: true } : { index: i, from: this.s.keys[i].frame, to: this.s.keys[i].frame };
    if (i != null) this.send({ t: "key_select", index: i });
    else this.send({ t: "frame", k: this.frameAt(e), field: "tl-frame" });
  }
  move(e) {
    if (!this.drag) {
      const i = this.keyAt(e);
      this.info.textContent = i == null ? this.summary() : `key ${i + 1} at frame ${this.s.keys[i].frame}: ${this.s.keys[i].pose}`;
      return;
    }
    if (this.drag.scrub) { this.send({ t: "frame", k: this.frameAt(e), field: "tl-frame" }); return; }
    this.drag.to = Math.max(1, this.frameAt(e)); this.draw();
  }
  up(e) {
    const d = this.drag; this.drag = null;
    if (d && d.index != null && d.to !== d.from) this.send({ t: "key_move", index: d.index, frame: d.to, field: "tl-frame" });
    this.draw();
  }
  deleteSelected() { if (this.s?.key_selected != null) this.send({ t: "key_delete", index: this.s.key_selected }); }
  summary() { return this.s ? `${this.s.keys.length} keys, ${this.s.n_frames} frames${this.s.playing ? ", playing" : ""}` : ""; }

  show(s) {
    this.s = s;
    if (document.activeElement !== this.frameBox) this.frameBox.value = s.frame;
    this.loop.checked = s.loop;
    if (!this.drag) this.info.textContent = this.summary();
    this.draw();
  }

  draw() {
    const c = this.ctx, W = this.canvas.width, H = this.canvas.height;
    c.fillStyle = "#1b1d21"; c.fillRect(0, 0, W, H);
    if (!this.s) return;
    const span = this.span(), step = Math.pow(10, Math.max(0, Math.floor(Math.log10(span / 8))));
    c.fillStyle = "#777"; c.font = "10px system-ui"; c.strokeStyle = "#3a3d44";
    for (let f = 0; f <= span; f += step) {
      const x = this.x(f); c.beginPath(); c.moveTo(x, 0); c.lineTo(x, f % (5 * step) ? 6 : 12); c.stroke();
      if (f % (5 * step) === 0) c.fillText(String(f), x + 2, 11);
    }
    c.fillStyle = "#2f3a4a"; c.fillRect(this.x(0), 18, this.x(this.s.n_frames - 1) - this.x(0), 18);
    this.s.keys.forEach((k, i) => {
      const f = this.drag?.index === i ? this.drag.to : k.frame, x = this.x(f);
      c.fillStyle = i === this.s.key_selected ? "#ffcc44" : "#d8d8d8";
      c.beginPath(); c.moveTo(x, 19); c.lineTo(x + 6, 27); c.lineTo(x, 35); c.lineTo(x - 6, 27); c.closePath(); c.fill();
    });
    const px = this.x(this.s.frame); c.strokeStyle = "#ff5a5a"; c.beginPath(); c.moveTo(px, 14); c.lineTo(px, H); c.stroke();
  }
}
