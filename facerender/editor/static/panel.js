// The side panel: one page per tab. Inputs send what was typed; the server checks it and
// answers with the state, which every box then shows (a refused value shows its error
// beside the box, and the box the real value).
const h = (tag, attrs = {}, ...kids) => {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k.startsWith("on")) el.addEventListener(k.slice(2), v);
    else if (k === "class") el.className = v;
    else if (v !== undefined && v !== null && v !== false) el.setAttribute(k, v === true ? "" : v);
  }
  for (const kid of kids.flat()) el.append(kid instanceof Node ? kid : document.createTextNode(String(kid)));
  return el;
};
export { h };

const fmt = (z) => (Math.round(z * 1e4) / 1e4).toString();

export class Panel {
  constructor(tabsEl, pagesEl, send, cam) {
    this.tabsEl = tabsEl; this.pagesEl = pagesEl; this.send = send; this.cam = cam;
    this.pages = {}; this.boxes = {}; this.errs = {}; this.xray = false; this.onMode = () => {};
    this.status = document.getElementById("status"); this.tip = document.getElementById("tip");
  }

  tab(name, build) {
    const page = h("div", { class: "page", "data-tab": name });
    build(page);
    const b = h("button", { role: "tab", onclick: () => this.open(name) }, name);
    this.tabsEl.append(b); this.pagesEl.append(page); this.pages[name] = { page, b };
  }

  open(name) {
    for (const [n, { page, b }] of Object.entries(this.pages)) {
      page.hidden = n !== name; b.classList.toggle("on", n === name);
      b.setAttribute("aria-selected", n === name);
    }
  }

  // A text box whose value the state owns; Enter or leaving it sends what was typed.
  box(field, onsend, attrs = {}) {
    const input = h("input", { class: "num", "data-field": field, ...attrs });
    const go = () => {
      input.dataset.dirty = ""; input.classList.remove("bad");
      if (this.errs[field]) this.errs[field].textContent = "";
      onsend(input.value);
    };
    input.addEventListener("keydown", (e) => { if (e.key === "Enter") go(); });
    input.addEventListener("change", () => { if (input.dataset.dirty) go(); });  // Enter sent it already
    input.addEventListener("input", () => { input.dataset.dirty = "1"; });
    this.boxes[field] = input;
    return input;
  }

  err(field) { const e = h("span", { class: "err", "data-err": field }); this.errs[field] = e; return e; }

  build(hello) {
    this.hello = hello;
    this.tab("Zippers", (p) => {
      for (const au of hello.aus) {
        const sym = au.labels.length === 2
          ? h("label", { title: "symmetry: ON moves both sides together (the .au file says " + au.symmetry + ")" },
              h("input", { type: "checkbox", "data-sym": au.name, onchange: (e) => this.send({ t: "symmetry", au: au.name, on: e.target.checked }) }),
              "symmetry L=R")
          : h("span", { class: "about", title: "one zipper: a MEDIAL AU has no symmetry" }, "medial");
        const mute = h("button", { class: "toggle", "data-mute": au.name, title: "mute: hold this AU at 0 in the face shown",
          onclick: (e) => this.send({ t: "mute", au: au.name, on: !e.target.classList.contains("on") }) }, "M");
        const solo = h("button", { class: "toggle", "data-solo": au.name, title: "solo: show only the soloed AUs",
          onclick: (e) => this.send({ t: "solo", au: au.name, on: !e.target.classList.contains("on") }) }, "S");
        const rows = au.labels.map((lb) => {
          const slider = h("input", { type: "range", min: 0, max: au.zipmax, step: au.zipmax / 200, "data-slider": lb,
            oninput: (e) => this.send({ t: "set", key: lb, value: Number(e.target.value), field: lb }) });
          return h("div", { class: "zip" }, h("span", {}, lb), slider,
            this.box(lb, (v) => this.send({ t: "set", key: lb, value: v, field: lb }), { title: `length in [0, ${au.zipmax}]` }),
            this.err(lb));
        });
        p.append(h("div", { class: "au", style: `--c: ${au.color}`, "data-au": au.name },
          h("div", { class: "au-head" }, h("b", { title: au.about || au.name }, au.name),
            h("span", { class: "about", title: au.about }, au.about.replace(/^AU\d+ /, "")), sym, mute, solo), rows));
      }
      p.append(h("div", { class: "row" },
        h("button", { onclick: () => this.send({ t: "reset" }) }, "reset zippers"),
        h("button", { title: "copy the left side onto the right", onclick: () => this.send({ t: "mirror", to: "R" }) }, "mirror L\u2192R"),
        h("button", { title: "copy the right side onto the left", onclick: () => this.send({ t: "mirror", to: "L" }) }, "mirror R\u2192L")));
    });
    this.tab("Poses", (p) => {
      const name = h("input", { placeholder: "pose name", "data-field": "pose-name", maxlength: 40 });
      this.blendA = h("select", { "data-blend": "a", onchange: () => this.blend() });
      this.blendB = h("select", { "data-blend": "b", onchange: () => this.blend() });
      this.blendW = h("input", { type: "range", min: 0, max: 1, step: 0.01, value: 0, "data-blend": "w", oninput: () => this.blend() });
      this.poseList = h("div", { class: "poses" });
      this.presetRow = h("div", { class: "row" });
      p.append(h("h3", {}, "library"), h("div", { class: "row" }, name,
        h("button", { onclick: () => this.send({ t: "pose_save", name: name.value, field: "pose-name" }) }, "save pose")),
        this.err("pose-name"), this.poseList,
        h("h3", {}, "blend two poses"), h("div", { class: "row" }, this.blendA, this.blendB), h("div", { class: "row" }, this.blendW),
        h("h3", {}, "emotion presets"), this.presetRow,
        h("h3", {}, "library file"), this.fileRow("library (.json)", "poses.json", "library_save", "library_load"));
    });
    this.tab("Keys", (p) => {
      this.keyList = h("div", { class: "keys" });
      p.append(h("p", {}, "Keys sit on the timeline below: click one to select it and see its pose, drag it to move it, ",
        "double-click the timeline to key the current pose there. Frames between keys follow the thesis' cosine curve."),
        h("div", { class: "row" }, h("label", {}, "append after last, frames ",
          this.box("key-frames", (v) => this.send({ t: "key_append", frames: v, field: "key-frames" }), { value: 24 }))),
        this.err("key-frames"), this.keyList, h("h3", {}, "script"), this.fileRow("script (.scr)", "edit.scr", "script_save", "script_load"));
    });
    this.tab("Molder", (p) => {
      this.molderBox = h("input", { type: "checkbox", "data-field": "molder",
        onchange: (e) => { this.send({ t: "molder", on: e.target.checked }); } });
      this.xrayBox = h("input", { type: "checkbox", "data-field": "xray",
        onchange: (e) => { this.xray = e.target.checked; this.onMode(); } });
      this.molderText = h("div", {});
      p.append(h("div", { class: "row" }, h("label", {}, this.molderBox, "spline-molder mode")),
        h("div", { class: "row" }, h("label", { title: "see every control point through the skin; the zippers are hidden" }, this.xrayBox, "x-ray")),
        h("p", {}, "Press on a control point and drag: it moves in the plane parallel to the view, its depth held (thesis 4.3). Tied points move together."),
        this.molderText, h("h3", {}, "mask"), this.fileRow("mask (.spl)", "molded.spl", "mask_save", "mask_load"));
    });
    this.tab("AU editor", (p) => {
      const number = h("input", { class: "num", value: 30, "data-field": "au-number", title: "the FACS number" });
      const sym = h("select", { "data-field": "au-symmetry" }, ...["OFF", "ON", "MEDIAL"].map((v) => h("option", { value: v }, v)));
      const pick = h("select", { "data-field": "au-open" }, ...hello.aus.map((a) => h("option", { value: a.name }, a.name)));
      this.auMode = h("input", { type: "checkbox", "data-field": "au-mode", onchange: (e) => this.send({ t: "au_mode", on: e.target.checked }) });
      this.auInfo = h("div", { class: "au-info" });
      this.auMuscles = h("div", {});
      const fieldBox = (name, label) => h("label", {}, label + " ",
        this.box(`au-${name}`, (v) => this.send({ t: "au_set", name, value: v, field: `au-${name}` })));
      this.auPath = h("input", { value: "face.file", "data-field": "au-save-path" });
      p.append(h("p", {}, "Build an Action Unit: pick the control points a muscle pulls (click them), drag from a point to set its ",
          "direction, set its mobility and the affector's range, and pull the test zipper. The right side mirrors the left."),
        h("div", { class: "row" }, "AU", number, sym, h("button", { onclick: () => this.send({ t: "au_new", number: Number(number.value),
          symmetry: sym.value, field: "au-number" }) }, "new")), this.err("au-number"),
        h("div", { class: "row" }, "or change", pick, h("button", { onclick: () => this.send({ t: "au_open", au: pick.value, field: "au-number" }) }, "open")),
        h("div", { class: "row" }, h("label", {}, this.auMode, "AU editor mode (grid; clicks pick, drags aim)")),
        this.auInfo, this.auMuscles,
        h("div", { class: "row" }, h("button", { onclick: () => this.send({ t: "au_muscle", do: "add" }) }, "add muscle")),
        h("div", { class: "row" }, fieldBox("mobility", "mobility")), this.err("au-mobility"),
        h("div", { class: "row" }, fieldBox("zipmax", "zipmax"), fieldBox("lmin", "lmin"), fieldBox("lmax", "lmax")),
        this.err("au-zipmax"), this.err("au-lmin"), this.err("au-lmax"),
        h("div", { class: "row" }, fieldBox("test", "test zipper")), this.err("au-test"),
        h("div", { class: "row" }, this.auPath, h("button", { onclick: () => this.send({ t: "au_save", path: this.auPath.value, field: "au-save-path" }) }, "save .au")),
        this.err("au-save-path"));
    });
    this.tab("View", (p) => {
      const rho = this.box("rho", () => this.sphere()), theta = this.box("theta", () => this.sphere()), phi = this.box("phi", () => this.sphere());
      p.append(h("p", {}, "The camera sits on a sphere about the face (thesis 4.3): drag on empty space to orbit, wheel to move in."),
        h("div", { class: "row" }, h("label", {}, "rho ", rho), h("label", {}, "theta ", theta), h("label", {}, "phi ", phi)),
        this.err("rho"), h("button", { onclick: () => this.send({ t: "front" }) }, "front view"));
    });
    this.tab("Render", (p) => {
      const est = () => this.send({ t: "estimate", w: +this.rw.value, h: +this.rh.value, spp: +this.rs.value, field: "render" });
      this.rw = h("input", { class: "num", value: 320, "data-field": "w", onchange: est });
      this.rh = h("input", { class: "num", value: 240, "data-field": "h", onchange: est });
      this.rs = h("input", { class: "num", value: 16, "data-field": "spp", onchange: est });
      this.rpath = h("input", { value: "still.exr", "data-field": "still-path" });
      this.estText = h("span", { class: "estimate" });
      this.progress = h("progress", { value: 0, max: 1, hidden: true });
      this.progressText = h("span", {});
      this.still = h("img", { id: "still", hidden: true, alt: "the last still" });
      p.append(h("div", { class: "row" }, h("label", {}, "size ", this.rw, "x", this.rh), h("label", {}, "spp ", this.rs)),
        h("div", { class: "row" }, this.estText), this.err("render"),
        h("div", { class: "row" }, h("label", {}, "file ", this.rpath)),
        h("div", { class: "row" }, h("button", { "data-action": "render", onclick: () => this.send({ t: "render", w: +this.rw.value,
          h: +this.rh.value, spp: +this.rs.value, path: this.rpath.value, cam: this.cam(), field: "render" }) }, "render still"),
        h("button", { "data-action": "cancel", onclick: () => this.send({ t: "cancel" }) }, "cancel")),
        this.progress, this.progressText, this.still);
      setTimeout(est, 300);
    });
    this.open("Zippers");
  }

  fileRow(label, value, save, load) {
    const field = `${save}-path`;
    const input = h("input", { value, "data-field": field, title: label });
    return h("div", {}, h("div", { class: "row" }, input,
      h("button", { onclick: () => this.send({ t: save, path: input.value, field }) }, "save"),
      h("button", { onclick: () => this.send({ t: load, path: input.value, field }) }, "load")), this.err(field));
  }

  sphere() {
    this.send({ t: "sphere", rho: Number(this.boxes.rho.value), theta: Number(this.boxes.theta.value),
      phi: Number(this.boxes.phi.value), field: "rho" });
  }

  blend() {
    const a = this.blendA.value, b = this.blendB.value;
    if (a && b) this.send({ t: "pose_blend", a, b, w: Number(this.blendW.value), field: "pose-name" });
  }

  // -- the state, shown ----------------------------------------------------------------
  show(s) {
    for (const [lb, z] of Object.entries(s.lengths)) {
      const box = this.boxes[lb];
      if (box && !(document.activeElement === box && box.dataset.dirty)) box.value = fmt(z);
      const sl = this.pagesEl.querySelector(`[data-slider="${lb}"]`);
      if (sl && document.activeElement !== sl) sl.value = z;
    }
    for (const [au, on] of Object.entries(s.symmetry)) {
      const cb = this.pagesEl.querySelector(`[data-sym="${au}"]`); if (cb) cb.checked = on;
    }
    for (const b of this.pagesEl.querySelectorAll("[data-mute]")) b.classList.toggle("on", s.muted.includes(b.dataset.mute));
    for (const b of this.pagesEl.querySelectorAll("[data-solo]")) b.classList.toggle("on", s.solo.includes(b.dataset.solo));
    for (const [k, v] of Object.entries(s.sphere)) if (document.activeElement !== this.boxes[k]) this.boxes[k].value = v;
    document.getElementById("undo").disabled = !s.can_undo;
    document.getElementById("redo").disabled = !s.can_redo;
    document.getElementById("undo").title = s.can_undo ? `undo ${s.undo_what} (Ctrl+Z)` : "nothing to undo";
    document.getElementById("redo").title = s.can_redo ? `redo ${s.redo_what} (Ctrl+Shift+Z)` : "nothing to redo";
    this.molderBox.checked = s.molder;
    this.molderText.textContent = s.point_selected ? `control point (${s.point_selected.join(", ")})` +
      (s.tied ? `, tied with ${s.tied}` : "") : "no control point picked";
    this.showPoses(s);
    this.showDraft(s);
    this.keyList.replaceChildren(...s.keys.map((k, i) => h("div", { class: "pose-item" + (i === s.key_selected ? " on" : "") },
      h("span", {}, `${i === s.key_selected ? "\u25c6" : "\u25c7"} frame ${k.frame}: ${k.pose}`))));
    this.progress.hidden = !s.rendering;
  }

  showDraft(s) {
    this.auMode.checked = s.au_mode;
    const d = s.draft;
    if (!d) { this.auInfo.textContent = "no AU started"; this.auMuscles.replaceChildren(); return; }
    const cur = d.current != null ? d.muscles[d.current] : null;
    for (const [k, v] of [["zipmax", d.zipmax], ["lmin", d.lmin], ["lmax", d.lmax], ["test", d.test], ["mobility", cur?.mobility ?? ""]]) {
      const box = this.boxes[`au-${k}`];
      if (box && !(document.activeElement === box && box.dataset.dirty)) box.value = v === "" ? "" : fmt(v);
    }
    this.auInfo.textContent = `${d.name} (${d.symmetry})` + (d.missing.length ? `: ${d.missing.join("; ")}` : ": ready");
    this.auMuscles.replaceChildren(...d.muscles.map((m, i) => h("div", { class: "pose-item" + (i === d.current ? " on" : ""), "data-muscle": i },
      h("span", {}, `${i === d.current ? "\u25c6" : "\u25c7"} muscle ${i + 1}: ${m.points.length} points, dir ${m.direction.map((x) => x.toFixed(2)).join(" ")}`),
      h("button", { onclick: () => this.send({ t: "au_muscle", do: "select", index: i }) }, "select"),
      h("button", { onclick: () => this.send({ t: "au_muscle", do: "delete", index: i }) }, "delete"))));
  }

  showPoses(s) {
    const names = s.poses.join("|");
    if (names !== this._poses) {
      this._poses = names;
      this.poseList.replaceChildren(...s.poses.map((n) => h("div", { class: "pose-item", "data-pose": n }, h("span", {}, n),
        h("button", { onclick: () => this.send({ t: "pose_apply", name: n }) }, "apply"),
        h("button", { onclick: () => this.send({ t: "pose_delete", name: n }) }, "delete"))));
      for (const sel of [this.blendA, this.blendB]) {
        const v = sel.value;
        sel.replaceChildren(h("option", { value: "" }, "\u2014"), ...s.poses.map((n) => h("option", { value: n }, n)));
        sel.value = s.poses.includes(v) ? v : "";
      }
    }
    const pre = s.presets.join("|");
    if (pre !== this._presets) {
      this._presets = pre;
      this.presetRow.replaceChildren(...(s.presets.length ? s.presets.map((n) => h("button", { onclick: () => this.send({ t: "preset", name: n }) }, n))
        : [h("span", { class: "about" }, "none yet: the emotion prototypes need AUs this rig lacks")]));
    }
  }

  message(m) {
    if (m.t === "estimate") { this.estText.textContent = m.text; this.errs.render.textContent = ""; }
    else if (m.t === "progress") {
      this.progress.hidden = !m.total; this.progress.max = m.total || 1; this.progress.value = m.done;
      this.progressText.textContent = m.total ? `pass ${m.done}/${m.total}, ${m.left} left` : "";
    } else if (m.t === "still") { this.still.src = `data:image/png;base64,${m.png}`; this.still.hidden = false; this.progressText.textContent = ""; }
  }

  note(text, level = "info", field = null) {
    for (const e of Object.values(this.errs)) if (level === "error" && field) e.textContent = "";
    if (field && this.errs[field]) {
      this.errs[field].textContent = level === "error" ? text : "";
      const box = this.boxes[field]; if (box) { box.classList.toggle("bad", level === "error"); box.dataset.dirty = ""; }
    } else if (level !== "error") for (const [f, e] of Object.entries(this.errs)) { e.textContent = ""; this.boxes[f]?.classList.remove("bad"); }
    const line = h("div", { class: level }, text);
    this.status.prepend(line);
    while (this.status.childElementCount > 20) this.status.lastChild.remove();
  }

  hover(label, x, y) {
    if (!label) { this.tip.hidden = true; return; }
    const au = this.hello?.aus.find((a) => a.labels.includes(label));
    this.tip.textContent = `${label}: ${au?.about || au?.name}`;
    const r = this.tip.parentElement.getBoundingClientRect();
    this.tip.style.left = `${x - r.left + 14}px`; this.tip.style.top = `${y - r.top + 14}px`; this.tip.hidden = false;
  }
}
