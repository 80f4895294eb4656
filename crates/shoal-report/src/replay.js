// The replay of shoal runs of one scenario (one run, or several algorithms side by side). The
// data (the <script id="run-data"> element) holds:
//   name                        the scenario
//   goal [x, y], hull [length, beam]                       metres, world frame
//   behaviors [name, ...]       behaviour names by number (trajectory.csv's)
//   vehicles [{id, role}]       by id (0 the leader)
//   formations [{name, slots: [[vehicle, x, y]]}]   the original formation first, then the
//                               narrow one; each follower's slot in the leader's body frame
//   obstacles [{id, c:[x,y], r} | {id, p:[x0,y0, x1,y1, ...]}]
//   runs [{algorithm, detail, frames, switches, outcome}], each with
//     detail                    the outcome's sentence
//     frames [[t, delta|null, x, y, heading, behavior, x, y, ...]]   four numbers per vehicle
//     switches [[t, formation]] formation changes the leader commanded
//     outcome {kind, time, vehicle|null}
//     minds (if the decisions were kept) {hulls, samples, full_at?}: what the vehicles knew
//       hulls [[x0, y0, x1, y1, ...]]   every distinct perceived hull, counter-clockwise
//       samples [{t, v, p:[x, y, heading], o, m, r, blind?, c:[heading, speed], k, plan?}]
//         one per vehicle per frame at most: the sonar's believed pose, the fan's opening (rad)
//         and range (m), the ping's per-sector ranges port to starboard (decimetres, 0 where
//         nothing returned), the command, the perceived hulls (indices into hulls) and, while
//         avoiding, the planner's sectors
//         plan {h0, dh | hs, r, a}: headings (first and step, or each), free ranges
//         (decimetres), admissibility as a string of 1 and 0
// The page's address may hold `#t=SECONDS&v=ID&run=ALGORITHM`: what is shown first.
"use strict";
(function () {
  const run = JSON.parse(document.getElementById("run-data").textContent);
  const n = run.vehicles.length;
  // The run shown (the others are drawn over it, fainter, when asked for).
  let cur = run.runs[0], frames = cur.frames, last = frames.length - 1;
  const BEHAVIOR_COLORS = {
    move_to_goal: "#2a9d8f", avoid_obstacle: "#e76f51", keep: "#8ab17d", follow: "#457b9d",
    reform: "#e9c46a", hold: "#6c757d", other: "#b5838d", lost: "#222222",
  };
  const TRAIL_COLORS = ["#1d3557", "#d62828", "#2a9d8f", "#f77f00", "#6a4c93", "#3a86ff", "#8d6e63", "#ff006e"];
  const trailColor = (id) => TRAIL_COLORS[id % TRAIL_COLORS.length];
  const behaviorColor = (b) => BEHAVIOR_COLORS[run.behaviors[b]] || "#999";

  const $ = (id) => document.getElementById(id);
  const scene = $("scene"), plot = $("delta");
  const sctx = scene.getContext("2d"), pctx = plot.getContext("2d");
  const slider = $("slider"), playButton = $("play"), speedSelect = $("speed"), vehicleSelect = $("vehicle");
  $("title").textContent = run.name + " — " + run.runs.map((r) => r.algorithm).join(", ");
  const runSelect = $("run"), overlay = $("overlay");
  for (const r of run.runs) {
    const o = document.createElement("option");
    o.value = r.algorithm;
    o.textContent = r.algorithm;
    runSelect.appendChild(o);
  }
  if (run.runs.length < 2) $("runs").hidden = true;

  for (const v of run.vehicles) {
    const o = document.createElement("option");
    o.value = String(v.id);
    o.textContent = v.id + " (" + v.role + ")";
    vehicleSelect.appendChild(o);
  }
  const legend = $("legend");
  for (const name of run.behaviors) {
    const s = document.createElement("span");
    s.style.setProperty("--c", BEHAVIOR_COLORS[name] || "#999");
    s.textContent = name.replace(/_/g, " ");
    legend.appendChild(s);
  }
  if (run.formations.some((f) => f.slots.length)) {
    const s = document.createElement("span");
    s.style.setProperty("--c", "#ffffff");
    s.textContent = "◇ slot (dotted from its follower)";
    legend.appendChild(s);
  }

  // Each run's decisions per vehicle, in time order.
  for (const r of run.runs) {
    r.byVehicle = run.vehicles.map(() => []);
    if (r.minds) for (const m of r.minds.samples) if (r.byVehicle[m.v]) r.byVehicle[m.v].push(m);
  }
  if (!run.runs.some((r) => r.minds)) $("minds").hidden = true;
  else {
    // The selected vehicle's knowledge, in the legend after the behaviours.
    for (const [name, color] of [["sonar fan", "#8fc1e3"], ["perceived hull", "#9d0191"], ["admissible", "#2b9348"], ["not admissible", "#d00000"], ["command", "#000000"]]) {
      const s = document.createElement("span");
      s.style.setProperty("--c", color);
      s.textContent = name;
      legend.appendChild(s);
    }
  }
  // The latest decision of vehicle `v` at or before `t` in run `r`, if any.
  function mindAt(r, v, t) {
    const ms = r.byVehicle[v];
    if (!ms || !ms.length || ms[0].t > t + 1e-9) return null;
    let lo = 0, hi = ms.length - 1;
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (ms[mid].t <= t + 1e-9) lo = mid; else hi = mid - 1; }
    return ms[lo];
  }

  // State: the frame shown, the vehicle selected, the view (world metres to canvas pixels).
  let index = 0, selected = 0, playing = false, simTime = frames.length ? frames[0][0] : 0;
  const RUN_COLORS = ["#7b2cbf", "#d62828", "#2a9d8f", "#f77f00", "#3a86ff", "#8d6e63"];
  const view = { scale: 1, x: 0, y: 0 };
  const atIn = (fs, k, v) => { const f = fs[k], o = 2 + 4 * v; return { x: f[o], y: f[o + 1], h: f[o + 2], b: f[o + 3] }; };
  const at = (k, v) => atIn(frames, k, v);

  // The scene's extent: obstacles, tracks and goal.
  function bounds() {
    let x0 = run.goal[0], x1 = run.goal[0], y0 = run.goal[1], y1 = run.goal[1];
    const grow = (x, y, r) => { x0 = Math.min(x0, x - r); x1 = Math.max(x1, x + r); y0 = Math.min(y0, y - r); y1 = Math.max(y1, y + r); };
    for (const r of run.runs) for (const f of r.frames) for (let v = 0; v < n; v++) grow(f[2 + 4 * v], f[3 + 4 * v], 0);
    for (const o of run.obstacles) {
      if (o.c) grow(o.c[0], o.c[1], o.r);
      else for (let k = 0; k < o.p.length; k += 2) grow(o.p[k], o.p[k + 1], 0);
    }
    return { x0, x1, y0, y1 };
  }
  const extent = bounds();

  function resize() {
    const dpr = window.devicePixelRatio || 1;
    for (const c of [scene, plot]) {
      c.width = Math.max(1, Math.round(c.clientWidth * dpr));
      c.height = Math.max(1, Math.round(c.clientHeight * dpr));
    }
  }
  function fit() {
    const pad = 20 * (window.devicePixelRatio || 1);
    const w = Math.max(extent.x1 - extent.x0, 1), h = Math.max(extent.y1 - extent.y0, 1);
    view.scale = Math.min((scene.width - 2 * pad) / w, (scene.height - 2 * pad) / h);
    view.x = scene.width / 2 - view.scale * (extent.x0 + extent.x1) / 2;
    view.y = scene.height / 2 + view.scale * (extent.y0 + extent.y1) / 2;
  }
  // World (y up) to canvas (y down).
  const px = (x) => view.x + view.scale * x;
  const py = (y) => view.y - view.scale * y;

  function drawScene() {
    const c = sctx, dpr = window.devicePixelRatio || 1;
    c.setTransform(1, 0, 0, 1, 0, 0);
    c.fillStyle = "#ffffff";
    c.fillRect(0, 0, scene.width, scene.height);
    // Obstacles, numbered as the messages number them.
    c.font = 11 * dpr + "px system-ui, sans-serif";
    c.textAlign = "center";
    c.textBaseline = "middle";
    for (const o of run.obstacles) {
      c.beginPath();
      let cx, cy;
      if (o.c) {
        c.arc(px(o.c[0]), py(o.c[1]), Math.max(o.r * view.scale, 1), 0, 2 * Math.PI);
        cx = o.c[0]; cy = o.c[1];
      } else {
        cx = 0; cy = 0;
        for (let k = 0; k < o.p.length; k += 2) {
          const X = px(o.p[k]), Y = py(o.p[k + 1]);
          if (k === 0) c.moveTo(X, Y); else c.lineTo(X, Y);
          cx += o.p[k]; cy += o.p[k + 1];
        }
        c.closePath();
        cx /= o.p.length / 2; cy /= o.p.length / 2;
      }
      c.fillStyle = "#b8c0c8";
      c.fill();
      c.strokeStyle = "#6c757d";
      c.lineWidth = dpr;
      c.stroke();
      c.fillStyle = "#343a40";
      c.fillText(String(o.id), px(cx), py(cy));
    }
    if ($("mind").checked) drawMind(c, dpr);
    // The goal.
    const gx = px(run.goal[0]), gy = py(run.goal[1]), g = 7 * dpr;
    c.strokeStyle = "#2b9348"; c.lineWidth = 2 * dpr;
    c.beginPath(); c.moveTo(gx - g, gy - g); c.lineTo(gx + g, gy + g); c.moveTo(gx - g, gy + g); c.lineTo(gx + g, gy - g); c.stroke();
    // The other runs up to the same time, dashed, their vehicles hollow.
    if (overlay.checked) {
      run.runs.forEach((r, ri) => {
        if (r === cur || !r.frames.length) return;
        const k = frameIn(r.frames, frames[index][0]);
        c.setLineDash([5 * dpr, 4 * dpr]);
        c.strokeStyle = RUN_COLORS[ri % RUN_COLORS.length];
        c.globalAlpha = 0.6;
        c.lineWidth = 1.2 * dpr;
        for (let v = 0; v < n; v++) {
          c.beginPath();
          for (let j = 0; j <= k; j++) {
            const s = atIn(r.frames, j, v);
            if (j === 0) c.moveTo(px(s.x), py(s.y)); else c.lineTo(px(s.x), py(s.y));
          }
          c.stroke();
        }
        c.setLineDash([]);
        for (let v = 0; v < n; v++) {
          const s = atIn(r.frames, k, v);
          c.beginPath(); c.arc(px(s.x), py(s.y), 4 * dpr, 0, 2 * Math.PI); c.stroke();
        }
        const s0 = atIn(r.frames, k, 0);
        c.globalAlpha = 1;
        c.fillStyle = RUN_COLORS[ri % RUN_COLORS.length];
        c.textAlign = "left";
        c.fillText(r.algorithm, px(s0.x) + 8 * dpr, py(s0.y) + 12 * dpr);
        c.textAlign = "center";
      });
      c.globalAlpha = 1;
    }
    // Trails up to the frame shown.
    for (let v = 0; v < n; v++) {
      c.beginPath();
      for (let k = 0; k <= index; k++) {
        const s = at(k, v);
        if (k === 0) c.moveTo(px(s.x), py(s.y)); else c.lineTo(px(s.x), py(s.y));
      }
      c.strokeStyle = trailColor(v);
      c.globalAlpha = v === selected ? 0.9 : 0.45;
      c.lineWidth = (v === selected ? 2 : 1.2) * dpr;
      c.stroke();
      c.globalAlpha = 1;
    }
    // Where the leader was at each formation switch already made.
    for (const [t, formation] of cur.switches) {
      const k = frameAt(t);
      if (k > index) continue;
      const s = at(k, 0);
      c.fillStyle = "#ffb703"; c.strokeStyle = "#000"; c.lineWidth = dpr;
      c.beginPath(); c.arc(px(s.x), py(s.y), 4 * dpr, 0, 2 * Math.PI); c.fill(); c.stroke();
      c.fillStyle = "#000"; c.textAlign = "left";
      c.fillText(formation + " " + t.toFixed(0) + " s", px(s.x) + 6 * dpr, py(s.y) - 8 * dpr);
      c.textAlign = "center";
    }
    // Each follower's slot in the formation commanded, and a thin line to it from the follower.
    const formation = formationAt(frames[index][0]);
    if (formation && formation.slots.length) {
      const l = at(index, 0), cos = Math.cos(l.h), sin = Math.sin(l.h), r = 4 * dpr;
      c.lineWidth = dpr;
      for (const [v, dx, dy] of formation.slots) {
        if (v >= n) continue;
        const sx = px(l.x + cos * dx - sin * dy), sy = py(l.y + sin * dx + cos * dy), f = at(index, v);
        c.strokeStyle = trailColor(v);
        c.setLineDash([2 * dpr, 3 * dpr]);
        c.beginPath(); c.moveTo(px(f.x), py(f.y)); c.lineTo(sx, sy); c.stroke();
        c.setLineDash([]);
        c.beginPath(); c.moveTo(sx, sy - r); c.lineTo(sx + r, sy); c.lineTo(sx, sy + r); c.lineTo(sx - r, sy); c.closePath(); c.stroke();
      }
    }
    // Each vehicle's hull, coloured by its behaviour, with its heading.
    const [length, beam] = run.hull;
    for (let v = 0; v < n; v++) {
      const s = at(index, v);
      const L = Math.max(length * view.scale, 10 * dpr), B = Math.max(beam * view.scale, 4 * dpr);
      c.save();
      c.translate(px(s.x), py(s.y));
      c.rotate(-s.h);
      c.beginPath();
      c.ellipse(0, 0, L / 2, B / 2, 0, 0, 2 * Math.PI);
      c.fillStyle = behaviorColor(s.b);
      c.fill();
      c.strokeStyle = v === selected ? "#000" : trailColor(v);
      c.lineWidth = (v === selected ? 2.5 : 1.5) * dpr;
      c.stroke();
      c.beginPath(); c.moveTo(0, 0); c.lineTo(L, 0); c.stroke();
      c.restore();
      c.fillStyle = "#000";
      c.fillText(String(v), px(s.x), py(s.y) - B - 6 * dpr);
    }
    // Where the run ended badly, once the slider is there.
    const out = cur.outcome;
    if (out && out.vehicle !== null && out.kind !== "reached" && frames[index][0] >= out.time - 1e-9) {
      const s = at(index, out.vehicle), r = 9 * dpr;
      c.strokeStyle = "#d00000"; c.lineWidth = 3 * dpr;
      c.beginPath(); c.arc(px(s.x), py(s.y), r, 0, 2 * Math.PI); c.stroke();
      c.fillStyle = "#d00000"; c.textAlign = "left";
      c.fillText(out.kind.replace(/_/g, " ") + " (vehicle " + out.vehicle + ")", px(s.x) + r + 4 * dpr, py(s.y));
      c.textAlign = "center";
    }
  }

  // What the selected vehicle knew at its latest decision: the hulls it perceives (dashed), its
  // sonar fan out to each sector's range, its planner's sectors while avoiding (a tick at each
  // sector's free range, green if admissible, red if not) and the heading it commanded.
  function drawMind(c, dpr) {
    const m = cur.minds && mindAt(cur, selected, frames[index][0]);
    if (!m) return;
    c.save();
    c.setLineDash([4 * dpr, 3 * dpr]);
    c.strokeStyle = "#9d0191"; c.fillStyle = "rgba(157, 1, 145, 0.12)"; c.lineWidth = 1.3 * dpr;
    for (const id of m.k) {
      const h = cur.minds.hulls[id];
      if (!h || h.length < 2) continue;
      c.beginPath();
      for (let j = 0; j < h.length; j += 2) { if (j === 0) c.moveTo(px(h[j]), py(h[j + 1])); else c.lineTo(px(h[j]), py(h[j + 1])); }
      c.closePath(); c.fill(); c.stroke();
    }
    c.setLineDash([]);
    const [x, y, heading] = m.p, count = m.r.length, w = count ? m.o / count : 0;
    if (!m.blind) {
      for (let i = 0; i < count; i++) {
        // Sector 0 is the port-most; canvas angles run clockwise, world angles counter-clockwise.
        const mid = heading + m.o / 2 - w * (i + 0.5), range = m.r[i] ? m.r[i] / 10 : m.m;
        c.beginPath();
        c.moveTo(px(x), py(y));
        c.arc(px(x), py(y), Math.max(range * view.scale, 1), -(mid + w / 2), -(mid - w / 2));
        c.closePath();
        c.fillStyle = m.r[i] ? "rgba(0, 119, 182, 0.28)" : "rgba(0, 119, 182, 0.10)";
        c.fill();
      }
    }
    if (m.plan) {
      // Each sector's free range as a tick, and its admissibility again on a band a quarter of
      // the fan out, where a short range would hide it under the vehicle.
      const p = m.plan, band = Math.max(0.25 * m.m * view.scale, 14 * dpr);
      for (let i = 0; i < p.r.length; i++) {
        const h = p.hs ? p.hs[i] : p.h0 + p.dh * i, r = p.r[i] / 10;
        const ex = x + r * Math.cos(h), ey = y + r * Math.sin(h), tw = 0.5 * w * Math.max(r, 1);
        c.strokeStyle = p.a[i] === "1" ? "#2b9348" : "#d00000";
        c.lineWidth = 2 * dpr;
        c.beginPath();
        c.moveTo(px(ex - tw * Math.sin(h)), py(ey + tw * Math.cos(h)));
        c.lineTo(px(ex + tw * Math.sin(h)), py(ey - tw * Math.cos(h)));
        c.stroke();
        c.lineWidth = 4 * dpr;
        c.beginPath();
        c.arc(px(x), py(y), band, -(h + w / 2), -(h - w / 2));
        c.stroke();
      }
    }
    // The command, as long as the fan is deep when way is on.
    const len = (m.c[1] > 0 ? 0.5 : 0.2) * m.m;
    c.strokeStyle = "#000"; c.lineWidth = 2.5 * dpr;
    c.beginPath(); c.moveTo(px(x), py(y)); c.lineTo(px(x + len * Math.cos(m.c[0])), py(y + len * Math.sin(m.c[0]))); c.stroke();
    c.restore();
  }

  // δ against time, the frame shown as a cursor, switches as dashed lines.
  function drawDelta() {
    const c = pctx, dpr = window.devicePixelRatio || 1, w = plot.width, h = plot.height;
    const left = 46 * dpr, right = 10 * dpr, top = 8 * dpr, bottom = 20 * dpr;
    c.setTransform(1, 0, 0, 1, 0, 0);
    c.fillStyle = "#fff"; c.fillRect(0, 0, w, h);
    if (!frames.length) return;
    let t0 = Infinity, t1 = -Infinity, dmax = 0;
    for (const r of run.runs) {
      if (!r.frames.length) continue;
      t0 = Math.min(t0, r.frames[0][0]);
      t1 = Math.max(t1, r.frames[r.frames.length - 1][0]);
      for (const f of r.frames) if (f[1] !== null) dmax = Math.max(dmax, f[1]);
    }
    t1 = Math.max(t1, t0 + 1e-9);
    dmax = dmax > 0 ? dmax * 1.1 : 1;
    const X = (t) => left + (w - left - right) * (t - t0) / (t1 - t0);
    const Y = (d) => h - bottom - (h - top - bottom) * d / dmax;
    c.strokeStyle = "#adb5bd"; c.lineWidth = dpr;
    c.beginPath(); c.moveTo(left, top); c.lineTo(left, h - bottom); c.lineTo(w - right, h - bottom); c.stroke();
    c.fillStyle = "#333"; c.font = 10 * dpr + "px system-ui, sans-serif"; c.textAlign = "right"; c.textBaseline = "middle";
    c.fillText(dmax.toFixed(1) + " m", left - 4 * dpr, top + 4 * dpr);
    c.fillText("δ", left - 4 * dpr, (top + h - bottom) / 2);
    c.textAlign = "center"; c.textBaseline = "top";
    c.fillText(t0.toFixed(0) + " s", left, h - bottom + 4 * dpr);
    c.fillText(t1.toFixed(0) + " s", w - right - 12 * dpr, h - bottom + 4 * dpr);
    c.setLineDash([4 * dpr, 3 * dpr]); c.strokeStyle = "#ffb703";
    for (const [t] of cur.switches) { c.beginPath(); c.moveTo(X(t), top); c.lineTo(X(t), h - bottom); c.stroke(); }
    c.setLineDash([]);
    // The run shown last, on top, and bolder.
    const order = run.runs.map((r, ri) => ri).filter((ri) => run.runs[ri] !== cur);
    order.push(run.runs.indexOf(cur));
    for (const ri of order) {
      const r = run.runs[ri], mine = r === cur;
      c.strokeStyle = RUN_COLORS[ri % RUN_COLORS.length];
      c.globalAlpha = mine ? 1 : 0.5;
      c.lineWidth = (mine ? 1.8 : 1) * dpr;
      c.beginPath();
      let pen = false;
      for (const f of r.frames) {
        if (f[1] === null) { pen = false; continue; }
        if (pen) c.lineTo(X(f[0]), Y(f[1])); else c.moveTo(X(f[0]), Y(f[1]));
        pen = true;
      }
      c.stroke();
    }
    c.globalAlpha = 1;
    c.strokeStyle = "#d62828"; c.lineWidth = 1.5 * dpr;
    const tx = X(frames[index][0]);
    c.beginPath(); c.moveTo(tx, top); c.lineTo(tx, h - bottom); c.stroke();
  }

  // The formation the leader commanded at `t`: the latest switch's, or the original.
  function formationAt(t) {
    let name = null;
    for (const [ts, f] of cur.switches) if (ts <= t + 1e-9) name = f;
    return run.formations.find((f) => f.name === name) || run.formations[0];
  }

  // The last frame of `fs` at or before `t` (the first if none is).
  function frameIn(fs, t) {
    let lo = 0, hi = fs.length - 1;
    while (lo < hi) { const mid = (lo + hi + 1) >> 1; if (fs[mid][0] <= t) lo = mid; else hi = mid - 1; }
    return lo;
  }
  const frameAt = (t) => frameIn(frames, t);

  // Shows the run of `algorithm` at the time shown now.
  function useRun(algorithm) {
    const r = run.runs.find((x) => x.algorithm === algorithm);
    if (!r || r === cur || !r.frames.length) return;
    const t = frames.length ? frames[index][0] : 0;
    cur = r; frames = r.frames; last = frames.length - 1;
    slider.max = String(Math.max(last, 0));
    runSelect.value = r.algorithm;
    $("detail").textContent = r.detail;
    index = frameAt(t);
    show(index);
  }

  function draw() {
    if (!frames.length) return;
    drawScene();
    drawDelta();
    const f = frames[index], s = at(index, selected);
    const delta = f[1] === null ? "—" : f[1].toFixed(2) + " m";
    const full = cur.minds && cur.minds.full_at !== undefined && f[0] > cur.minds.full_at
      ? "   (decisions kept until " + cur.minds.full_at.toFixed(0) + " s)" : "";
    $("time").textContent = "t = " + f[0].toFixed(1) + " s   δ = " + delta + full;
    vehicleSelect.title = "vehicle " + selected + ": " + run.behaviors[s.b].replace(/_/g, " ") +
      " at (" + s.x.toFixed(1) + ", " + s.y.toFixed(1) + ")";
    slider.value = String(index);
    playButton.textContent = playing ? "pause" : "play";
  }

  function show(k) {
    index = Math.max(0, Math.min(last, k));
    simTime = frames.length ? frames[index][0] : 0;
    draw();
  }
  function select(id) {
    if (id >= 0 && id < n) { selected = id; vehicleSelect.value = String(id); draw(); }
  }

  let lastStamp = null;
  function tick(stamp) {
    if (!playing) { lastStamp = null; return; }
    if (lastStamp !== null) {
      simTime += (stamp - lastStamp) / 1000 * Number(speedSelect.value);
      const k = frameAt(simTime);
      if (k >= last) { index = last; playing = false; draw(); return; }
      if (k !== index) { index = k; draw(); }
    }
    lastStamp = stamp;
    requestAnimationFrame(tick);
  }
  function setPlaying(on) {
    playing = on && index < last;
    draw();
    if (playing) requestAnimationFrame(tick);
  }

  playButton.addEventListener("click", () => setPlaying(!playing));
  $("back").addEventListener("click", () => { setPlaying(false); show(index - 1); });
  $("forward").addEventListener("click", () => { setPlaying(false); show(index + 1); });
  $("fit").addEventListener("click", () => { fit(); draw(); });
  slider.addEventListener("input", () => show(Number(slider.value)));
  runSelect.addEventListener("change", () => useRun(runSelect.value));
  overlay.addEventListener("change", () => draw());
  $("mind").addEventListener("change", () => draw());
  vehicleSelect.addEventListener("change", () => select(Number(vehicleSelect.value)));
  window.addEventListener("keydown", (e) => {
    if (e.target && e.target.tagName === "SELECT") return;
    if (e.key === " ") { e.preventDefault(); setPlaying(!playing); }
    else if (e.key === "ArrowLeft") { setPlaying(false); show(index - 1); }
    else if (e.key === "ArrowRight") { setPlaying(false); show(index + 1); }
  });
  // Pan by dragging, zoom with the wheel about the pointer.
  let drag = null;
  scene.addEventListener("pointerdown", (e) => { drag = { x: e.clientX, y: e.clientY }; scene.setPointerCapture(e.pointerId); });
  scene.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const dpr = window.devicePixelRatio || 1;
    view.x += (e.clientX - drag.x) * dpr; view.y += (e.clientY - drag.y) * dpr;
    drag = { x: e.clientX, y: e.clientY };
    draw();
  });
  scene.addEventListener("pointerup", () => { drag = null; });
  scene.addEventListener("wheel", (e) => {
    e.preventDefault();
    const dpr = window.devicePixelRatio || 1, r = scene.getBoundingClientRect();
    const mx = (e.clientX - r.left) * dpr, my = (e.clientY - r.top) * dpr;
    const k = Math.exp(-e.deltaY * 0.0015);
    view.x = mx - (mx - view.x) * k; view.y = my - (my - view.y) * k; view.scale *= k;
    draw();
  }, { passive: false });
  window.addEventListener("resize", () => { resize(); fit(); draw(); });

  // The address's time and vehicle, if given (on opening, and when the address changes).
  function follow(start) {
    const hash = new URLSearchParams(window.location.hash.slice(1));
    if (hash.has("run")) useRun(hash.get("run"));
    if (hash.has("v")) select(Number(hash.get("v")));
    if (hash.has("t") && frames.length) show(frameAt(Number(hash.get("t"))));
    else if (start) show(0);
  }
  slider.max = String(Math.max(last, 0));
  $("detail").textContent = cur.detail;
  resize();
  fit();
  follow(true);
  window.addEventListener("hashchange", () => { setPlaying(false); follow(false); });
  // For scripts driving the page (the browser test): what is shown, and how to change it.
  window.replay = {
    get frames() { return frames.length; },
    frame: () => index,
    time: () => (frames.length ? frames[index][0] : 0),
    selected: () => selected,
    // The selected vehicle's decision drawn now, if any (its time, vehicle, sectors, hulls).
    mind: () => { const m = cur.minds && mindAt(cur, selected, frames.length ? frames[index][0] : 0); return m ? { t: m.t, v: m.v, sectors: m.r.length, hulls: m.k.length, plan: !!m.plan } : null; },
    playing: () => playing,
    run: () => cur.algorithm,
    useRun,
    // The canvas point `d` metres ahead of the selected vehicle's sonar at its decision drawn
    // now (null if there is none).
    mindPoint: (d) => { const m = cur.minds && mindAt(cur, selected, frames.length ? frames[index][0] : 0); return m ? [px(m.p[0] + d * Math.cos(m.p[2])), py(m.p[1] + d * Math.sin(m.p[2]))] : null; },
    // Where vehicle `v` is drawn in the frame shown, in canvas pixels.
    canvasPoint: (v) => { const s = at(index, v); return [px(s.x), py(s.y)]; },
    show, select,
  };
})();
