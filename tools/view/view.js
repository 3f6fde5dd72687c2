// alley-view's page: every panel on one time axis in slots of the slot clock (u = t / slot_s).
// The data is the inline JSON that alley_view.py wrote (docs/view.md says what each part is).
"use strict";
const D = JSON.parse(document.getElementById("data").textContent);
const M = D.meta;
const U_END = Math.max(1, M.t_end / M.slot_s);
const LEFT = 64, RIGHT = 8, ROW_H = 18;
const COLORS = { E: "#1f5fbf", W: "#c0392b", on: "#d8e8f8", cca: "#f0a030", tx: "#222", sel: "#e600e6" };
const LED_COLORS = { red: "#e00", green: "#0a0", yellow: "#cc0" };
const RX_NAMES = ["received", "CRC failed", "collision", "lost (loss fault)"];
const view = { u0: 0, u1: U_END, cursor: 0, playing: false, selected: -1, info: null };

// Intervals: per row index, starts and ends in seconds, from [a0, b0 - a0, a1 - b0, ...] in 0.1 ms.
function intervals(obj) {
  const out = D.rows.map(() => ({ a: new Float64Array(0), b: new Float64Array(0), cum: new Float64Array(0) }));
  for (const [k, d] of Object.entries(obj || {})) {
    const n = d.length / 2, a = new Float64Array(n), b = new Float64Array(n), cum = new Float64Array(n);
    let t = 0, sum = 0;
    for (let i = 0; i < n; i++) {
      t += d[2 * i]; a[i] = t * 1e-4;
      t += d[2 * i + 1]; b[i] = t * 1e-4;
      sum += b[i] - a[i]; cum[i] = sum;
    }
    if (out[+k]) out[+k] = { a, b, cum };
  }
  return out;
}
const ON = intervals(D.on), CCA = intervals(D.cca), TX = intervals(D.tx);
const FRAMES_BY_ROW = D.rows.map(() => []);
D.frames.forEach((f, i) => { if (FRAMES_BY_ROW[f[2]]) FRAMES_BY_ROW[f[2]].push(i); });
// Row k's bit of a frame's received-ok mask (hex, any length).
function receivedBy(f, k) {
  const d = f[6].length - 1 - (k >> 2);
  return d >= 0 && ((parseInt(f[6][d], 16) >> (k & 3)) & 1) === 1;
}
const ROBOTS = D.rows.map((r, k) => k).filter(k => D.rows[k].kind === "robot");

// The first index i with arr[i] >= v (arr sorted), by key(i).
function lowerBound(n, key, v) {
  let lo = 0, hi = n;
  while (lo < hi) { const m = (lo + hi) >> 1; if (key(m) < v) lo = m + 1; else hi = m; }
  return lo;
}

function setupCanvas(c, h) {
  const dpr = window.devicePixelRatio || 1, w = c.clientWidth;
  c.width = Math.round(w * dpr); c.height = Math.round(h * dpr); c.style.height = h + "px";
  const g = c.getContext("2d");
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  return { g, w, h };
}
const xOf = (u, w) => LEFT + (u - view.u0) / (view.u1 - view.u0) * (w - LEFT - RIGHT);
const uOf = (x, w) => view.u0 + (x - LEFT) / (w - LEFT - RIGHT) * (view.u1 - view.u0);

function slotAxis(g, w, y) {
  const span = view.u1 - view.u0, step = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000].find(s => span / s < 12) || 2000;
  g.fillStyle = "#666"; g.strokeStyle = "#eee"; g.font = "11px system-ui"; g.textAlign = "center";
  for (let u = Math.ceil(view.u0 / step) * step; u <= view.u1; u += step) {
    const x = xOf(u, w);
    g.beginPath(); g.moveTo(x, 0); g.lineTo(x, y); g.stroke();
    g.fillText(String(u), x, y + 12);
  }
  g.textAlign = "left";
}

// The space-time diagram: game slot s of robot r drawn at clock slot s + offset + 1 (the state
// after its move), its cell as the alley sees it (E: x, W: L - 1 - x; queued robots outside).
function cellOf(row, x) { return row.group === "W" ? M.L - 1 - x : x; }
function drawSpaceTime() {
  const c = document.getElementById("spacetime"), { g, w, h } = setupCanvas(c, 260);
  let lo = 0, hi = M.L;
  for (const k of ROBOTS) for (const [x] of D.rows[k].trace) { const y = cellOf(D.rows[k], x); lo = Math.min(lo, y); hi = Math.max(hi, y); }
  const top = 6, bottom = h - 18, yOf = cell => bottom - (cell - lo) / Math.max(1, hi - lo) * (bottom - top);
  slotAxis(g, w, bottom);
  g.fillStyle = "#f3f3f3"; g.fillRect(LEFT, yOf(M.L - 0.5), w - LEFT - RIGHT, yOf(-0.5) - yOf(M.L - 0.5));
  g.fillStyle = "#666"; g.font = "11px system-ui"; g.textAlign = "right";
  g.fillText("cell 0", LEFT - 4, yOf(0) + 4); g.fillText(`cell ${M.L - 1}`, LEFT - 4, yOf(M.L - 1) + 4);
  g.textAlign = "left";
  g.save(); g.beginPath(); g.rect(LEFT, 0, w - LEFT - RIGHT, h); g.clip();
  for (const k of ROBOTS) {
    const r = D.rows[k];
    g.strokeStyle = COLORS[r.group] || "#444"; g.lineWidth = 1.5; g.setLineDash(r.group === "W" ? [5, 3] : []);
    g.beginPath();
    r.trace.forEach(([x], s) => { const px = xOf(s + M.offset + 1, w), py = yOf(cellOf(r, x)); if (s) g.lineTo(px, py); else g.moveTo(px, py); });
    g.stroke(); g.setLineDash([]);
    g.lineWidth = 1.5;
    r.trace.forEach(([x, , col], s) => {
      if (!col) return;
      const px = xOf(s + M.offset + 1, w), py = yOf(cellOf(r, x));
      g.beginPath(); g.moveTo(px - 4, py - 4); g.lineTo(px + 4, py + 4); g.moveTo(px + 4, py - 4); g.lineTo(px - 4, py + 4); g.stroke();
    });
  }
  g.restore();
  c.dataset.drawn = String(ROBOTS.length);
  return { c, g, w, h };
}

// A body's position (mm) at time t from its change points ([t in 0.01 s, x_mm]).
function positionAt(pos, t) {
  const tc = t * 100, i = lowerBound(pos.length, j => pos[j][0], tc + 1e-9) - 1;
  if (i < 0) return pos.length ? pos[0][1] : 0;
  if (i + 1 < pos.length && pos[i + 1][0] - pos[i][0] <= 10) {
    const f = (tc - pos[i][0]) / (pos[i + 1][0] - pos[i][0]);
    return pos[i][1] + f * (pos[i + 1][1] - pos[i][1]);
  }
  return pos[i][1];
}

function drawAlley() {
  const c = document.getElementById("alley"), { g, w, h } = setupCanvas(c, 120), t = view.cursor * M.slot_s;
  const xs = ROBOTS.map(k => positionAt(D.rows[k].pos, t));
  const len = M.L * M.cell_mm, lo = Math.min(-M.cell_mm * 3, ...xs) - 300, hi = Math.max(len + M.cell_mm * 3, ...xs) + 300;
  const px = mm => 10 + (mm - lo) / (hi - lo) * (w - 20), y0 = 30, y1 = 90;
  g.fillStyle = "#eee"; g.fillRect(px(0), y0, px(len) - px(0), y1 - y0);
  g.strokeStyle = "#bbb";
  for (let k = 0; k <= M.L; k++) { g.beginPath(); g.moveTo(px(k * M.cell_mm), y0); g.lineTo(px(k * M.cell_mm), y1); g.stroke(); }
  g.fillStyle = "#666"; g.font = "11px system-ui";
  g.fillText("E queue \u2192", px(-M.cell_mm * 3), y0 - 8); g.fillText("\u2190 W queue", px(len + M.cell_mm), y0 - 8);
  ROBOTS.forEach((k, j) => {
    const r = D.rows[k], x = px(xs[j]), half = Math.max(3, (px(300) - px(0)) / 2);
    const lane = r.group === "E" ? y0 + 6 : y1 - 24;
    g.fillStyle = COLORS[r.group] || "#444"; g.fillRect(x - half, lane, 2 * half, 18);
    g.fillStyle = "#fff"; g.textAlign = "center"; g.fillText(String(r.id), x, lane + 13); g.textAlign = "left";
  });
  for (const [tb, id] of D.bumps) if (Math.abs(tb / 100 - t) < 0.5) {
    const j = ROBOTS.findIndex(k => D.rows[k].id === id);
    g.fillStyle = "#000"; g.fillText("bump", px(xs[j]) - 12, y1 + 14);
  }
  g.fillStyle = "#333";
  g.fillText(`t = ${t.toFixed(2)} s`, 10, h - 6);
  c.dataset.positions = xs.map(x => x.toFixed(1)).join(",");
}

// One row of intervals, merged per pixel column so a dense row costs at most its width.
function drawIntervals(g, w, iv, y, hgt, color) {
  const t0 = view.u0 * M.slot_s, t1 = view.u1 * M.slot_s;
  let i = Math.max(0, lowerBound(iv.b.length, j => iv.b[j], t0));
  g.fillStyle = color;
  let runA = -1, runB = -1;
  for (; i < iv.a.length && iv.a[i] <= t1; i++) {
    const a = Math.floor(xOf(iv.a[i] / M.slot_s, w)), b = Math.max(a + 1, Math.ceil(xOf(iv.b[i] / M.slot_s, w)));
    if (a <= runB) { runB = Math.max(runB, b); continue; }
    if (runA >= 0) g.fillRect(runA, y, runB - runA, hgt);
    runA = a; runB = b;
  }
  if (runA >= 0) g.fillRect(runA, y, runB - runA, hgt);
}

function rowLabel(r) {
  return r.kind === "robot" ? `${r.id} ${r.group}` : r.kind === "assistance" ? `${r.id} AN` : r.kind === "attacker" ? `${r.id} atk` : String(r.id);
}

// The radio panel's static part (redrawn when the time window changes), into an offscreen canvas.
let radioImage = null;
function drawRadioRows() {
  const c = document.getElementById("radio"), h = D.rows.length * ROW_H + 20, { g, w } = setupCanvas(c, h);
  slotAxis(g, w, h - 18);
  g.save(); g.beginPath(); g.rect(LEFT, 0, w - LEFT - RIGHT, h); g.clip();
  const t0 = view.u0 * M.slot_s, t1 = view.u1 * M.slot_s;
  D.rows.forEach((r, k) => {
    const y = k * ROW_H;
    drawIntervals(g, w, ON[k], y + 2, ROW_H - 4, COLORS.on);
    drawIntervals(g, w, CCA[k], y + ROW_H - 6, 3, COLORS.cca);
    drawIntervals(g, w, TX[k], y + 3, ROW_H - 9, COLORS.tx);
    g.fillStyle = "#888";
    const lines = r.uart, i0 = lowerBound(lines.length, j => lines[j][0], t0);
    for (let i = i0; i < lines.length && lines[i][0] <= t1; i++) g.fillRect(Math.round(xOf(lines[i][0] / M.slot_s, w)), y + ROW_H - 3, 1, 3);
    for (const [t, led, lit] of r.leds) if (t >= t0 && t <= t1) {
      g.fillStyle = lit ? LED_COLORS[led] : "#fff"; g.strokeStyle = LED_COLORS[led];
      g.beginPath(); g.arc(xOf(t / M.slot_s, w), y + 5, 3, 0, 7); g.fill(); g.stroke();
    }
  });
  g.restore();
  g.font = "11px system-ui";
  D.rows.forEach((r, k) => { g.fillStyle = COLORS[r.group] || "#333"; g.fillText(rowLabel(r), 4, k * ROW_H + 13); });
  radioImage = c.width && c.height ? g.getImageData(0, 0, c.width, c.height) : null;
  c.dataset.rows = String(D.rows.length);
}

function drawRadioOverlay() {
  const c = document.getElementById("radio"), g = c.getContext("2d"), w = c.clientWidth, dpr = window.devicePixelRatio || 1;
  if (!radioImage) return;
  g.putImageData(radioImage, 0, 0);
  g.setTransform(dpr, 0, 0, dpr, 0, 0);
  if (view.selected >= 0) {
    const f = D.frames[view.selected], x = xOf(f[0] * 1e-6 / M.slot_s, w);
    g.strokeStyle = COLORS.sel; g.lineWidth = 2;
    g.strokeRect(x - 3, f[2] * ROW_H + 1, Math.max(6, xOf((f[0] + f[1]) * 1e-6 / M.slot_s, w) - x + 6), ROW_H - 6);
    g.fillStyle = COLORS.sel;
    for (let k = 0; k < D.rows.length; k++) if (receivedBy(f, k)) g.fillRect(x - 1, k * ROW_H + 7, 3, 4);
    g.lineWidth = 1;
  }
  cursorLine(g, w, c.clientHeight - 18);
}

function cursorLine(g, w, h) {
  const x = xOf(view.cursor, w);
  if (x < LEFT || x > w - RIGHT) return;
  g.strokeStyle = "#e00"; g.lineWidth = 1; g.beginPath(); g.moveTo(x, 0); g.lineTo(x, h); g.stroke();
}

let spaceTimeImage = null;
function redrawAll() {
  const st = drawSpaceTime();
  spaceTimeImage = st.c.width && st.c.height ? st.g.getImageData(0, 0, st.c.width, st.c.height) : null;
  drawRadioRows();
  redrawCursor();
}

function redrawCursor() {
  const c = document.getElementById("spacetime"), g = c.getContext("2d"), dpr = window.devicePixelRatio || 1;
  if (spaceTimeImage) { g.putImageData(spaceTimeImage, 0, 0); g.setTransform(dpr, 0, 0, dpr, 0, 0); cursorLine(g, c.clientWidth, c.clientHeight - 18); }
  drawRadioOverlay();
  drawAlley();
  robotTable();
  const slider = document.getElementById("slider");
  if (+slider.value !== view.cursor) slider.value = view.cursor;
  document.getElementById("readout").textContent =
    `slot ${view.cursor.toFixed(2)} (t = ${(view.cursor * M.slot_s).toFixed(2)} s), view ${view.u0.toFixed(1)}\u2013${view.u1.toFixed(1)}`;
}

// Seconds of [0, t] covered by the intervals (radio on so far).
function coveredBy(iv, t) {
  const i = lowerBound(iv.a.length, j => iv.a[j], t);   // intervals 0..i-1 start before t
  if (i === 0) return 0;
  const full = i >= 2 ? iv.cum[i - 2] : 0;
  return full + Math.max(0, Math.min(t, iv.b[i - 1]) - iv.a[i - 1]);
}

// The game slot record a robot had logged by time t (uart.log's "slot N x= d= a= res= te="): the
// last one before t (an escaped robot keeps its last).
const RECORDS = D.rows.map(r => Object.entries(r.slots || {}).map(([s, rec]) => [+s, rec]).sort((a, b) => a[1][5] - b[1][5]));
function recordAt(k, t) {
  const list = RECORDS[k], i = lowerBound(list.length, j => list[j][1][5], t + 1e-9) - 1;
  return i >= 0 ? list[i] : null;
}

// The CPU-awake fraction from boot to t (cpu.csv's samples every simulated second); without
// them, the whole run's from summary.json.
function cpuAt(r, t) {
  const c = r.cpu || [];
  if (!c.length) return r.cpu_awake === undefined ? "-" : (100 * r.cpu_awake).toFixed(2) + " % (run)";
  const i = lowerBound(c.length, j => c[j][0], t + 1e-9) - 1;
  return i < 0 ? "-" : (100 * c[i][1]).toFixed(2) + " %";
}

function cell(text, cls) { const td = document.createElement("td"); td.textContent = text; if (cls) td.className = cls; return td; }

function robotTable() {
  const t = view.cursor * M.slot_s, tab = document.getElementById("robots");
  const head = ["robot", "group", "level", "game slot", "x", "sensed d", "decision", "result", "t_e",
    "escaped", "radio on to the cursor", "CPU awake to the cursor", "note"];
  tab.textContent = "";
  const tr = document.createElement("tr");
  head.forEach((h, i) => { const th = document.createElement("th"); th.textContent = h; if (i === 2 || i === 12) th.className = "text"; tr.appendChild(th); });
  tab.appendChild(tr);
  for (const k of ROBOTS) {
    const r = D.rows[k], rec = recordAt(k, t), row = document.createElement("tr");
    const [s, [x, d, a, res, te]] = rec || [null, [null, null, null, null, null]];
    const degraded = s !== null && r.degraded[s];
    const escaped = r.escaped && s !== null && s >= r.escape_slot;
    const on = t > 0 ? coveredBy(ON[k], t) / t : 0;
    row.append(cell(r.id), cell(r.group, r.group), cell(degraded ? degraded.split(" ")[0] : r.level, "text"),
      cell(s ?? "-"), cell(x ?? "-"), cell(d ?? "-"), cell(a === null ? "-" : (a > 0 ? "+" : "") + a), cell(res ?? "-"),
      cell(te ?? "-"), cell(escaped ? `slot ${r.escape_slot}` : "no"), cell((100 * on).toFixed(1) + " %"),
      cell(cpuAt(r, t)),
      cell(degraded ? `decided at ${degraded}` : "", "text"));
    tab.appendChild(row);
  }
}

function showFrame(i) {
  view.selected = i;
  const f = D.frames[i], box = document.getElementById("frame"), names = D.field_names[f[4]];
  box.textContent = "";
  const h = document.createElement("div");
  h.innerHTML = `<b>frame ${i + 1}</b> of radio.pcap: ${f[3]}, from node ${D.rows[f[2]] ? D.rows[f[2]].id : "?"} at ` +
    `${(f[0] * 1e-6).toFixed(6)} s, ${f[1]} us on air`;
  box.appendChild(h);
  const tab = document.createElement("table");
  names.forEach((n, j) => { const tr = document.createElement("tr"); tr.append(cell(n, "text"), cell(String(f[5][j]), "text")); tab.appendChild(tr); });
  box.appendChild(tab);
  const rx = document.createElement("div"), ok = [];
  let q = 0;
  D.rows.forEach((r, k) => { if (receivedBy(f, k)) ok.push(`${r.id} (${f[7][q++]} dBm)`); });
  rx.innerHTML = `<p class="rx-ok">received by ${ok.length}: ${ok.join(", ") || "nobody"}</p>` +
    f[8].map(([k, code, dbm]) => `<p class="rx-bad">${D.rows[k] ? D.rows[k].id : "?"}: ${RX_NAMES[code]} (${dbm} dBm)</p>`).join("");
  box.appendChild(rx);
  box.dataset.frame = String(i);
  drawRadioOverlay();
}

function showLine(k, line) {
  view.selected = -1;
  const box = document.getElementById("frame");
  box.textContent = `node ${D.rows[k].id} at ${line[0].toFixed(3)} s: ${line[1]}`;
  box.dataset.frame = "";
  drawRadioOverlay();
}

// A click on the radio panel: the frame sent there, else a UART line there, else the cursor.
function radioClick(ev) {
  const c = ev.currentTarget, rect = c.getBoundingClientRect(), w = c.clientWidth;
  const x = ev.clientX - rect.left, k = Math.floor((ev.clientY - rect.top) / ROW_H);
  if (x < LEFT || !D.rows[k]) return;
  const t = uOf(x, w) * M.slot_s, tol = 4 / (w - LEFT - RIGHT) * (view.u1 - view.u0) * M.slot_s;
  const list = FRAMES_BY_ROW[k], j = lowerBound(list.length, m => D.frames[list[m]][0] * 1e-6, t - tol - 0.005);
  let best = -1, bestD = Infinity;
  for (let m = j; m < list.length && D.frames[list[m]][0] * 1e-6 <= t + tol; m++) {
    const f = D.frames[list[m]], a = f[0] * 1e-6, b = (f[0] + f[1]) * 1e-6, dist = t < a ? a - t : t > b ? t - b : 0;
    if (dist <= tol && dist < bestD) { best = list[m]; bestD = dist; }
  }
  if (best >= 0) return showFrame(best);
  const lines = D.rows[k].uart, i = lowerBound(lines.length, m => lines[m][0], t - tol);
  if (i < lines.length && lines[i][0] <= t + tol) return showLine(k, lines[i]);
  setCursor(uOf(x, w));
}

function setCursor(u) { view.cursor = Math.min(U_END, Math.max(0, u)); redrawCursor(); }
function setWindow(u0, u1) {
  const span = Math.min(U_END, Math.max(0.5, u1 - u0));
  u0 = Math.min(Math.max(0, u0), U_END - span);
  view.u0 = u0; view.u1 = u0 + span; redrawAll();
}
function zoom(f, at) { const u = at ?? view.cursor; setWindow(u - (u - view.u0) * f, u + (view.u1 - u) * f); }

function bindTimeline(c, onClick) {
  let drag = null;
  c.addEventListener("wheel", ev => { ev.preventDefault(); zoom(ev.deltaY > 0 ? 1.25 : 0.8, uOf(ev.offsetX, c.clientWidth)); }, { passive: false });
  c.addEventListener("mousedown", ev => { drag = { x: ev.clientX, u0: view.u0, u1: view.u1, moved: false }; });
  window.addEventListener("mousemove", ev => {
    if (!drag) return;
    const du = (ev.clientX - drag.x) / (c.clientWidth - LEFT - RIGHT) * (drag.u1 - drag.u0);
    if (Math.abs(ev.clientX - drag.x) > 3) { drag.moved = true; setWindow(drag.u0 - du, drag.u1 - du); }
  });
  c.addEventListener("mouseup", ev => { const d = drag; drag = null; if (d && !d.moved) onClick(ev); });
  window.addEventListener("mouseup", () => { drag = null; });
}

let lastTick = 0;
function tick(ts) {
  if (!view.playing) return;
  const dt = lastTick ? (ts - lastTick) / 1000 : 0;
  lastTick = ts;
  const speed = Math.max(0.5, (view.u1 - view.u0) / 20);   // the window crossed in 20 s
  if (view.cursor >= U_END) { togglePlay(); return; }
  view.cursor = Math.min(U_END, view.cursor + dt * speed);
  if (view.cursor > view.u1) setWindow(view.cursor - (view.u1 - view.u0) * 0.1, view.cursor + (view.u1 - view.u0) * 0.9);
  redrawCursor();
  requestAnimationFrame(tick);
}
function togglePlay() {
  view.playing = !view.playing;
  document.getElementById("play").textContent = view.playing ? "pause" : "play";
  lastTick = 0;
  if (view.playing) requestAnimationFrame(tick);
}

function init() {
  const t0 = performance.now();
  document.getElementById("title").textContent = `${M.name}, seed ${M.seed} run ${M.run}`;
  const nframes = D.frames.length;
  document.getElementById("meta").textContent = `${ROBOTS.length} robots, ${M.all_escaped ? "all escaped" : "not all escaped"}, ` +
    `${M.slots} game slots, ${M.t_end} simulated s, policy ${M.policy}, k = ${M.k}, L = ${M.L}, security ${M.security}; ` +
    `${nframes} frames. Game slot s plays in clock slot s + ${M.offset}. Wheel: zoom, drag: pan, click: cursor.`;
  const slider = document.getElementById("slider");
  slider.max = U_END;
  slider.addEventListener("input", () => setCursor(+slider.value));
  document.getElementById("play").addEventListener("click", togglePlay);
  document.getElementById("zoom-in").addEventListener("click", () => zoom(0.5));
  document.getElementById("zoom-out").addEventListener("click", () => zoom(2));
  document.getElementById("zoom-all").addEventListener("click", () => setWindow(0, U_END));
  bindTimeline(document.getElementById("spacetime"), ev => setCursor(uOf(ev.offsetX, ev.currentTarget.clientWidth)));
  bindTimeline(document.getElementById("radio"), radioClick);
  window.addEventListener("keydown", ev => {
    if (ev.target.tagName === "INPUT" && ev.key !== " ") return;
    if (ev.key === " ") { ev.preventDefault(); togglePlay(); } else if (ev.key === "+") zoom(0.5); else if (ev.key === "-") zoom(2);
    else if (ev.key === "0") setWindow(0, U_END);
  });
  window.addEventListener("resize", redrawAll);
  redrawAll();
  document.body.dataset.loadMs = (performance.now() - t0).toFixed(0);
  document.body.dataset.ready = "1";
}

// For the browser test and scripting: the client point of frame i's mark on its row.
window.alleyView = {
  view, setCursor, setWindow, showFrame,
  frameXY(i) {
    const c = document.getElementById("radio"), r = c.getBoundingClientRect(), f = D.frames[i];
    return { x: r.left + xOf((f[0] + f[1] / 2) * 1e-6 / M.slot_s, c.clientWidth), y: r.top + f[2] * ROW_H + ROW_H / 2 - 2 };
  },
  frames: () => D.frames.length,
};
init();
