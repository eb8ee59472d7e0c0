// The editor's page: it holds no state of its own. It draws what the server sends and
// forwards pointer, keyboard and panel events; every value is checked on the server.
import { FaceView } from "/static/scene.js";
import { Panel } from "/static/panel.js";
import { Timeline } from "/static/timeline.js";

const token = new URLSearchParams(location.search).get("token") || "";
const ws = new WebSocket(`ws://${location.host}/ws?token=${encodeURIComponent(token)}`);
ws.binaryType = "arraybuffer";
const send = (msg) => { if (ws.readyState === 1) ws.send(JSON.stringify(msg)); };

const canvas = document.getElementById("canvas");
const view = new FaceView(canvas);
const app = document.getElementById("app");
const panel = new Panel(document.getElementById("tabs"), document.getElementById("pages"), send, () => cam());
const timeline = new Timeline(document.getElementById("timeline"), send, panel);
window.__panelShow = () => { if (state) { panel.show(state); timeline.show(state); } };
let state = null, hello = null;

// The bench and the tests read this.
const perf = window.__editor = { latency: [], latencyFirst: [], trace: [], dispatch: [], drawn: 0, cpVersion: 0, stateVersion: 0, state: () => state, view, connected: false,
  bench: new URLSearchParams(location.search).has("bench") };

// -- the camera: on a sphere about the target (thesis 4.3, Scamera) -----------------------
const orbit = { rho: 4, theta: 0, phi: 0, target: [0, 0, 0] };
function placeCamera() {
  const t = orbit.theta * Math.PI / 180, p = orbit.phi * Math.PI / 180, c = view.camera;
  c.position.set(orbit.target[0] + orbit.rho * Math.cos(p) * Math.sin(t), orbit.target[1] - orbit.rho * Math.cos(p) * Math.cos(t),
    orbit.target[2] + orbit.rho * Math.sin(p));
  c.up.set(0, 0, 1); c.lookAt(...orbit.target); c.updateMatrixWorld();
}
function setCamera(m) {
  const d = m.pos.map((x, i) => x - m.target[i]), rho = Math.hypot(...d);
  orbit.rho = rho; orbit.target = m.target; orbit.phi = Math.asin(d[2] / rho) * 180 / Math.PI;
  orbit.theta = Math.atan2(d[0], -d[1]) * 180 / Math.PI;
  view.camera.fov = m.fov; view.camera.updateProjectionMatrix(); placeCamera(); redraw();
}
function cam() {
  const c = view.camera;
  return { pos: c.position.toArray(), target: orbit.target, up: [0, 0, 1], fov: c.fov,
    w: canvas.clientWidth, h: canvas.clientHeight };
}

let frameQueued = false;
function redraw() {
  if (frameQueued) return;
  frameQueued = true;
  requestAnimationFrame(() => { frameQueued = false; view.draw(); });
}

// -- messages from the server ------------------------------------------------------------
function unpack(buf) {
  const n = new DataView(buf).getUint32(0, true);
  const head = JSON.parse(new TextDecoder().decode(new Uint8Array(buf, 4, n)));
  const base = 4 + n, arrays = {};
  const T = { float32: Float32Array, int32: Int32Array, uint32: Uint32Array };
  for (const a of head.arrays) {
    const count = a.shape.reduce((x, y) => x * y, 1);
    arrays[a.name] = new T[a.dtype](buf.slice(base + a.offset, base + a.offset + 4 * count));
  }
  return [head, arrays];
}

const drag = { mode: null, press: null, seq: 0, inflight: null, pending: null, firstPending: 0, lastPending: 0 };

ws.onopen = () => { perf.connected = true; };
ws.onclose = () => { perf.connected = false; panel.note("the editor's server went away", "error"); };
ws.onmessage = (ev) => {
  if (typeof ev.data !== "string") {
    const [head, a] = unpack(ev.data);
    if (head.t === "cp") {
      const got = performance.now();
      if (hello) view.lengths = head.lengths;
      view.setControlPoints(a.cp); perf.cpVersion = head.version;
      const mine = head.seq != null && head.seq === drag.inflight?.seq;
      view.draw(perf.bench && mine, !mine);
      if (mine) perf.trace.push([got - drag.inflight.sent, performance.now() - got]);
      perf.drawn += 1;
      if (mine) {
        const now = performance.now();
        perf.latency.push(now - drag.inflight.t); perf.latencyFirst.push(now - drag.inflight.t0);
        drag.inflight = null; flushDrag();
      }
    } else if (head.t === "skin") { view.setSkin(head, a); redraw(); }
    else if (head.t === "part") { view.setPart(head, a); if (!drag.mode) redraw(); }  // a drag's cp draws it
    else if (head.t === "strips") { view.setStrips(head, a); redraw(); }
    return;
  }
  const m = JSON.parse(ev.data);
  if (m.t === "hello") {
    hello = m; view.setAUs(m.aus, document.getElementById("labels"));
    panel.build(m); setCamera(m.home); setTimeout(layout, 0);
  } else if (m.t === "state") {
    state = m; view.pickedPoint = m.point_selected; view.setLengths(m.lengths, m.spread, hello.reach);
    view.setMode(m.molder || m.au_mode, panel.xray); view.setDraft(m.au_mode ? m.draft : null);
    panel.show(m); timeline.show(m); redraw(); perf.stateVersion = m.version;
  } else if (m.t === "note") panel.note(m.text, m.level, m.field);
  else if (m.t === "camera") setCamera(m);
  else if (m.t === "part") { view.setPart(m, {}); redraw(); }
  else if (m.t === "grabbed") { if (m.key == null && drag.mode === "grab") drag.mode = "orbit"; else if (m.key) drag.mode = "zipper"; }
  else panel.message(m);
};

// -- pointer: markers, molder points, orbit ---------------------------------------------------
function px(e) { const r = canvas.getBoundingClientRect(); return [e.clientX - r.left, e.clientY - r.top]; }
function sendDrag() {
  if (drag.inflight || !drag.pending) return;
  view.setDragging(true);
  drag.seq += 1;
  drag.inflight = { seq: drag.seq, t: drag.lastPending, t0: drag.firstPending, sent: performance.now() };
  send({ t: drag.sendAs, px: drag.pending, seq: drag.seq });
  drag.pending = null;
}
function flushDrag() {
  sendDrag();
  if (!drag.inflight && !drag.pending && drag.releasing) {
    send({ t: drag.releasing }); drag.releasing = null;
  }
}
canvas.addEventListener("pointerdown", (e) => {
  if (e.button !== 0) return;
  canvas.setPointerCapture(e.pointerId);
  const p = px(e);
  drag.press = p; drag.last = p; drag.moved = false; drag.releasing = null;
  if (state?.au_mode) drag.mode = "au-maybe";
  else if (state?.molder) { drag.mode = "mold"; send({ t: "mpress", cam: cam(), px: p }); }
  else if (view.nearestMarker(p, 16)) drag.mode = "maybe";
  else drag.mode = "orbit";
});
canvas.addEventListener("pointermove", (e) => {
  const p = px(e);
  if (!drag.mode) {  // hover: an AU's description
    const lb = view.nearestMarker(p, 12);
    panel.hover(lb, e.clientX, e.clientY);
    return;
  }
  const dx = p[0] - drag.last[0], dy = p[1] - drag.last[1];
  drag.last = p;
  if (drag.mode === "maybe") {
    if (Math.hypot(p[0] - drag.press[0], p[1] - drag.press[1]) < 3) return;
    drag.mode = "grab";
    send({ t: "press", cam: cam(), px: drag.press, move: [p[0] - drag.press[0], p[1] - drag.press[1]] });
  }
  if (drag.mode === "au-maybe") {
    if (Math.hypot(p[0] - drag.press[0], p[1] - drag.press[1]) < 3) return;
    drag.mode = "aim";
    send({ t: "au_dpress", cam: cam(), px: drag.press });
  }
  if (drag.mode === "grab" || drag.mode === "zipper" || drag.mode === "mold" || drag.mode === "aim") {
    // Latency counts from when the page is told of the move (the handler); the browser's
    // own delay before that (input aligned to its frames) is kept apart in perf.dispatch.
    const now = performance.now();
    perf.dispatch.push(now - e.timeStamp);
    if (!drag.pending) drag.firstPending = now;
    // The move's message is named now: its send may wait for an answer until after the
    // release, when drag.mode is gone (a slow answer must not turn a mold into a zipper drag).
    drag.pending = p; drag.lastPending = now; drag.sendAs = { mold: "mdrag", aim: "au_ddrag" }[drag.mode] || "drag";
    sendDrag();
  } else if (drag.mode === "orbit") {
    orbit.theta -= dx * 0.3; orbit.phi = Math.max(-89, Math.min(89, orbit.phi + dy * 0.3));
    placeCamera(); redraw();
  }
});
function endPointer() {
  if (view.renderer.getPixelRatio() !== 1) { view.setDragging(false); redraw(); }
  if (drag.mode === "orbit") send({ t: "view", cam: cam() });
  else if (drag.mode === "grab" || drag.mode === "zipper") { drag.releasing = "release"; flushDrag(); }
  else if (drag.mode === "mold") { drag.releasing = "mrelease"; flushDrag(); }
  else if (drag.mode === "aim") { drag.releasing = "au_drelease"; flushDrag(); }
  else if (drag.mode === "au-maybe") send({ t: "au_pick", cam: cam(), px: drag.press });
  drag.mode = null;
}
canvas.addEventListener("pointerup", endPointer);
canvas.addEventListener("pointercancel", endPointer);
canvas.addEventListener("pointerleave", () => panel.hover(null));
canvas.addEventListener("wheel", (e) => {
  e.preventDefault(); orbit.rho = Math.max(0.3, Math.min(60, orbit.rho * Math.exp(e.deltaY * 0.001)));
  placeCamera(); redraw(); clearTimeout(drag.wheelTimer);
  drag.wheelTimer = setTimeout(() => send({ t: "view", cam: cam() }), 200);
}, { passive: false });

// -- keys, panel, resize ---------------------------------------------------------------------
window.addEventListener("keydown", (e) => {
  const typing = ["INPUT", "SELECT", "TEXTAREA"].includes(document.activeElement?.tagName);
  if ((e.ctrlKey || e.metaKey) && e.key.toLowerCase() === "z" && !typing) {
    e.preventDefault(); send({ t: e.shiftKey ? "redo" : "undo" });
  } else if ((e.ctrlKey || e.metaKey) && e.key.toLowerCase() === "y" && !typing) {
    e.preventDefault(); send({ t: "redo" });
  } else if ((e.key === "Delete" || e.key === "Backspace") && !typing && state?.key_selected != null) {
    timeline.deleteSelected();
  }
});
document.getElementById("undo").onclick = () => send({ t: "undo" });
document.getElementById("redo").onclick = () => send({ t: "redo" });
function layout() { view.resize(); timeline.resize(); view.draw(); if (hello) send({ t: "view", cam: cam() }); }
document.getElementById("collapse").onclick = () => { app.classList.toggle("collapsed"); layout(); };
if (window.innerWidth < 1100) app.classList.add("collapsed");
window.addEventListener("resize", layout);
panel.onMode = () => { if (state) view.setMode(state.molder || state.au_mode, panel.xray); redraw(); };
