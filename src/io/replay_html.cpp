#include "covsim/io/replay_html.hpp"

namespace covsim {

const std::string& replay_html_head() {
  static const std::string head = R"HTML(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>covsim replay</title>
<style>
body{font:13px sans-serif;margin:8px;background:#f4f4f4;color:#222}
#bar{display:flex;gap:6px;align-items:center;margin-bottom:6px;width:1100px}
#bar input[type=range]{flex:1}
#main{display:flex;gap:8px;align-items:flex-start}
canvas{background:#fff;border:1px solid #bbb;display:block}
#side{display:flex;flex-direction:column;gap:6px;width:440px}
#info,#events{background:#fff;border:1px solid #bbb;padding:4px 6px;white-space:pre;font:12px monospace;overflow:hidden}
#info{height:130px}#events{height:110px}
#tip{position:absolute;pointer-events:none;background:#fffe;border:1px solid #888;padding:3px 5px;font:12px monospace;white-space:pre;display:none}
</style></head>
<body data-ok="0">
<div id="bar"><button id="play">play</button><button id="back" title="step back (left arrow)">&#9664;</button><button id="fwd" title="step forward (right arrow)">&#9654;</button>
<label>speed <select id="speed"></select></label><input id="slider" type="range" min="0" step="any"><span id="clock"></span></div>
<div id="main"><canvas id="map" width="640" height="640"></canvas>
<div id="side"><canvas id="plots" width="440" height="380"></canvas><div id="info"></div><div id="events"></div></div></div>
<div id="tip"></div>
<script>
"use strict";
const DATA = )HTML";
  return head;
}

const std::string& replay_html_tail() {
  static const std::string tail = R"HTML(;
window.addEventListener("error", e => { document.body.dataset.ok = "error: " + e.message; });
const D = DATA, T = D.t, N = D.robots.length, last = T.length - 1;
const [X0, Y0, X1, Y1] = D.domain, PAD = 10;
const map = document.getElementById("map"), mc = map.getContext("2d");
const S = Math.min((map.width - 2 * PAD) / (X1 - X0), (map.height - 2 * PAD) / (Y1 - Y0));
const px = x => PAD + (x - X0) * S, py = y => PAD + (Y1 - y) * S;
const rgb = (c, a) => "rgba(" + c[0] + "," + c[1] + "," + c[2] + "," + (a === undefined ? 1 : a) + ")";
const fmt = (v, d) => v === null ? "-" : v.toFixed(d);

// Keyframes: runs (count, value) of each frame's XOR with the one before.
const K = D.keyframes, cells = K.nx * K.ny, frames = [];
{
  const bin = atob(K.rle);
  let prev = new Uint8Array(cells), f = new Uint8Array(cells), at = 0;
  for (let i = 0; i < bin.length; i += 2) {
    const n = bin.charCodeAt(i), v = bin.charCodeAt(i + 1);
    for (let j = 0; j < n; ++j, ++at) f[at] = prev[at] ^ v;
    if (at === cells) { frames.push(f); prev = f; f = new Uint8Array(cells); at = 0; }
  }
}
// Uncovered dark, covered pale; no robot's colour is among them.
const level = [];
for (let l = 0; l <= K.top; ++l) {
  const s = l / K.top;
  level.push([Math.round(40 + 200 * s), Math.round(30 + 210 * s), Math.round(70 + 120 * s)]);
}
const kcanvas = document.createElement("canvas");
kcanvas.width = K.nx; kcanvas.height = K.ny;
const kctx = kcanvas.getContext("2d"), kimg = kctx.createImageData(K.nx, K.ny);
let drawnFrame = -1;
function keyframe(k) {
  if (k === drawnFrame) return;
  const f = frames[k];
  for (let iy = 0; iy < K.ny; ++iy) for (let ix = 0; ix < K.nx; ++ix) {
    const v = f[iy * K.nx + ix], o = 4 * ((K.ny - 1 - iy) * K.nx + ix);
    // Blocks with no cell of D lie in an obstacle: its colour.
    const c = v === 255 ? [85, 85, 85] : level[Math.min(v, K.top)];
    kimg.data[o] = c[0]; kimg.data[o + 1] = c[1]; kimg.data[o + 2] = c[2]; kimg.data[o + 3] = 255;
  }
  kctx.putImageData(kimg, 0, 0);
  drawnFrame = k;
}
// The last index of `a` (ascending) at or before t.
function at(a, t) {
  let lo = 0, hi = a.length - 1;
  if (t < a[0]) return 0;
  while (lo < hi) { const m = (lo + hi + 1) >> 1; if (a[m] <= t + 1e-9) lo = m; else hi = m - 1; }
  return lo;
}

// The plots: E, the closest pair and the closest obstacle, drawn once; the cursor each frame.
const plots = document.getElementById("plots"), pc = plots.getContext("2d");
const G = D.global, tEnd = Math.max(T[last], G.t[G.t.length - 1]);
const panels = [
  {key: "E", label: "E(t)", lo: 0, line: null},
  {key: "pair", label: "min pair distance [m]", lo: 0, line: D.r},
  {key: "clear", label: "min obstacle clearance [m]", lo: 0, line: D.r}];
const PW = plots.width - 50, PH = plots.height / 3 - 32;
const backdrop = document.createElement("canvas");
backdrop.width = plots.width; backdrop.height = plots.height;
{
  const b = backdrop.getContext("2d");
  b.fillStyle = "#fff"; b.fillRect(0, 0, plots.width, plots.height);
  panels.forEach((p, k) => {
    const v = G[p.key].filter(x => x !== null);
    let hi = v.length ? Math.max(...v) : 1;
    if (p.line !== null) hi = Math.max(hi, p.line);
    p.hi = hi > p.lo ? hi * 1.05 : p.lo + 1;
    p.top = k * (PH + 30) + 16;
    const X = t => 40 + t / tEnd * PW, Y = v => p.top + PH - (v - p.lo) / (p.hi - p.lo) * PH;
    b.strokeStyle = "#999"; b.strokeRect(40, p.top, PW, PH);
    b.fillStyle = "#222"; b.font = "12px sans-serif";
    b.fillText(p.label, 44, p.top - 4);
    b.fillText(p.hi.toPrecision(3), 2, p.top + 10); b.fillText(String(p.lo), 2, p.top + PH);
    if (k === 2) b.fillText(tEnd.toFixed(0) + " s", 40 + PW - 30, p.top + PH + 14);
    if (p.line !== null) {
      b.strokeStyle = "#d33"; b.setLineDash([4, 3]); b.beginPath();
      b.moveTo(40, Y(p.line)); b.lineTo(40 + PW, Y(p.line)); b.stroke(); b.setLineDash([]);
    }
    b.strokeStyle = "#1f77b4"; b.beginPath();
    let pen = false;
    G.t.forEach((t, i) => {
      const y = G[p.key][i];
      if (y === null) { pen = false; return; }
      if (pen) b.lineTo(X(t), Y(y)); else b.moveTo(X(t), Y(y));
      pen = true;
    });
    b.stroke();
  });
}
function drawPlots(t) {
  pc.drawImage(backdrop, 0, 0);
  const i = at(G.t, t), x = 40 + t / tEnd * PW;
  pc.strokeStyle = "#000"; pc.lineWidth = 1.5;
  panels.forEach(p => {
    pc.beginPath(); pc.moveTo(x, p.top); pc.lineTo(x, p.top + PH); pc.stroke();
    pc.fillStyle = "#000";
    const v = G[p.key][i];
    pc.fillText(v === null ? "-" : v.toPrecision(4), Math.min(x + 4, 40 + PW - 50), p.top + 12);
  });
  pc.lineWidth = 1;
}

// The waypoint robot r heads for at t: its last event at or before t, when that sent it.
function waypoint(r, t) {
  let w = null;
  for (const e of D.events) {
    if (e[0] > t) break;
    if (e[2] === r) w = e[1].startsWith("sent") ? e : null;
  }
  return w;
}

let t = 0, playing = false, speed = 1, pinned = null;
const slider = document.getElementById("slider"), clock = document.getElementById("clock");
slider.max = tEnd;
function drawMap(t) {
  const i = at(T, t);
  mc.fillStyle = "#fff"; mc.fillRect(0, 0, map.width, map.height);
  keyframe(at(K.t, t));
  mc.imageSmoothingEnabled = false;
  mc.drawImage(kcanvas, px(K.x0), py(K.y0 + K.ny * K.h), K.nx * K.h * S, K.ny * K.h * S);
  mc.strokeStyle = "#000"; mc.lineWidth = 2;
  mc.strokeRect(px(X0), py(Y1), (X1 - X0) * S, (Y1 - Y0) * S);
  mc.lineWidth = 1;
  for (const [x, y, r] of D.obstacles) {
    mc.fillStyle = "#555"; mc.beginPath(); mc.arc(px(x), py(y), r * S, 0, 2 * Math.PI); mc.fill();
  }
  D.robots.forEach((R, r) => {
    const c = D.colours[r];
    mc.strokeStyle = rgb(c, 0.7); mc.beginPath();
    for (let j = 0; j <= i; ++j) (j ? mc.lineTo : mc.moveTo).call(mc, px(R.x[j]), py(R.y[j]));
    mc.stroke();
  });
  // The cones and waypoints within D, where the camera's footprint counts.
  mc.save(); mc.beginPath(); mc.rect(px(X0), py(Y1), (X1 - X0) * S, (Y1 - Y0) * S); mc.clip();
  D.robots.forEach((R, r) => {
    const c = D.colours[r], x = px(R.x[i]), y = py(R.y[i]), th = R.theta[i];
    mc.fillStyle = rgb(c, 0.18); mc.strokeStyle = rgb(c, 0.9); mc.beginPath();
    if (D.disk) mc.arc(x, y, D.R * S, 0, 2 * Math.PI);
    else { mc.moveTo(x, y); mc.arc(x, y, D.R * S, -th - D.alpha, -th + D.alpha); mc.closePath(); }
    mc.fill(); mc.stroke();
    const w = waypoint(r, t);
    if (w) {
      mc.setLineDash([5, 4]); mc.beginPath(); mc.moveTo(x, y); mc.lineTo(px(w[3]), py(w[4]));
      mc.stroke(); mc.setLineDash([]);
      mc.lineWidth = 3; mc.beginPath();
      mc.moveTo(px(w[3]) - 7, py(w[4]) - 7); mc.lineTo(px(w[3]) + 7, py(w[4]) + 7);
      mc.moveTo(px(w[3]) + 7, py(w[4]) - 7); mc.lineTo(px(w[3]) - 7, py(w[4]) + 7);
      mc.stroke(); mc.lineWidth = 1;
    }
  });
  mc.restore();
  D.robots.forEach((R, r) => {
    const c = D.colours[r], x = px(R.x[i]), y = py(R.y[i]), th = R.theta[i];
    const b = Math.max(5, D.body * S);
    mc.strokeStyle = "#fff"; mc.lineWidth = 2; mc.beginPath(); mc.moveTo(x, y);
    mc.lineTo(x + 1.6 * b * Math.cos(th), y - 1.6 * b * Math.sin(th)); mc.stroke();
    mc.fillStyle = rgb(c); mc.beginPath(); mc.arc(x, y, b, 0, 2 * Math.PI); mc.fill();
    mc.lineWidth = r === pinned ? 3 : 1; mc.strokeStyle = r === pinned ? "#000" : "#fff";
    mc.stroke(); mc.lineWidth = 1;
    // Ids of a crowd cover the map and spill past it: then only the pinned robot's.
    if (D.robots.length > 50 && r !== pinned) return;
    mc.font = "bold 13px sans-serif"; mc.fillStyle = "#000";
    mc.fillText(String(r), x + b + 2, y - b - 2);
  });
}
function robotText(r, i) {
  const R = D.robots[r];
  return "robot " + r + "  t = " + T[i].toFixed(2) + " s\n" +
    "pose  x " + fmt(R.x[i], 3) + "  y " + fmt(R.y[i], 3) + "  theta " + fmt(R.theta[i], 3) + "\n" +
    "mode  " + D.modes[R.mode[i]] + "   e_i " + (R.e[i] === null ? "-" : R.e[i].toPrecision(4)) + "\n" +
    "command  u " + fmt(R.u[i], 3) + "  omega " + fmt(R.omega[i], 3) + "\n" +
    "law      u " + fmt(R.law_u[i], 3) + "  omega " + fmt(R.law_omega[i], 3) + "\n" +
    "cuts  " + (D.cuts[R.cuts[i]] || "-");
}
function drawSide(t) {
  const i = at(T, t), g = at(G.t, t);
  let s = D.name + "  t = " + t.toFixed(2) + " / " + tEnd.toFixed(2) + " s  (" + speed + "x)\n" +
    "E " + (G.E[g] === null ? "-" : G.E[g].toPrecision(4)) + "   keyframe t = " +
    K.t[at(K.t, t)].toFixed(2) + " s\n";
  s += pinned === null ? "click a robot to follow it; hover for its state" : robotText(pinned, i);
  document.getElementById("info").textContent = s;
  const past = D.events.filter(e => e[0] <= t + 1e-9).slice(-7);
  document.getElementById("events").textContent = "events (" + D.events.length + ")\n" +
    past.map(e => e[0].toFixed(2) + " s  " + e[1] + "  robot " + e[2] + "  (" + fmt(e[3], 2) + ", " + fmt(e[4], 2) + ")").join("\n");
}
function draw() {
  drawMap(t); drawPlots(t); drawSide(t);
  slider.value = t;
  clock.textContent = t.toFixed(2) + " s";
  const r = map.getBoundingClientRect();
  // Where the world is on the page, for a check from outside: page x = ox + s x, y = oy - s y.
  document.body.dataset.map = [r.left + window.scrollX + 1 + PAD - X0 * S,
    r.top + window.scrollY + 1 + PAD + Y1 * S, S].join(",");
  document.body.dataset.t = T[at(T, t)];
  document.body.dataset.ok = "1";
}
function seek(to) { t = Math.min(Math.max(to, 0), tEnd); draw(); }
function step(d) { seek(T[Math.min(Math.max(at(T, t) + d, 0), last)]); }

const speeds = [0.25, 0.5, 1, 2, 4, 8, 16, 32, 64], sel = document.getElementById("speed");
for (const v of speeds) { const o = document.createElement("option"); o.value = v; o.textContent = v + "x"; sel.appendChild(o); }
sel.value = 1;
sel.onchange = () => { speed = Number(sel.value); draw(); };
const play = document.getElementById("play");
function toggle() {
  playing = !playing;
  if (playing && t >= tEnd) t = 0;
  play.textContent = playing ? "pause" : "play";
  if (playing) { let then = performance.now();
    const tick = now => { if (!playing) return;
      seek(t + (now - then) / 1000 * speed); then = now;
      if (t >= tEnd) toggle(); else requestAnimationFrame(tick); };
    requestAnimationFrame(tick); }
}
play.onclick = toggle;
document.getElementById("back").onclick = () => step(-1);
document.getElementById("fwd").onclick = () => step(1);
slider.oninput = () => seek(Number(slider.value));
document.addEventListener("keydown", e => {
  if (e.key === " ") { toggle(); e.preventDefault(); }
  else if (e.key === "ArrowRight") step(1);
  else if (e.key === "ArrowLeft") step(-1);
  else if (e.key === "ArrowUp" || e.key === "ArrowDown") {
    const k = speeds.indexOf(speed) + (e.key === "ArrowUp" ? 1 : -1);
    if (k >= 0 && k < speeds.length) { speed = speeds[k]; sel.value = speed; draw(); }
    e.preventDefault();
  }
});
function robotAt(ev) {
  const b = map.getBoundingClientRect(), x = ev.clientX - b.left - 1, y = ev.clientY - b.top - 1;
  const i = at(T, t);
  let best = null, bd = Math.max(12, D.body * S * 1.5);
  D.robots.forEach((R, r) => {
    const d = Math.hypot(px(R.x[i]) - x, py(R.y[i]) - y);
    if (d < bd) { bd = d; best = r; }
  });
  return best;
}
const tip = document.getElementById("tip");
map.onmousemove = ev => {
  const r = robotAt(ev);
  if (r === null) { tip.style.display = "none"; return; }
  tip.textContent = robotText(r, at(T, t));
  tip.style.left = (ev.pageX + 14) + "px"; tip.style.top = (ev.pageY + 14) + "px";
  tip.style.display = "block";
};
map.onmouseleave = () => { tip.style.display = "none"; };
map.onclick = ev => { pinned = robotAt(ev); draw(); };
// #t=SECONDS opens the page at that time.
function fromHash() {
  const m = /t=([0-9.]+)/.exec(location.hash);
  seek(m ? Number(m[1]) : 0);
}
window.addEventListener("hashchange", fromHash);
fromHash();
</script></body></html>
)HTML";
  return tail;
}

}  // namespace covsim
