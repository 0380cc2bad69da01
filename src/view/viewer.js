// tangent's plan viewer: flat-shaded triangles on a 2-D canvas, sorted
// back to front (painter's algorithm), z up as in ROS. Drag to turn, wheel
// to zoom, the slider or Play to move in time. `#t=SECONDS` (or `#t=end`)
// in the address opens the page at that time.
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("tangent-data").textContent);
  const canvas = document.getElementById("view");
  const ctx = canvas.getContext("2d");
  const slider = document.getElementById("slider");
  const timeLabel = document.getElementById("time");
  const playButton = document.getElementById("play");
  const speed = document.getElementById("speed");
  const n = data.times.length;
  slider.max = String(n - 1);

  const ROBOT = [232, 137, 43], OBSTACLE = [120, 144, 170], FLOOR = [200, 204, 210], MARK = [214, 39, 40];
  const light = normalize([0.4, -0.5, 0.8]);
  const mark = data.mark;

  // Pose i of frame list f: 12 numbers (rotation rows, translation).
  function apply(p, o, x, y, z) {
    return [p[o] * x + p[o + 1] * y + p[o + 2] * z + p[o + 9],
            p[o + 3] * x + p[o + 4] * y + p[o + 5] * z + p[o + 10],
            p[o + 6] * x + p[o + 7] * y + p[o + 8] * z + p[o + 11]];
  }
  function normalize(v) { const l = Math.hypot(v[0], v[1], v[2]) || 1; return [v[0] / l, v[1] / l, v[2] / l]; }
  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

  // World vertices of a body at frame index k.
  function bodyVertices(body, k) {
    const pos = body.positions, out = new Array(pos.length / 3);
    if (body.frame === 0) {
      for (let i = 0; i < out.length; i++) out[i] = [pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]];
    } else {
      const f = data.frames[k], o = 12 * (body.frame - 1);
      for (let i = 0; i < out.length; i++) out[i] = apply(f, o, pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
    }
    return out;
  }
  const obstacleVertices = data.obstacles.map(function (o) {
    const out = [];
    for (let i = 0; i < o.positions.length; i += 3) out.push([o.positions[i], o.positions[i + 1], o.positions[i + 2]]);
    return out;
  });

  // The camera looks at the centre of everything at the start.
  const centre = (function () {
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    function add(v) { for (let a = 0; a < 3; a++) { lo[a] = Math.min(lo[a], v[a]); hi[a] = Math.max(hi[a], v[a]); } }
    data.bodies.forEach(function (b) { bodyVertices(b, 0).forEach(add); });
    data.tip.forEach(add);
    add(data.goal);
    data.obstacles.forEach(function (o, i) { if (o.kind === "solid") obstacleVertices[i].forEach(add); });
    if (!(lo[0] <= hi[0])) return { c: [0, 0, 0], r: 1 };
    return { c: [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2],
             r: Math.max(0.05, Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2) };
  })();
  const camera = { yaw: -0.9, pitch: 0.45, distance: 2.4 * centre.r };

  function viewBasis() {
    const cy = Math.cos(camera.yaw), sy = Math.sin(camera.yaw), cp = Math.cos(camera.pitch), sp = Math.sin(camera.pitch);
    const back = [cp * cy, cp * sy, sp]; // from the target to the eye
    const right = normalize(cross([0, 0, 1], back));
    const up = cross(back, right);
    const eye = [centre.c[0] + camera.distance * back[0], centre.c[1] + camera.distance * back[1], centre.c[2] + camera.distance * back[2]];
    return { back: back, right: right, up: up, eye: eye };
  }

  let frame = 0;
  function draw() {
    const dpr = window.devicePixelRatio || 1;
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr); canvas.height = Math.round(h * dpr);
    }
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = "#f4f5f7";
    ctx.fillRect(0, 0, w, h);
    const v = viewBasis(), focal = 0.9 * Math.min(w, h);
    function project(p) {
      const d = sub(p, v.eye), z = -dot(d, v.back);
      const s = focal / Math.max(z, 1e-3);
      return [w / 2 + s * dot(d, v.right), h / 2 - s * dot(d, v.up), z];
    }
    const tris = [];
    function addMesh(vertices, indices, colour, alpha) {
      const p = vertices.map(project);
      for (let i = 0; i < indices.length; i += 3) {
        const a = indices[i], b = indices[i + 1], c = indices[i + 2];
        const nrm = normalize(cross(sub(vertices[b], vertices[a]), sub(vertices[c], vertices[a])));
        const shade = 0.45 + 0.55 * Math.abs(dot(nrm, light));
        tris.push({ p: [p[a], p[b], p[c]], z: (p[a][2] + p[b][2] + p[c][2]) / 3, colour: colour, shade: shade, alpha: alpha });
      }
    }
    const marked = mark && Math.abs(data.times[frame] - mark.t) <= 0.5 * (data.times[n - 1] - data.times[0]) / Math.max(n - 1, 1) + 1e-12;
    data.obstacles.forEach(function (o, i) {
      const hit = mark && mark.with.kind === "obstacle" && mark.with.name === o.name;
      addMesh(obstacleVertices[i], o.indices, hit ? MARK : (o.kind === "half_space" ? FLOOR : OBSTACLE), o.kind === "half_space" ? 0.55 : 0.9);
    });
    data.bodies.forEach(function (b) {
      const hit = marked && (b.link === mark.link || (mark.with.kind === "link" && mark.with.name === b.link));
      addMesh(bodyVertices(b, frame), b.indices, hit ? MARK : ROBOT, 1.0);
    });
    // The marked link where the mark is, as a ghost, whatever the time.
    if (mark && !marked) {
      const k = nearestFrame(mark.t);
      data.bodies.forEach(function (b) { if (b.link === mark.link) addMesh(bodyVertices(b, k), b.indices, MARK, 0.3); });
    }
    tris.sort(function (a, b) { return b.z - a.z; });
    for (const t of tris) {
      if (t.p[0][2] <= 0 || t.p[1][2] <= 0 || t.p[2][2] <= 0) continue;
      const c = t.colour;
      ctx.fillStyle = "rgba(" + Math.round(c[0] * t.shade) + "," + Math.round(c[1] * t.shade) + "," + Math.round(c[2] * t.shade) + "," + t.alpha + ")";
      ctx.beginPath();
      ctx.moveTo(t.p[0][0], t.p[0][1]); ctx.lineTo(t.p[1][0], t.p[1][1]); ctx.lineTo(t.p[2][0], t.p[2][1]);
      ctx.closePath(); ctx.fill();
    }
    // The tip's path, the goal, the via points and the tip now.
    ctx.lineWidth = 2; ctx.strokeStyle = "#1f4e9c"; ctx.beginPath();
    for (let i = 0; i < data.path.length; i += 3) {
      const q = project([data.path[i], data.path[i + 1], data.path[i + 2]]);
      if (i === 0) ctx.moveTo(q[0], q[1]); else ctx.lineTo(q[0], q[1]);
    }
    ctx.stroke();
    function dot2(p, r, fill) { const q = project(p); ctx.fillStyle = fill; ctx.beginPath(); ctx.arc(q[0], q[1], r, 0, 2 * Math.PI); ctx.fill(); }
    const g = project(data.goal);
    ctx.strokeStyle = "#2e7d32"; ctx.lineWidth = 3; ctx.beginPath();
    ctx.moveTo(g[0] - 7, g[1] - 7); ctx.lineTo(g[0] + 7, g[1] + 7); ctx.moveTo(g[0] + 7, g[1] - 7); ctx.lineTo(g[0] - 7, g[1] + 7); ctx.stroke();
    data.via.forEach(function (p) { dot2(p, 5, "#7b1fa2"); });
    if (mark) { const q = project(data.tip[nearestFrame(mark.t)]); ctx.strokeStyle = "#c62828"; ctx.lineWidth = 2; ctx.beginPath(); ctx.arc(q[0], q[1], 9, 0, 2 * Math.PI); ctx.stroke(); }
    dot2(data.tip[frame], 4, "#111");
    timeLabel.textContent = "t = " + data.times[frame].toFixed(4) + " / " + data.T.toFixed(4) + " s";
  }

  function nearestFrame(t) {
    let best = 0;
    for (let i = 1; i < n; i++) if (Math.abs(data.times[i] - t) < Math.abs(data.times[best] - t)) best = i;
    return best;
  }
  function show(k) { frame = Math.max(0, Math.min(n - 1, k)); slider.value = String(frame); draw(); }

  // Words: what the plan is and what is marked.
  const info = document.getElementById("info");
  function line(text, cls) { const d = document.createElement("div"); d.textContent = text; if (cls) d.className = cls; info.appendChild(d); }
  line(data.title + ": " + data.status + ", " + data.method + ", T = " + data.T.toFixed(4) + " s" + (data.via.length ? ", " + data.via.length + " via point(s)" : ""));
  if (data.reason) line(data.reason);
  if (mark) {
    line(mark.kind === "first_contact"
      ? "first contact at t = " + mark.t.toFixed(4) + " s: " + mark.link + " with " + mark.with.name + " (depth " + mark.depth.toExponential(2) + " m)"
      : "closest approach at t = " + mark.t.toFixed(4) + " s: " + mark.link + " to " + mark.with.name + ", " + mark.distance.toFixed(4) + " m", "mark");
    const tick = document.createElement("option"); tick.value = String(nearestFrame(mark.t));
    document.getElementById("ticks").appendChild(tick);
  } else {
    document.getElementById("jump").disabled = true;
  }
  line("drag to turn, wheel to zoom");

  slider.addEventListener("input", function () { show(Number(slider.value)); });
  document.getElementById("jump").addEventListener("click", function () { if (mark) show(nearestFrame(mark.t)); });
  let playing = false, startWall = 0, startT = 0;
  function tick(now) {
    if (!playing) return;
    const t = startT + Number(speed.value) * (now - startWall) / 1000;
    if (t >= data.times[n - 1]) { show(n - 1); playing = false; playButton.textContent = "Play"; return; }
    show(nearestFrame(t));
    requestAnimationFrame(tick);
  }
  playButton.addEventListener("click", function () {
    playing = !playing;
    playButton.textContent = playing ? "Pause" : "Play";
    if (playing) {
      if (frame === n - 1) show(0);
      startWall = performance.now(); startT = data.times[frame];
      requestAnimationFrame(tick);
    }
  });
  let drag = null;
  canvas.addEventListener("mousedown", function (e) { drag = [e.clientX, e.clientY]; });
  window.addEventListener("mouseup", function () { drag = null; });
  window.addEventListener("mousemove", function (e) {
    if (!drag) return;
    camera.yaw -= 0.008 * (e.clientX - drag[0]);
    camera.pitch = Math.max(-1.5, Math.min(1.5, camera.pitch + 0.008 * (e.clientY - drag[1])));
    drag = [e.clientX, e.clientY]; draw();
  });
  canvas.addEventListener("wheel", function (e) { e.preventDefault(); camera.distance *= Math.exp(0.001 * e.deltaY); draw(); }, { passive: false });
  window.addEventListener("resize", draw);

  const m = /t=([^&]+)/.exec(window.location.hash);
  show(m ? (m[1] === "end" ? n - 1 : nearestFrame(Number(m[1]))) : 0);
})();
