#include "client/view/player_page.hpp"

namespace kenka::client {

namespace {

// Every name and text from the match goes in through textContent, never as HTML: a player's
// name is theirs to choose.
const char* const kPage = R"KENKA(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>kenka: your view</title>
<meta name="viewport" content="width=device-width, initial-scale=1">
<style>
html,body{margin:0;height:100%;background:#101820;color:#f2f2f2;font:15px/1.35 system-ui,sans-serif;overflow:hidden}
#stage{position:relative;width:100vw;height:100vh}
#pic{position:absolute;inset:0;width:100%;height:100%;object-fit:contain;background:#1d2733;visibility:hidden}
.panel{position:absolute;background:rgba(10,16,24,.62);border-radius:6px;padding:8px 11px}
#me{left:12px;top:12px;min-width:230px}
#bar{height:12px;background:#2a3642;border-radius:6px;overflow:hidden;margin:4px 0 6px}
#barfill{height:100%;width:0;background:#5fbf6a}
#clock{left:50%;top:10px;transform:translateX(-50%);font-size:22px;font-variant-numeric:tabular-nums}
#scores{right:12px;top:12px;min-width:180px}
#scores div{display:flex;gap:8px;align-items:center}
.sw{display:inline-block;width:11px;height:11px;border-radius:2px}
#events{left:12px;bottom:12px;max-width:44%}
#help{right:12px;bottom:12px;font-size:13px;max-width:min(44%,520px)}
#help button{font:inherit;margin:2px;padding:2px 8px;border-radius:4px;border:1px solid #567;background:#223;color:#eee}
#help button.on{background:#3b6ea5}
#warn{left:50%;top:52px;transform:translateX(-50%);background:rgba(180,40,30,.85);display:none;font-weight:600}
#wind{display:inline-block;transition:transform .3s}
.mark{position:absolute;transform:translate(-50%,-130%);font-size:13px;font-weight:600;white-space:nowrap;
  text-shadow:0 0 3px #000,0 0 2px #000;pointer-events:none}
.mark.edge{transform:translate(-50%,-50%);font-size:12px}
.cover{position:absolute;inset:0;display:none;align-items:center;justify-content:center;background:rgba(12,18,26,.86)}
.cover .box{background:#1c2734;padding:22px 30px;border-radius:10px;min-width:320px;text-align:center}
.cover h1{font-size:24px;margin:0 0 12px}
.cover li{list-style:none;margin:3px 0}
#trouble{left:50%;bottom:60px;transform:translateX(-50%);display:none;color:#fc6}
</style></head>
<body><div id="stage">
<img id="pic" alt="your kite, live">
<div id="marks"></div>
<div class="panel" id="me">
  <div>pull <b id="tension">0</b> N of <span id="breaking">?</span> N</div><div id="bar"><div id="barfill"></div></div>
  <div>line <b id="line">0</b> m out, reel <b id="reel">stop</b></div>
  <div>wind <span id="wind">&#x2191;</span> <b id="windspeed">0</b> m/s</div>
  <div>kite <b id="height">0</b> m up</div>
</div>
<div class="panel" id="clock">0:00</div>
<div class="panel" id="warn"></div>
<div class="panel" id="scores"></div>
<div class="panel" id="events"></div>
<div class="panel" id="help">
  <div>camera: <button data-cam="chase">1 chase</button><button data-cam="eye">2 eye</button><button data-cam="orbit">3 orbit</button></div>
  <div id="devhelp">your device moves the hand and reels the line (the terminal's keys, a gamepad or a stylus)</div>
  <div id="fps"></div>
</div>
<div class="panel" id="trouble"></div>
<div class="cover" id="waiting"><div class="box"><h1 id="waittext">waiting for the match</h1><ul id="roster"></ul></div></div>
<div class="cover" id="over"><div class="box"><h1>the match is over</h1><div id="result"></div><ol id="places"></ol>
  <div style="font-size:13px;opacity:.7">this page stays a minute; close it when you are done</div></div></div>
</div>
<script>
"use strict";
const $ = id => document.getElementById(id);
let st = null, frames = 0, lastCount = 0, gone = false;
function text(el, s) { el.textContent = s; }
function swatch(colour) { const s = document.createElement("span"); s.className = "sw"; s.style.background = colour; return s; }
function row(colour, words) { const d = document.createElement("div"); d.appendChild(swatch(colour));
  const t = document.createElement("span"); t.textContent = words; d.appendChild(t); return d; }
function clock(s) { if (!(s >= 0)) return "-"; const m = Math.floor(s / 60), r = Math.floor(s % 60); return m + ":" + String(r).padStart(2, "0"); }
function show() {
  if (!st) return;
  $("waiting").style.display = st.phase === "waiting" ? "flex" : "none";
  $("over").style.display = st.phase === "over" ? "flex" : "none";
  const free = st.waiting_for;
  text($("waittext"), free > 0 ? "waiting for " + free + " more player" + (free === 1 ? "" : "s") : "waiting for the start");
  const roster = $("roster"); roster.replaceChildren();
  for (const p of st.roster) { const li = document.createElement("li"); li.appendChild(row(p.colour, p.free ? "a free slot" : p.name + (p.me ? " (you)" : ""))); roster.appendChild(li); }
  const me = st.me;
  text($("tension"), me.tension_n.toFixed(1));
  text($("breaking"), me.breaking_n > 0 ? me.breaking_n.toFixed(0) : "?");
  const f = me.breaking_n > 0 ? Math.min(1, me.tension_n / me.breaking_n) : 0;
  $("barfill").style.width = (100 * f).toFixed(1) + "%";
  $("barfill").style.background = f > 0.8 ? "#e0523c" : f > 0.5 ? "#e0b23c" : "#5fbf6a";
  text($("line"), me.line_m.toFixed(1)); text($("reel"), me.reel);
  text($("windspeed"), me.wind_m_s.toFixed(1));
  $("wind").style.transform = "rotate(" + (90 - me.wind_dir_deg).toFixed(0) + "deg)";
  text($("height"), me.height_m.toFixed(1));
  text($("clock"), clock(st.clock_s) + (st.left_s >= 0 ? "  (" + clock(st.left_s) + " left)" : ""));
  const warn = $("warn");
  if (me.touching) { text(warn, "your line touches " + me.touching + "'s"); warn.style.display = "block"; } else warn.style.display = "none";
  const scores = $("scores"); scores.replaceChildren();
  const order = st.roster.map((p, i) => [p, i]).sort((a, b) => b[0].score - a[0].score);
  for (const [p] of order) scores.appendChild(row(p.colour, p.name + "  " + p.score.toFixed(0) + (p.cut ? " (cut)" : "") + (p.me ? "  <- you" : "")));
  const ev = $("events"); ev.replaceChildren();
  for (const e of st.events) { const d = document.createElement("div"); d.textContent = e; ev.appendChild(d); }
  ev.style.display = st.events.length ? "block" : "none";
  for (const b of document.querySelectorAll("#help button")) b.classList.toggle("on", b.dataset.cam === st.camera);
  if (st.browser_device) text($("devhelp"), "this page is your device: arrows move your hand left, right, forward and back (5 mm a press), " +
    "w and s raise and lower it, o lets line out, i reels in, space stops the reel, c centres; or a gamepad's sticks " +
    "and buttons 1 and 2. Only the first page open controls your kite.");
  const marks = $("marks"); marks.replaceChildren();
  for (const k of (st.kites || [])) {
    const m = document.createElement("div"); m.className = "mark" + (k.in_view ? "" : " edge");
    m.style.left = (100 * k.x) + "%"; m.style.top = (100 * k.y) + "%"; m.style.color = k.colour;
    m.textContent = (k.in_view ? "" : "\u27a4 ") + k.name + (k.cut ? " (cut)" : "");
    if (!k.in_view) m.style.transform = "translate(-50%,-50%) rotate(" + (-k.angle_deg).toFixed(0) + "deg)";
    marks.appendChild(m);
  }
  // Labels never overlap: each, in turn from the top, moves up past any it would cover.
  const placed = [];
  for (const m of [...marks.children].sort((a, b) => a.getBoundingClientRect().top - b.getBoundingClientRect().top)) {
    let r = m.getBoundingClientRect(), dy = 0;
    for (let tries = 0; tries < 16; ++tries) {
      const hit = placed.find(q => r.left < q.right && q.left < r.right && r.top - dy < q.bottom && q.top < r.bottom - dy);
      if (!hit) break;
      dy += (r.bottom - dy) - hit.top + 2;
    }
    if (dy) m.style.marginTop = (-dy) + "px";
    r = m.getBoundingClientRect();
    placed.push(r);
  }
  const tr = $("trouble"); if (st.trouble) { text(tr, st.trouble); tr.style.display = "block"; } else tr.style.display = "none";
  if (st.phase === "over") {
    text($("result"), st.result);
    const places = $("places"); places.replaceChildren();
    for (const [p] of order) { const li = document.createElement("li"); li.appendChild(row(p.colour, p.name + ": " + p.score.toFixed(1) + " points" + (p.cut ? ", line cut" : ""))); places.appendChild(li); }
  }
}
function send(o) { if (ws && ws.readyState === 1) ws.send(JSON.stringify(o)); }
for (const b of document.querySelectorAll("#help button")) b.onclick = () => send({camera: b.dataset.cam});
// The browser as the device (--device browser): the terminal keyboard's mapping and the gamepad
// device's, sent as the stylus position in the device's workspace and the reel buttons (0 stop,
// 1 let out, 2 reel in). Only the first page open controls; the client refuses the others'.
const STEP = 0.005, ctl = {p: [0, 0, 0], buttons: 0};
let sentAt = 0, dirty = false, padUsed = false;
function half() { return (st && st.workspace_half_m) || [0.08, 0.06, 0.035]; }
function clampCtl() { const h = half(); for (let a = 0; a < 3; ++a) ctl.p[a] = Math.max(-h[a], Math.min(h[a], ctl.p[a])); dirty = true; }
function sendCtl(force) {
  if (!st || !st.browser_device) return;
  const now = performance.now();
  if ((dirty && now - sentAt > 15) || force || now - sentAt > 250) {
    send({stylus: ctl.p.map(v => Math.round(v * 1e5) / 1e5), buttons: ctl.buttons}); sentAt = now; dirty = false;
  }
}
const keyMoves = {ArrowLeft: [0, -1], ArrowRight: [0, 1], ArrowUp: [1, 1], ArrowDown: [1, -1], w: [2, 1], s: [2, -1]};
document.addEventListener("keydown", e => {
  const cam = {"1": "chase", "2": "eye", "3": "orbit"}[e.key];
  if (cam) { send({camera: cam}); e.preventDefault(); return; }
  if (!st || !st.browser_device) return;
  const mv = keyMoves[e.key];
  if (mv) ctl.p[mv[0]] += mv[1] * STEP;
  else if (e.key === "o") ctl.buttons = 1;
  else if (e.key === "i") ctl.buttons = 2;
  else if (e.key === " ") ctl.buttons = 0;
  else if (e.key === "c") ctl.p = [0, 0, 0];
  else return;
  e.preventDefault(); clampCtl(); sendCtl(true);
});
setInterval(() => {
  const pads = navigator.getGamepads ? [...navigator.getGamepads()].filter(Boolean) : [];
  if (st && st.browser_device && pads.length) {
    const g = pads[0], h = half(), ax = i => (g.axes[i] || 0);
    const moved = Math.abs(ax(0)) + Math.abs(ax(1)) + Math.abs(ax(3)) > 0.05 || g.buttons.some(b => b.pressed);
    if (moved || padUsed) {
      padUsed = true;
      ctl.p = [ax(0) * h[0], -ax(1) * h[1], -ax(3) * h[2]];
      ctl.buttons = g.buttons[0] && g.buttons[0].pressed ? 1 : g.buttons[1] && g.buttons[1].pressed ? 2 : 0;
      clampCtl();
    }
  }
  sendCtl(false);
}, 16);
let ws = null;
try {
  ws = new WebSocket("ws://" + location.host + "/ws");
  ws.binaryType = "arraybuffer";
  ws.onmessage = e => {
    if (typeof e.data === "string") { try { st = JSON.parse(e.data); } catch (x) { return; } show(); return; }
    const url = URL.createObjectURL(new Blob([new Uint8Array(e.data, 16)], {type: "image/jpeg"}));
    const pic = $("pic"); pic.onload = () => { URL.revokeObjectURL(url); pic.style.visibility = "visible"; }; pic.src = url; ++frames;
  };
  ws.onclose = () => { gone = true; const tr = $("trouble"); text(tr, "the client has gone: the match is over for this page"); tr.style.display = "block"; };
  ws.onerror = () => { if (!frames) { $("pic").src = "/stream.mjpg"; $("pic").style.visibility = "visible"; } };
} catch (x) { $("pic").src = "/stream.mjpg"; $("pic").style.visibility = "visible"; }
setInterval(() => { text($("fps"), (frames - lastCount) + " frames a second"); lastCount = frames; }, 1000);
</script></body></html>
)KENKA";

}  // namespace

const std::string& player_page_html() {
  static const std::string page = kPage;
  return page;
}

}  // namespace kenka::client
