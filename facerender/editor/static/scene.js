// The 3D view: the skin evaluated in the vertex shader from the control points, the other
// parts as sent, zipper strips and markers riding on the skin, the molder's grid.
import * as THREE from "/three/three.module.min.js";

export const STRIP_LIFT = 0.006;
const MATERIAL_RGB = { skin: 0xe2b8a0, lips: 0xc47a72, lid: 0xe2b8a0, teeth: 0xf0ead8, tongue: 0xb85a5a,
  brow: 0x3b2a20, lash: 0x2a1d16, eye: 0xf2efe8, cavity: 0x140808 };

// Positions and normals of points given by their packed basis (span 2 + weights 16 a point).
export function evalPoints(basis, cp, C, lift = 0) {
  const n = basis.length / 18, pos = new Float32Array(n * 3), nor = new Float32Array(n * 3);
  for (let i = 0; i < n; i++) {
    const o = i * 18, c0 = basis[o], r0 = basis[o + 1];
    let px = 0, py = 0, pz = 0, ux = 0, uy = 0, uz = 0, vx = 0, vy = 0, vz = 0;
    for (let a = 0; a < 4; a++) for (let b = 0; b < 4; b++) {
      const k = ((r0 + a) * C + (c0 + b)) * 3, wu = basis[o + 2 + b], wv = basis[o + 6 + a];
      const dwu = basis[o + 10 + b], dwv = basis[o + 14 + a];
      const w = wv * wu, su = wv * dwu, sv = dwv * wu;
      px += w * cp[k]; py += w * cp[k + 1]; pz += w * cp[k + 2];
      ux += su * cp[k]; uy += su * cp[k + 1]; uz += su * cp[k + 2];
      vx += sv * cp[k]; vy += sv * cp[k + 1]; vz += sv * cp[k + 2];
    }
    let nx = vy * uz - vz * uy, ny = vz * ux - vx * uz, nz = vx * uy - vy * ux;
    const len = Math.hypot(nx, ny, nz) || 1; nx /= len; ny /= len; nz /= len;
    pos[i * 3] = px + lift * nx; pos[i * 3 + 1] = py + lift * ny; pos[i * 3 + 2] = pz + lift * nz;
    nor[i * 3] = nx; nor[i * 3 + 1] = ny; nor[i * 3 + 2] = nz;
  }
  return { pos, nor };
}

const SKIN_NORMAL = /* glsl */`
  vec3 skinPos = vec3(0.0), skinSu = vec3(0.0), skinSv = vec3(0.0);
  ivec2 o = ivec2(int(aSpan.x + 0.5), int(aSpan.y + 0.5));
  for (int a = 0; a < 4; a++) {
    for (int b = 0; b < 4; b++) {
      vec3 p = texelFetch(uCP, ivec2(o.x + b, o.y + a), 0).xyz;
      skinPos += aNv[a] * aNu[b] * p;
      skinSu += aNv[a] * aDNu[b] * p;
      skinSv += aDNv[a] * aNu[b] * p;
    }
  }
  vec3 objectNormal = normalize(cross(skinSv, skinSu));
`;

export class FaceView {
  constructor(canvas) {
    this.canvas = canvas;
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: false });
    this.renderer.setPixelRatio(1);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x30343a);
    this.camera = new THREE.PerspectiveCamera(30, 1, 0.05, 100);
    this.camera.up.set(0, 0, 1);
    this.scene.add(new THREE.HemisphereLight(0xfff4ea, 0x40363a, 1.1));
    const key = new THREE.DirectionalLight(0xffffff, 2.0); key.position.set(-1.2, -2.0, 1.6); this.scene.add(key);
    const fill = new THREE.DirectionalLight(0xdde6ff, 0.7); fill.position.set(1.6, -1.2, -0.4); this.scene.add(fill);
    this.parts = new Map();
    this.cp = null; this.grid = [0, 0];
    this.strips = null; this.markers = new Map(); this.lengths = {}; this.spread = {};
    this.aus = []; this.labels = new Map(); this.molder = false; this.xray = false; this.pickedPoint = null;
    this.zipperGroup = new THREE.Group(); this.scene.add(this.zipperGroup);
    this.molderGroup = new THREE.Group(); this.molderGroup.visible = false; this.scene.add(this.molderGroup);
  }

  setAUs(aus, labelsDiv) {
    this.aus = aus; this.labelsDiv = labelsDiv;
    this.zipColor = {};
    for (const au of aus) for (const lb of au.labels) this.zipColor[lb] = au.color;
  }

  // -- the skin ----------------------------------------------------------------------
  setSkin(head, a) {
    const [R, C] = head.grid; this.grid = [R, C];
    const g = new THREE.BufferGeometry();
    const ib = new THREE.InterleavedBuffer(a.basis, 18);
    g.setAttribute("aSpan", new THREE.InterleavedBufferAttribute(ib, 2, 0));
    g.setAttribute("aNu", new THREE.InterleavedBufferAttribute(ib, 4, 2));
    g.setAttribute("aNv", new THREE.InterleavedBufferAttribute(ib, 4, 6));
    g.setAttribute("aDNu", new THREE.InterleavedBufferAttribute(ib, 4, 10));
    g.setAttribute("aDNv", new THREE.InterleavedBufferAttribute(ib, 4, 14));
    g.setAttribute("position", new THREE.BufferAttribute(a.rest, 3));
    g.setAttribute("normal", new THREE.BufferAttribute(new Float32Array(a.rest.length), 3));
    g.setIndex(new THREE.BufferAttribute(a.faces, 1));
    this.cpData = new Float32Array(R * C * 4);
    this.cpTex = new THREE.DataTexture(this.cpData, C, R, THREE.RGBAFormat, THREE.FloatType);
    this.cpTex.needsUpdate = true;
    const mat = new THREE.MeshStandardMaterial({ color: MATERIAL_RGB.skin, roughness: 0.62, metalness: 0.0,
      side: THREE.DoubleSide });
    const tex = this.cpTex;
    mat.onBeforeCompile = (sh) => {
      sh.uniforms.uCP = { value: tex };
      sh.vertexShader = "uniform highp sampler2D uCP;\nattribute vec2 aSpan;\nattribute vec4 aNu, aNv, aDNu, aDNv;\n" +
        sh.vertexShader.replace("#include <beginnormal_vertex>", SKIN_NORMAL)
          .replace("#include <begin_vertex>", "vec3 transformed = skinPos;");
    };
    this.skinMaterial = mat;
    const mesh = new THREE.Mesh(g, mat); mesh.frustumCulled = false; mesh.renderOrder = 1;
    this.scene.add(mesh); this.skin = mesh;
  }

  setControlPoints(cp) {
    this.cp = cp;
    const n = cp.length / 3;
    for (let i = 0; i < n; i++) {
      this.cpData[i * 4] = cp[i * 3]; this.cpData[i * 4 + 1] = cp[i * 3 + 1]; this.cpData[i * 4 + 2] = cp[i * 3 + 2];
    }
    this.cpTex.needsUpdate = true;
    this.updateStrips();
    this.updateGrid();
    if (this.draft) this.setDraft(this.draft);
  }

  // -- other parts, generically --------------------------------------------------------
  setPart(head, a) {
    const old = this.parts.get(head.name);
    if (old && head.kind === "sphere" && old.userData.radius === head.radius) {
      old.position.set(...head.center);  // a globe that turns (gaze): move and orient it
      old.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), new THREE.Vector3(...head.forward).normalize());
      return;
    }
    if (old && head.kind === "mesh" && old.geometry.attributes.position?.count === a.positions.length / 3) {
      old.geometry.attributes.position.array.set(a.positions); old.geometry.attributes.position.needsUpdate = true;
      old.geometry.attributes.normal.array.set(a.normals); old.geometry.attributes.normal.needsUpdate = true;
      return;  // a moving part: new positions, the same topology
    }
    if (old) { this.scene.remove(old); old.geometry.dispose(); }
    let mesh;
    if (head.kind === "sphere") {
      const g = new THREE.SphereGeometry(head.radius, 64, 40);
      if (head.material === "eye") this.paintIris(g, [0, 0, 1]);  // about the local +z, turned to look
      mesh = new THREE.Mesh(g, new THREE.MeshStandardMaterial({ color: 0xffffff, roughness: 0.25,
        vertexColors: head.material === "eye" }));
      mesh.userData.radius = head.radius;
      mesh.position.set(...head.center);
      mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 0, 1), new THREE.Vector3(...head.forward).normalize());
    } else {
      const g = new THREE.BufferGeometry();
      g.setAttribute("position", new THREE.BufferAttribute(a.positions, 3));
      g.setAttribute("normal", new THREE.BufferAttribute(a.normals, 3));
      g.setIndex(new THREE.BufferAttribute(a.faces, 1));
      const rgb = MATERIAL_RGB[head.material] ?? 0x999999;
      const m = head.material === "cavity"
        ? new THREE.MeshBasicMaterial({ color: rgb, side: THREE.DoubleSide })
        : new THREE.MeshStandardMaterial({ color: rgb, roughness: 0.6, side: THREE.DoubleSide });
      mesh = new THREE.Mesh(g, m);
    }
    mesh.name = head.name;
    this.parts.set(head.name, mesh); this.scene.add(mesh);
  }

  paintIris(g, forward) {
    const f = new THREE.Vector3(...forward).normalize(), n = g.attributes.normal, colors = [];
    const sclera = new THREE.Color(0xf2efe8), iris = new THREE.Color(0x5d7f92), limbus = new THREE.Color(0x2c3c46),
      pupil = new THREE.Color(0x0b0b0d), c = new THREE.Color();
    for (let i = 0; i < n.count; i++) {
      const ang = Math.acos(Math.min(1, Math.max(-1, f.x * n.getX(i) + f.y * n.getY(i) + f.z * n.getZ(i))));
      if (ang < 0.17) c.copy(pupil);
      else if (ang < 0.46) c.copy(iris).lerp(limbus, Math.max(0, (ang - 0.36) / 0.10));
      else if (ang < 0.52) c.copy(limbus).lerp(sclera, (ang - 0.46) / 0.06);
      else c.copy(sclera);
      colors.push(c.r, c.g, c.b);
    }
    g.setAttribute("color", new THREE.Float32BufferAttribute(colors, 3));
  }

  // -- zipper strips and markers on the skin -------------------------------------------
  setStrips(head, a) {
    for (const ch of [...this.zipperGroup.children]) { this.zipperGroup.remove(ch); ch.geometry?.dispose(); }
    this.stripLabels = head.labels; this.stripBasis = a.basis;
    const per = a.basis.length / 18 / head.labels.length;
    this.stripSamples = per;
    this.ribbons = new Map(); this.markers = new Map();
    for (const lb of head.labels) {
      const g = new THREE.BufferGeometry();
      g.setAttribute("position", new THREE.BufferAttribute(new Float32Array(per * 2 * 3), 3));
      const idx = [];
      for (let i = 0; i + 1 < per; i++) { const a0 = 2 * i; idx.push(a0, a0 + 1, a0 + 2, a0 + 1, a0 + 3, a0 + 2); }
      g.setIndex(idx);
      const rib = new THREE.Mesh(g, new THREE.MeshBasicMaterial({ color: this.zipColor[lb], side: THREE.DoubleSide,
        transparent: true, opacity: 0.85, polygonOffset: true, polygonOffsetFactor: -2, polygonOffsetUnits: -4 }));
      rib.frustumCulled = false; rib.renderOrder = 2;
      const m = new THREE.Mesh(new THREE.SphereGeometry(0.017, 16, 12), new THREE.MeshStandardMaterial({
        color: this.zipColor[lb], emissive: this.zipColor[lb], emissiveIntensity: 0.35, roughness: 0.4 }));
      m.renderOrder = 3;
      this.zipperGroup.add(rib); this.zipperGroup.add(m);
      this.ribbons.set(lb, rib); this.markers.set(lb, m);
      if (!this.labels.has(lb)) {
        const d = document.createElement("div"); d.textContent = lb; d.style.setProperty("--c", this.zipColor[lb]);
        this.labelsDiv.appendChild(d); this.labels.set(lb, d);
      }
    }
    this.updateStrips();
  }

  updateStrips() {
    if (!this.stripBasis || !this.cp) return;
    const { pos, nor } = evalPoints(this.stripBasis, this.cp, this.grid[1], STRIP_LIFT);
    this.stripPos = {};
    const per = this.stripSamples, half = 0.006;
    this.stripLabels.forEach((lb, s) => {
      const arr = this.ribbons.get(lb).geometry.attributes.position;
      const P = [];
      for (let i = 0; i < per; i++) {
        const k = (s * per + i) * 3;
        P.push([pos[k], pos[k + 1], pos[k + 2]]);
        const j = Math.min(i + 1, per - 1), h = Math.max(i - 1, 0);
        const t = [pos[(s * per + j) * 3] - pos[(s * per + h) * 3], pos[(s * per + j) * 3 + 1] - pos[(s * per + h) * 3 + 1],
          pos[(s * per + j) * 3 + 2] - pos[(s * per + h) * 3 + 2]];
        const n = [nor[k], nor[k + 1], nor[k + 2]];
        let w = [t[1] * n[2] - t[2] * n[1], t[2] * n[0] - t[0] * n[2], t[0] * n[1] - t[1] * n[0]];
        const L = Math.hypot(...w) || 1; w = w.map((x) => (x / L) * half);
        arr.setXYZ(2 * i, pos[k] + w[0], pos[k + 1] + w[1], pos[k + 2] + w[2]);
        arr.setXYZ(2 * i + 1, pos[k] - w[0], pos[k + 1] - w[1], pos[k + 2] - w[2]);
      }
      arr.needsUpdate = true;
      this.stripPos[lb] = P;
    });
    this.placeMarkers();
  }

  setLengths(lengths, spread, reach) { this.lengths = lengths; this.spread = spread; this.reach = reach; this.placeMarkers(); }

  markerAt(lb) {
    const P = this.stripPos?.[lb]; if (!P) return null;
    const z = this.lengths[lb] ?? 0, r = this.reach?.[lb] ?? 1;
    const f = Math.min(Math.max(z / r, 0), 1) * (P.length - 1), i = Math.min(Math.floor(f), P.length - 2), u = f - i;
    return new THREE.Vector3(...P[i].map((x, c) => x + u * (P[i + 1][c] - x)));
  }

  placeMarkers() {
    if (!this.stripPos) return;
    const cam = this.camera, h = this.canvas.clientHeight || 1;
    const right = new THREE.Vector3().setFromMatrixColumn(cam.matrixWorld, 0);
    const up = new THREE.Vector3().setFromMatrixColumn(cam.matrixWorld, 1);
    for (const [lb, m] of this.markers) {
      const p = this.markerAt(lb); if (!p) continue;
      const off = this.spread[lb] || [0, 0];
      if (off[0] || off[1]) {
        const depth = p.clone().sub(cam.position).dot(cam.getWorldDirection(new THREE.Vector3()));
        const perPx = (2 * depth * Math.tan((cam.fov * Math.PI) / 360)) / h;
        p.addScaledVector(right, off[0] * perPx).addScaledVector(up, -off[1] * perPx);
      }
      m.position.copy(p);
    }
  }

  // screen position (CSS px) of a world point
  toScreen(v) {
    const p = v.clone().project(this.camera);
    return [(p.x + 1) / 2 * this.canvas.clientWidth, (1 - p.y) / 2 * this.canvas.clientHeight, p.z];
  }

  nearestMarker(px, radius) {
    if (!this.zipperGroup.visible) return null;
    let best = null, bd = radius;
    for (const [lb, m] of this.markers) {
      const [x, y] = this.toScreen(m.position), d = Math.hypot(x - px[0], y - px[1]);
      if (d <= bd) { bd = d; best = lb; }
    }
    return best;
  }

  // Labels at the strips' far ends; one that would cover a label already placed is left
  // out (hovering its marker still names it).
  drawLabels() {
    if (!this.stripPos) return;
    const placed = [];
    for (const [lb, d] of this.labels) {
      const P = this.stripPos[lb];
      if (!P || !this.zipperGroup.visible) { d.style.display = "none"; continue; }
      const [x, y, z] = this.toScreen(new THREE.Vector3(...P[P.length - 1]));
      const w = 7 * lb.length + 8, box = [x - w / 2, y - 20, x + w / 2, y];
      const free = z < 1 && !placed.some((b) => box[0] < b[2] && b[0] < box[2] && box[1] < b[3] && b[1] < box[3]);
      d.style.display = free ? "" : "none";
      if (free) { placed.push(box); d.style.left = `${x}px`; d.style.top = `${y}px`; }
    }
  }

  // -- the molder's grid -------------------------------------------------------------
  updateGrid() {
    if (!this.cp || !this.molder) return;
    const [R, C] = this.grid, cp = this.cp;
    if (!this.gridLines) {
      const segs = (R * (C - 1) + C * (R - 1)) * 2;
      this.gridLines = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0x5aa0ff }));
      this.gridLines.geometry.setAttribute("position", new THREE.BufferAttribute(new Float32Array(segs * 3), 3));
      this.points = new THREE.InstancedMesh(new THREE.SphereGeometry(0.013, 10, 8),
        new THREE.MeshBasicMaterial({ color: 0x2f6bff }), R * C);
      this.pick = new THREE.Mesh(new THREE.SphereGeometry(0.024, 14, 10), new THREE.MeshBasicMaterial({ color: 0xff3030 }));
      for (const o of [this.gridLines, this.points, this.pick]) { o.frustumCulled = false; o.renderOrder = 4; this.molderGroup.add(o); }
    }
    const g = this.gridLines.geometry.attributes.position; let k = 0;
    const P = (r, c) => [cp[(r * C + c) * 3], cp[(r * C + c) * 3 + 1], cp[(r * C + c) * 3 + 2]];
    for (let r = 0; r < R; r++) for (let c = 0; c + 1 < C; c++) { g.setXYZ(k++, ...P(r, c)); g.setXYZ(k++, ...P(r, c + 1)); }
    for (let c = 0; c < C; c++) for (let r = 0; r + 1 < R; r++) { g.setXYZ(k++, ...P(r, c)); g.setXYZ(k++, ...P(r + 1, c)); }
    g.needsUpdate = true;
    const mtx = new THREE.Matrix4();
    for (let r = 0; r < R; r++) for (let c = 0; c < C; c++) { mtx.makeTranslation(...P(r, c)); this.points.setMatrixAt(r * C + c, mtx); }
    this.points.instanceMatrix.needsUpdate = true;
    this.pick.visible = !!this.pickedPoint;
    if (this.pickedPoint) this.pick.position.set(...P(this.pickedPoint[0], this.pickedPoint[1]));
  }

  // The AU being built: its muscles' points (the current one's brighter) and directions.
  setDraft(d) {
    if (!this.draftGroup) { this.draftGroup = new THREE.Group(); this.scene.add(this.draftGroup); }
    for (const ch of [...this.draftGroup.children]) { this.draftGroup.remove(ch); ch.geometry.dispose(); }
    this.draft = d;
    if (!d || !this.cp) return;
    const C = this.grid[1], cp = this.cp, seg = [], ball = new THREE.SphereGeometry(0.02, 12, 8);
    d.muscles.forEach((m, i) => {
      const mat = new THREE.MeshBasicMaterial({ color: i === d.current ? 0xff8a1a : 0xffd27a, depthTest: false });
      for (const [r, c] of m.points) {
        const k = (r * C + c) * 3, p = [cp[k], cp[k + 1], cp[k + 2]];
        const b = new THREE.Mesh(ball, mat); b.position.set(...p); b.renderOrder = 6; this.draftGroup.add(b);
        seg.push(...p, ...p.map((x, j) => x + 0.1 * m.direction[j]));
      }
    });
    const lines = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0xff8a1a, depthTest: false }));
    lines.geometry.setAttribute("position", new THREE.Float32BufferAttribute(seg, 3)); lines.renderOrder = 6;
    this.draftGroup.add(lines);
  }

  setMode(molder, xray) {
    this.molder = molder; this.xray = xray;
    this.molderGroup.visible = molder;
    this.zipperGroup.visible = !(molder && xray) && !molder;
    for (const o of this.molderGroup.children) { o.material.depthTest = !xray; o.material.transparent = xray; }
    if (this.skinMaterial) {
      this.skinMaterial.transparent = molder && xray; this.skinMaterial.opacity = molder && xray ? 0.35 : 1.0;
      this.skinMaterial.depthWrite = !(molder && xray); this.skinMaterial.needsUpdate = true;
    }
    this.updateGrid();
  }

  // While a drag runs the canvas is drawn at half resolution: a browser compositing in
  // software spends its frame on the canvas' pixels (measured: 92 ms a frame at 920x722,
  // 17 ms at a quarter of the pixels); the full resolution comes back on release.
  setDragging(on) {
    const ratio = on ? 0.5 : 1;
    if (this.renderer.getPixelRatio() !== ratio) { this.renderer.setPixelRatio(ratio); this.sized = null; }
  }

  resize() {
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight, key = `${w}x${h}x${this.renderer.getPixelRatio()}`;
    if (w && h && this.sized !== key) {
      this.sized = key;
      this.renderer.setSize(w, h, false); this.camera.aspect = w / h; this.camera.updateProjectionMatrix();
    }
  }

  // A frame. ``labels`` moves the HTML labels too (a DOM change costs the browser a
  // repaint: a drag's frames leave them, the next full frame places them).
  draw(finish = false, labels = true) {
    this.resize();
    this.camera.updateMatrixWorld();
    this.placeMarkers();
    this.renderer.render(this.scene, this.camera);
    if (finish) this.renderer.getContext().finish();
    if (labels) this.drawLabels();
  }
}
