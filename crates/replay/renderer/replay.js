// eva-sandbox replay: a small WebGL 1 renderer and player for the data in REPLAY_DATA (written by
// the `replay` crate). Shapes are meshed once in their body frames; every frame sets each body's
// pose, draws the force arrows (length = force * force_scale) and updates the overlay.
// World frame of docs/model.md: X toward the satellite, Y up, Z to the astronaut's right.
(function () {
  const D = REPLAY_DATA;
  const canvas = document.getElementById("view");
  const overlay = document.getElementById("overlay");
  const legend = document.getElementById("legend");
  const slider = document.getElementById("slider");
  const playBtn = document.getElementById("play");
  const speedSel = document.getElementById("speed");
  const clock = document.getElementById("clock");
  const stateEl = document.getElementById("replay-state");
  const BACKGROUND = [0.063, 0.078, 0.11];
  // Run 2 of an overlay is drawn in these tints (multiplied into the body colours).
  const TINTS = [[1, 1, 1], [0.55, 0.8, 1.25]];
  const ARROW_COLORS = [[0.95, 0.2, 0.2], [0.95, 0.2, 0.2], [0.2, 0.85, 0.3], [0.2, 0.85, 0.3]];

  // ---- small 4x4 column-major matrix helpers ----
  function mul(a, b) {
    const o = new Float32Array(16);
    for (let c = 0; c < 4; c++)
      for (let r = 0; r < 4; r++) {
        let s = 0;
        for (let k = 0; k < 4; k++) s += a[k * 4 + r] * b[c * 4 + k];
        o[c * 4 + r] = s;
      }
    return o;
  }
  function perspective(fovy, aspect, near, far) {
    const f = 1 / Math.tan(fovy / 2), o = new Float32Array(16);
    o[0] = f / aspect; o[5] = f; o[10] = (far + near) / (near - far); o[11] = -1;
    o[14] = (2 * far * near) / (near - far);
    return o;
  }
  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function norm(a) { return Math.sqrt(dot(a, a)); }
  function unit(a) { const n = norm(a) || 1; return [a[0] / n, a[1] / n, a[2] / n]; }
  function lookAt(eye, target, up) {
    const z = unit(sub(eye, target)), x = unit(cross(up, z)), y = cross(z, x), o = new Float32Array(16);
    o[0] = x[0]; o[4] = x[1]; o[8] = x[2]; o[12] = -dot(x, eye);
    o[1] = y[0]; o[5] = y[1]; o[9] = y[2]; o[13] = -dot(y, eye);
    o[2] = z[0]; o[6] = z[1]; o[10] = z[2]; o[14] = -dot(z, eye);
    o[15] = 1;
    return o;
  }
  // Pose (x, y, z, qx, qy, qz, qw) -> world_from_body.
  function poseMatrix(p, k) {
    const x = p[k], y = p[k + 1], z = p[k + 2], qx = p[k + 3], qy = p[k + 4], qz = p[k + 5], qw = p[k + 6];
    const o = new Float32Array(16);
    o[0] = 1 - 2 * (qy * qy + qz * qz); o[1] = 2 * (qx * qy + qz * qw); o[2] = 2 * (qx * qz - qy * qw);
    o[4] = 2 * (qx * qy - qz * qw); o[5] = 1 - 2 * (qx * qx + qz * qz); o[6] = 2 * (qy * qz + qx * qw);
    o[8] = 2 * (qx * qz + qy * qw); o[9] = 2 * (qy * qz - qx * qw); o[10] = 1 - 2 * (qx * qx + qy * qy);
    o[12] = x; o[13] = y; o[14] = z; o[15] = 1;
    return o;
  }
  const IDENTITY = poseMatrix([0, 0, 0, 0, 0, 0, 1], 0);
  // Maps local +y of a unit primitive onto the segment a->b (length scaled), radius scaled by r.
  function segmentMatrix(a, b, r, scaleLength) {
    const d = sub(b, a), len = norm(d);
    const y = len > 1e-12 ? [d[0] / len, d[1] / len, d[2] / len] : [0, 1, 0];
    const helper = Math.abs(y[0]) < 0.9 ? [1, 0, 0] : [0, 0, 1];
    const x = unit(cross(y, helper)), z = cross(x, y);
    const ly = scaleLength ? len : 1, o = new Float32Array(16);
    o[0] = x[0] * r; o[1] = x[1] * r; o[2] = x[2] * r;
    o[4] = y[0] * ly; o[5] = y[1] * ly; o[6] = y[2] * ly;
    o[8] = z[0] * r; o[9] = z[1] * r; o[10] = z[2] * r;
    o[12] = a[0]; o[13] = a[1]; o[14] = a[2]; o[15] = 1;
    return o;
  }

  // ---- meshes (positions and normals in the body frame) ----
  function frameOf(a, b) {
    const d = sub(b, a), len = norm(d);
    const y = len > 1e-12 ? [d[0] / len, d[1] / len, d[2] / len] : [0, 1, 0];
    const helper = Math.abs(y[0]) < 0.9 ? [1, 0, 0] : [0, 0, 1];
    const x = unit(cross(y, helper)), z = cross(x, y);
    return { x: x, y: y, z: z, len: len };
  }
  // A surface of revolution about the segment a->b: profile = [[h, rho, nh, nrho], ...] rows.
  function revolve(a, b, profile, seg) {
    const f = frameOf(a, b), pos = [], nrm = [], idx = [];
    for (let i = 0; i < profile.length; i++) {
      const [h, rho, nh, nr] = profile[i];
      for (let j = 0; j <= seg; j++) {
        const t = (2 * Math.PI * j) / seg, c = Math.cos(t), s = Math.sin(t);
        for (let k = 0; k < 3; k++) {
          pos.push(a[k] + f.y[k] * h + (f.x[k] * c + f.z[k] * s) * rho);
          nrm.push(f.y[k] * nh + (f.x[k] * c + f.z[k] * s) * nr);
        }
      }
    }
    for (let i = 0; i + 1 < profile.length; i++)
      for (let j = 0; j < seg; j++) {
        const p = i * (seg + 1) + j, q = p + seg + 1;
        idx.push(p, q, p + 1, p + 1, q, q + 1);
      }
    return { pos: pos, nrm: nrm, idx: idx };
  }
  function capsuleMesh(a, b, r) {
    const len = norm(sub(b, a)), prof = [], n = 8;
    for (let i = 0; i <= n; i++) {
      const th = -Math.PI / 2 + (Math.PI / 2) * (i / n);
      prof.push([r * Math.sin(th), r * Math.cos(th), Math.sin(th), Math.cos(th)]);
    }
    for (let i = 0; i <= n; i++) {
      const th = (Math.PI / 2) * (i / n);
      prof.push([len + r * Math.sin(th), r * Math.cos(th), Math.sin(th), Math.cos(th)]);
    }
    return revolve(a, b, prof, 20);
  }
  function cylinderMesh(a, b, r, seg) {
    const len = norm(sub(b, a));
    return revolve(a, b, [[0, 0, -1, 0], [0, r, -1, 0], [0, r, 0, 1], [len, r, 0, 1], [len, r, 1, 0], [len, 0, 1, 0]], seg || 40);
  }
  function coneMesh() {
    // Unit cone along +y: base radius 1 at y = 0, apex at y = 1.
    const s = Math.SQRT1_2;
    return revolve([0, 0, 0], [0, 1, 0], [[0, 0, -1, 0], [0, 1, -1, 0], [0, 1, s, s], [1, 0, s, s]], 16);
  }
  function torusMesh(c, axis, R, r) {
    const n = unit(axis), helper = Math.abs(n[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
    const u = unit(cross(n, helper)), v = cross(n, u), pos = [], nrm = [], idx = [];
    const SEG = 96, TUBE = 12;
    for (let i = 0; i <= SEG; i++) {
      const a = (2 * Math.PI * i) / SEG, ca = Math.cos(a), sa = Math.sin(a);
      const radial = [u[0] * ca + v[0] * sa, u[1] * ca + v[1] * sa, u[2] * ca + v[2] * sa];
      for (let j = 0; j <= TUBE; j++) {
        const b = (2 * Math.PI * j) / TUBE, cb = Math.cos(b), sb = Math.sin(b);
        for (let k = 0; k < 3; k++) {
          const nk = radial[k] * cb + n[k] * sb;
          pos.push(c[k] + radial[k] * R + nk * r);
          nrm.push(nk);
        }
      }
    }
    for (let i = 0; i < SEG; i++)
      for (let j = 0; j < TUBE; j++) {
        const p = i * (TUBE + 1) + j, q = p + TUBE + 1;
        idx.push(p, q, p + 1, p + 1, q, q + 1);
      }
    return { pos: pos, nrm: nrm, idx: idx };
  }
  function boxMesh(c, h) {
    const pos = [], nrm = [], idx = [];
    const faces = [[0, 1, 2], [0, -1, 2], [1, 2, 0], [1, -1, 0], [2, 0, 1], [2, -1, 1]];
    for (let f = 0; f < 6; f++) {
      const ax = Math.floor(f / 2), sgn = f % 2 === 0 ? 1 : -1;
      const u = (ax + 1) % 3, w = (ax + 2) % 3, base = pos.length / 3;
      for (const [su, sw] of [[-1, -1], [1, -1], [1, 1], [-1, 1]]) {
        const p = [0, 0, 0], nn = [0, 0, 0];
        p[ax] = c[ax] + sgn * h[ax]; p[u] = c[u] + su * h[u]; p[w] = c[w] + sw * h[w];
        nn[ax] = sgn;
        pos.push(p[0], p[1], p[2]); nrm.push(nn[0], nn[1], nn[2]);
      }
      idx.push(base, base + 1, base + 2, base, base + 2, base + 3);
    }
    void faces;
    return { pos: pos, nrm: nrm, idx: idx };
  }
  function shapeMesh(s) {
    switch (s.kind) {
      case "capsule": return capsuleMesh(s.a, s.b, s.r);
      case "cylinder": return cylinderMesh(s.a, s.b, s.r);
      case "sphere": return capsuleMesh(s.c, s.c, s.r);
      case "torus": return torusMesh(s.c, s.axis, s.big_r, s.r);
      case "box": return boxMesh(s.c, s.h);
      default: throw new Error("unknown shape " + s.kind);
    }
  }

  // ---- WebGL ----
  let gl = null;
  try {
    gl = canvas.getContext("webgl", { preserveDrawingBuffer: true, antialias: true }) ||
      canvas.getContext("experimental-webgl", { preserveDrawingBuffer: true });
  } catch (e) { gl = null; }
  let prog = null, loc = {};
  function compile(type, src) {
    const s = gl.createShader(type);
    gl.shaderSource(s, src);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
    return s;
  }
  function upload(m) {
    const vb = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, vb);
    const inter = new Float32Array((m.pos.length / 3) * 6);
    for (let i = 0; i < m.pos.length / 3; i++) {
      for (let k = 0; k < 3; k++) { inter[i * 6 + k] = m.pos[i * 3 + k]; inter[i * 6 + 3 + k] = m.nrm[i * 3 + k]; }
    }
    gl.bufferData(gl.ARRAY_BUFFER, inter, gl.STATIC_DRAW);
    const ib = gl.createBuffer();
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, ib);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, new Uint16Array(m.idx), gl.STATIC_DRAW);
    return { vb: vb, ib: ib, n: m.idx.length };
  }
  if (gl) {
    const vs = "attribute vec3 p; attribute vec3 n; uniform mat4 uM; uniform mat4 uVP; varying vec3 vN;" +
      "void main(){ vN = mat3(uM) * n; gl_Position = uVP * uM * vec4(p, 1.0); }";
    const fs = "precision mediump float; varying vec3 vN; uniform vec3 uC; uniform vec3 uL;" +
      "void main(){ vec3 nn = normalize(vN); float d = max(dot(nn, uL), 0.0) + 0.25 * max(dot(nn, -uL), 0.0);" +
      " gl_FragColor = vec4(uC * (0.3 + 0.7 * d), 1.0); }";
    prog = gl.createProgram();
    gl.attachShader(prog, compile(gl.VERTEX_SHADER, vs));
    gl.attachShader(prog, compile(gl.FRAGMENT_SHADER, fs));
    gl.linkProgram(prog);
    gl.useProgram(prog);
    loc = {
      p: gl.getAttribLocation(prog, "p"), n: gl.getAttribLocation(prog, "n"),
      M: gl.getUniformLocation(prog, "uM"), VP: gl.getUniformLocation(prog, "uVP"),
      C: gl.getUniformLocation(prog, "uC"), L: gl.getUniformLocation(prog, "uL"),
    };
    gl.enable(gl.DEPTH_TEST);
  }

  // Body meshes, arrow primitives.
  const bodies = D.bodies.map(function (b) {
    return { name: b.name, role: b.role, meshes: gl ? b.shapes.map(function (s) { return upload(shapeMesh(s)); }) : [], colors: b.colors };
  });
  const movingIndex = {};
  D.moving.forEach(function (n, i) { movingIndex[n] = i; });
  const shaft = gl ? upload(cylinderMesh([0, 0, 0], [0, 1, 0], 1, 12)) : null;
  const head = gl ? upload(coneMesh()) : null;

  let drawCalls = 0;
  function draw(mesh, model, color) {
    gl.bindBuffer(gl.ARRAY_BUFFER, mesh.vb);
    gl.enableVertexAttribArray(loc.p);
    gl.vertexAttribPointer(loc.p, 3, gl.FLOAT, false, 24, 0);
    gl.enableVertexAttribArray(loc.n);
    gl.vertexAttribPointer(loc.n, 3, gl.FLOAT, false, 24, 12);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, mesh.ib);
    gl.uniformMatrix4fv(loc.M, false, model);
    gl.uniform3fv(loc.C, color);
    gl.drawElements(gl.TRIANGLES, mesh.n, gl.UNSIGNED_SHORT, 0);
    drawCalls++;
  }
  const HEAD_LEN = 0.06, HEAD_R = 0.03, SHAFT_R = 0.012;
  // Arrow from p along f (N), length |f| * force_scale; returns whether it was drawn.
  function arrow(p, f, color) {
    const len = norm(f) * D.force_scale;
    if (!(len > 1e-4)) return false;
    const d = unit(f), body = Math.max(len - HEAD_LEN, 0);
    const tipBase = [p[0] + d[0] * body, p[1] + d[1] * body, p[2] + d[2] * body];
    if (body > 0) draw(shaft, segmentMatrix(p, tipBase, SHAFT_R, true), color);
    const hl = Math.min(HEAD_LEN, len);
    const tip = [tipBase[0] + d[0] * hl, tipBase[1] + d[1] * hl, tipBase[2] + d[2] * hl];
    draw(head, segmentMatrix(tipBase, tip, HEAD_R, true), color);
    return true;
  }

  // ---- time ----
  const runs = D.runs;
  const tEnd = Math.max.apply(null, runs.map(function (r) { return r.t[r.t.length - 1]; }));
  const dtFrame = runs[0].t.length > 1 ? runs[0].t[1] - runs[0].t[0] : 0.01;
  slider.max = String(tEnd);
  slider.step = String(dtFrame);
  // Last frame at or before t (the first frame before the run starts).
  function frameAt(r, t) {
    let lo = 0, hi = r.t.length - 1;
    if (t >= r.t[hi]) return hi;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (r.t[mid] <= t + 1e-9) lo = mid; else hi = mid - 1;
    }
    return lo;
  }
  let t = 0, playing = false, speed = 1, lastWall = null;

  // ---- camera: orbit about a target ----
  const cam = { az: 1.95, el: 0.3, dist: 6.5, target: [0.9, 0.6, -0.3] };
  {
    const r0 = runs[0], k = movingIndex["bar"] * 7, pose = r0.pose[0];
    cam.target = [pose[k] + 0.8, pose[k + 1], pose[k + 2] + 0.3];
  }
  function viewProj() {
    const w = canvas.clientWidth || 800, h = canvas.clientHeight || 600;
    const ce = Math.cos(cam.el);
    const eye = [cam.target[0] + cam.dist * ce * Math.cos(cam.az), cam.target[1] + cam.dist * Math.sin(cam.el),
      cam.target[2] + cam.dist * ce * Math.sin(cam.az)];
    return mul(perspective(0.8, w / h, 0.05, 100), lookAt(eye, cam.target, [0, 1, 0]));
  }
  let dragging = null;
  canvas.addEventListener("pointerdown", function (e) { dragging = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener("pointerup", function () { dragging = null; });
  canvas.addEventListener("pointermove", function (e) {
    if (!dragging) return;
    cam.az += (e.clientX - dragging[0]) * 0.008;
    cam.el = Math.max(-1.5, Math.min(1.5, cam.el + (e.clientY - dragging[1]) * 0.008));
    dragging = [e.clientX, e.clientY];
    render();
  });
  canvas.addEventListener("wheel", function (e) {
    e.preventDefault();
    cam.dist = Math.max(0.5, Math.min(60, cam.dist * Math.exp(e.deltaY * 0.001)));
    render();
  }, { passive: false });

  // ---- drawing one instant ----
  let lastObjects = [], lastArrows = 0;
  function fmt(x, d) { return (x >= 0 ? " " : "") + x.toFixed(d); }
  function render() {
    const frames = runs.map(function (r) { return frameAt(r, t); });
    drawCalls = 0;
    const objects = [];
    let arrowsDrawn = 0;
    if (gl) {
      const w = canvas.clientWidth || 800, h = canvas.clientHeight || 600;
      if (canvas.width !== w || canvas.height !== h) { canvas.width = w; canvas.height = h; }
      gl.viewport(0, 0, canvas.width, canvas.height);
      gl.clearColor(BACKGROUND[0], BACKGROUND[1], BACKGROUND[2], 1);
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      gl.uniformMatrix4fv(loc.VP, false, viewProj());
      gl.uniform3fv(loc.L, unit([-0.4, 0.8, 0.45]));
      runs.forEach(function (r, ri) {
        const pose = r.pose[frames[ri]], tint = TINTS[ri % TINTS.length];
        // Where two runs' surfaces coincide (the satellite before contact), the first run wins
        // instead of flickering.
        if (ri > 0) { gl.enable(gl.POLYGON_OFFSET_FILL); gl.polygonOffset(1, 1); } else gl.disable(gl.POLYGON_OFFSET_FILL);
        bodies.forEach(function (b) {
          const mi = movingIndex[b.name];
          if (mi === undefined && ri > 0) return; // fixed bodies once
          const M = mi === undefined ? IDENTITY : poseMatrix(pose, mi * 7);
          b.meshes.forEach(function (m, si) {
            const c = b.colors[si];
            draw(m, M, [Math.min(1, c[0] * tint[0]), Math.min(1, c[1] * tint[1]), Math.min(1, c[2] * tint[2])]);
          });
          if (ri === 0) objects.push(b.name);
        });
        const a = r.arrows[frames[ri]];
        for (let k = 0; k < 4; k++) {
          const o = k * 6;
          if (arrow([a[o], a[o + 1], a[o + 2]], [a[o + 3], a[o + 4], a[o + 5]], ARROW_COLORS[k])) arrowsDrawn++;
        }
      });
    }
    lastObjects = objects;
    lastArrows = arrowsDrawn;
    // Overlay.
    let text = "t = " + t.toFixed(2) + " s\n";
    runs.forEach(function (r, ri) {
      const i = frames[ri], c = r.contact[i], fn = r.f_n[i];
      text += (runs.length > 1 ? (ri === 0 ? "[run 1] " : "[run 2, tinted] ") : "") + r.label + "\n" +
        "  frame t   " + r.t[i].toFixed(2) + " s\n" +
        "  contact   L " + (c[0] ? "on " : "off") + "  R " + (c[1] ? "on " : "off") + "\n" +
        "  F_n (N)   L" + fmt(fn[0], 2) + "  R" + fmt(fn[1], 2) + "\n" +
        "  e (m)     " + fmt(r.e[i], 4) + "\n" +
        "  F_Hn (N)  " + fmt(r.f_hn[i], 2) + "\n" +
        (r.has_posture ? "" : "  (no joint angles recorded: initial posture)\n");
    });
    overlay.textContent = text;
    clock.textContent = "t = " + t.toFixed(2) + " / " + tEnd.toFixed(2) + " s";
    slider.value = String(t);
  }
  legend.textContent = "arrows: 1 m = " + D.newtons_per_metre + " N\n" +
    "red: v-guide contact force on the bar\ngreen: commanded hand force per palm\n" +
    "drag: orbit, wheel: zoom" + (gl ? "" : "\nWebGL is not available in this browser");

  function seek(x) { t = Math.max(0, Math.min(tEnd, x)); render(); }
  function tick(now) {
    if (!playing) { lastWall = null; return; }
    if (lastWall !== null) {
      t += ((now - lastWall) / 1000) * speed;
      if (t >= tEnd) { t = tEnd; playing = false; playBtn.textContent = "play"; }
    }
    lastWall = now;
    render();
    if (playing) requestAnimationFrame(tick);
  }
  playBtn.addEventListener("click", function () {
    if (!playing && t >= tEnd) t = 0;
    playing = !playing;
    playBtn.textContent = playing ? "pause" : "play";
    if (playing) requestAnimationFrame(tick);
  });
  speedSel.addEventListener("change", function () { speed = parseFloat(speedSel.value) || 1; });
  slider.addEventListener("input", function () { playing = false; playBtn.textContent = "play"; seek(parseFloat(slider.value)); });
  window.addEventListener("resize", render);

  // The page's own state, for scripts (the browser test reads it from #replay-state).
  function nonBackgroundPixels() {
    if (!gl) return 0;
    const w = canvas.width, h = canvas.height, px = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, px);
    const bg = BACKGROUND.map(function (c) { return Math.round(c * 255); });
    let n = 0;
    for (let i = 0; i < px.length; i += 4)
      if (Math.abs(px[i] - bg[0]) + Math.abs(px[i + 1] - bg[1]) + Math.abs(px[i + 2] - bg[2]) > 12) n++;
    return n;
  }
  function state() {
    return {
      t: t,
      frame_t: runs.map(function (r) { return r.t[frameAt(r, t)]; }),
      t_end: tEnd,
      webgl: !!gl,
      runs: runs.map(function (r) { return { label: r.label, frames: r.t.length, n_samples: r.n_samples, stride: r.stride }; }),
      objects: lastObjects,
      arrows_drawn: lastArrows,
      draw_calls: drawCalls,
      contact: runs.map(function (r) { return r.contact[frameAt(r, t)]; }),
      f_n: runs.map(function (r) { return r.f_n[frameAt(r, t)]; }),
      canvas: [canvas.width, canvas.height],
      non_background_pixels: nonBackgroundPixels(),
    };
  }
  window.replay = { seek: seek, state: state, play: function () { if (!playing) playBtn.click(); } };
  const query = new URLSearchParams(window.location.search);
  seek(query.has("t") ? parseFloat(query.get("t")) || 0 : 0);
  if (query.has("t")) stateEl.textContent = JSON.stringify(state());
})();
