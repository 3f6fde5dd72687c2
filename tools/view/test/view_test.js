// alley-view's browser test: loads a view.html from file:// in headless Chromium (Debian's, driven
// by playwright-core) and fails on any console error or page error, on a panel that did not
// render, on a screenshot too small to hold them, when moving the slot slider does not move the
// bodies, and when clicking a frame does not show its decoded fields. Prints the load time.
//   node view_test.js VIEW.html [SCREENSHOT.png] [--measure]
"use strict";
const fs = require("fs");
const os = require("os");
const path = require("path");
const { chromium } = require("playwright-core");

// playwright adds --headless itself (headless: true); these keep Chromium off the network.
const FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
  "--disable-background-networking", "--disable-component-update", "--disable-sync"];

function fail(msg) { console.error(`view.chromium: FAIL: ${msg}`); process.exitCode = 1; }

async function main() {
  const [file, shot] = process.argv.slice(2).filter(a => !a.startsWith("--"));
  const measure = process.argv.includes("--measure");
  if (!file) { console.error("usage: node view_test.js VIEW.html [SCREENSHOT.png] [--measure]"); process.exit(2); }
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "alley-view-chromium-"));
  const ctx = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM || "/usr/bin/chromium", headless: true, args: FLAGS, viewport: { width: 1400, height: 1100 } });
  try {
    const page = ctx.pages()[0] || await ctx.newPage();
    const errors = [];
    page.on("console", m => { if (m.type() === "error") errors.push(`console: ${m.text()}`); });
    page.on("pageerror", e => errors.push(`page error: ${e.message}`));
    page.on("request", r => { if (!r.url().startsWith("file:") && !r.url().startsWith("data:")) errors.push(`network: ${r.url()}`); });
    const t0 = Date.now();
    await page.goto("file://" + path.resolve(file), { waitUntil: "load", timeout: 120000 });
    await page.waitForFunction(() => document.body.dataset.ready === "1", null, { timeout: 120000 });
    const loadMs = Date.now() - t0;
    const init = await page.evaluate(() => document.body.dataset.loadMs);
    console.log(`view.chromium: ${path.basename(file)} ${(fs.statSync(file).size / 1e6).toFixed(1)} MB, ` +
      `loaded and drawn in ${loadMs} ms (page init ${init} ms)`);
    await checkPanels(page);
    if (measure) await measureRedraw(page);
    await checkSlider(page);
    await checkFrameClick(page);
    await page.evaluate(() => {   // the whole run, the cursor a third in, the clicked frame still shown
      window.alleyView.setWindow(0, 1e9);
      window.alleyView.setCursor(+document.getElementById("slider").max / 3);
    });
    const png = await page.screenshot({ fullPage: true, path: shot || undefined });
    const w = png.readUInt32BE(16), h = png.readUInt32BE(20);
    console.log(`view.chromium: screenshot ${w}x${h}, ${png.length} bytes`);
    if (w < 1000 || h < 700 || png.length < 30000) fail(`screenshot ${w}x${h} ${png.length} B: too small for every panel`);
    for (const e of errors) fail(e);
  } finally {
    await ctx.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
}

async function checkPanels(page) {
  const p = await page.evaluate(() => {
    const inked = id => {   // pixels that are not white: the canvas was drawn on
      const c = document.getElementById(id), d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i] < 240 || d[i + 1] < 240 || d[i + 2] < 240) n++;
      return { n, w: c.width, h: c.height };
    };
    return { spacetime: inked("spacetime"), alley: inked("alley"), radio: inked("radio"),
      robots: document.querySelectorAll("#robots tr").length, rows: +document.getElementById("radio").dataset.rows,
      lines: +document.getElementById("spacetime").dataset.drawn };
  });
  for (const id of ["spacetime", "alley", "radio"])
    if (p[id].n < 500) fail(`panel ${id}: ${p[id].n} inked pixels of ${p[id].w}x${p[id].h}`);
  if (p.robots < 2) fail(`robots table: ${p.robots} rows`);
  if (!(p.lines > 0) || !(p.rows > p.lines)) fail(`space-time lines ${p.lines}, radio rows ${p.rows}`);
  console.log(`view.chromium: panels drawn: space-time ${p.lines} robots (${p.spacetime.n} px), alley (${p.alley.n} px), ` +
    `radio ${p.rows} rows (${p.radio.n} px), robots table ${p.robots - 1} rows`);
}

async function checkSlider(page) {
  const before = await page.evaluate(() => document.getElementById("alley").dataset.positions);
  const target = await page.evaluate(() => {   // half way through the run, as a user drags it
    const s = document.getElementById("slider"), v = (+s.max / 2).toFixed(2);
    s.value = v; s.dispatchEvent(new Event("input", { bubbles: true }));
    return v;
  });
  const after = await page.evaluate(() => document.getElementById("alley").dataset.positions);
  console.log(`view.chromium: slider to slot ${target}: bodies at [${before}] mm -> [${after}] mm`);
  if (!before || before === after) fail("moving the slider did not move the bodies");
}

async function checkFrameClick(page) {
  const i = await page.evaluate(() => {   // zoom to a slot with a state frame and click it
    const frames = JSON.parse(document.getElementById("data").textContent).frames;
    const k = frames.findIndex(f => f[3] === "state");
    if (k < 0) return -1;
    const u = frames[k][0] * 1e-6 / 4.0;
    window.alleyView.setWindow(u - 0.02, u + 0.02);
    return k;
  });
  if (i < 0) return fail("no state frame in the run");
  const { x, y } = await page.evaluate(k => window.alleyView.frameXY(k), i);
  await page.mouse.click(x, y);
  const text = await page.evaluate(() => document.getElementById("frame").textContent);
  console.log(`view.chromium: clicked frame ${i + 1}: ${text.slice(0, 160).replace(/\s+/g, " ")}...`);
  for (const want of ["origin", "seq", "hops left", "decision", "received by"])
    if (!text.includes(want)) fail(`frame panel lacks '${want}'`);
}

// Time to redraw every panel at a new cursor and a new window (the 10v10 figures).
async function measureRedraw(page) {
  const ms = await page.evaluate(() => {
    const t0 = performance.now();
    for (let k = 0; k < 20; k++) window.alleyView.setCursor(k * 7.3);
    const t1 = performance.now();
    for (let k = 0; k < 5; k++) window.alleyView.setWindow(0, 600 - k);
    return [(t1 - t0) / 20, (performance.now() - t1) / 5];
  });
  console.log(`view.chromium: cursor move ${ms[0].toFixed(1)} ms, whole-run window redraw ${ms[1].toFixed(0)} ms`);
}

main().catch(e => { fail(e.stack || String(e)); });
