// Opens replay pages headless from file:// and fails on a console error or uncaught exception,
// a blank canvas, or a vehicle that scrubbing to the end does not put on the flight's last
// sample. Usage: node check.mjs [--screenshot OUT.png] [--play SECONDS] PAGE.html[:FLIGHT.csv[,FLIGHT.csv...]] ...
// (without CSVs the end position is not checked). Prints one JSON line of measurements per page.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { pathToFileURL } from 'node:url';
import { inflateSync } from 'node:zlib';

const require = createRequire(import.meta.url);
const { chromium } = require(process.env.PLAYWRIGHT_CORE || 'playwright-core');

const args = process.argv.slice(2);
let screenshot = null, play = 3;
const pages = [];
for (let i = 0; i < args.length; i++) {
  if (args[i] === '--screenshot') screenshot = args[++i];
  else if (args[i] === '--play') play = Number(args[++i]);
  else pages.push(args[i]);
}

// The last data row's x,y,z of a CSV, read here so the check does not trust the page's data.
function lastPosition(csv) {
  const lines = readFileSync(csv, 'utf8').trim().split(/\r?\n/);
  const head = lines[0].split(',').map((s) => s.trim());
  const row = lines[lines.length - 1].split(',');
  return ['x', 'y', 'z'].map((c) => Number(row[head.indexOf(c)]));
}

// Fraction of the pixels of a PNG screenshot that share its most common colour (8-bit RGB(A),
// non-interlaced, as Chromium writes them).
function dominantShare(png) {
  let off = 8, width = 0, height = 0, channels = 4;
  const idat = [];
  while (off < png.length) {
    const len = png.readUInt32BE(off), type = png.toString('ascii', off + 4, off + 8);
    const body = png.subarray(off + 8, off + 8 + len);
    if (type === 'IHDR') { width = body.readUInt32BE(0); height = body.readUInt32BE(4); channels = body[9] === 6 ? 4 : 3; }
    if (type === 'IDAT') idat.push(body);
    off += 12 + len;
  }
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const prev = new Uint8Array(stride), cur = new Uint8Array(stride);
  const counts = new Map();
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? cur[x - channels] : 0, b = prev[x], c = x >= channels ? prev[x - channels] : 0;
      let v = line[x];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) { const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c); v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      cur[x] = v & 255;
    }
    for (let x = 0; x < stride; x += channels) {
      const key = (cur[x] << 16) | (cur[x + 1] << 8) | cur[x + 2];
      counts.set(key, (counts.get(key) || 0) + 1);
    }
    prev.set(cur);
  }
  return Math.max(...counts.values()) / (width * height);
}

const launched = performance.now();
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync'],
});
const launchMs = performance.now() - launched;
let failures = 0;
for (const spec of pages) {
  const [page, csvs] = spec.split(':');
  const problems = [];
  const context = await browser.newContext({ viewport: { width: 1280, height: 760 } });
  const tab = await context.newPage();
  tab.on('console', (m) => { if (m.type() === 'error') problems.push('console error: ' + m.text()); });
  tab.on('pageerror', (e) => problems.push('uncaught exception: ' + e.message));
  // The page must not reach for the network: any request but file:, data: and blob: fails it.
  tab.on('request', (r) => { if (!/^(file|data|blob):/.test(r.url())) problems.push('network request: ' + r.url()); });
  const t0 = performance.now();
  await tab.goto(pathToFileURL(page).href);
  await tab.waitForFunction(() => window.__replay && (window.__replay.ready || window.__replay.error), null, { timeout: 20000 });
  const openWallMs = performance.now() - t0;
  const opened = await tab.evaluate(() => ({ openMs: window.__replay.openMs, setupMs: window.__replay.setupMs, error: window.__replay.error }));
  if (opened.error) problems.push('page error: ' + opened.error);
  const result = { page, launchMs: Math.round(launchMs), openWallMs: Math.round(openWallMs), ...opened };
  if (!opened.error) {
    // The picture for the docs: 60 % of the way, before playing lowers the resolution.
    if (screenshot && spec === pages[0]) {
      await tab.evaluate(() => window.__replay.seek(window.__replay.start + 0.6 * (window.__replay.end - window.__replay.start)));
      await tab.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
      await tab.screenshot({ path: screenshot });
    }
    // Play at 1x for a while: the page measures its own frame intervals and work. The first
    // 1.5 s are a warm-up in which the page may lower its resolution (dynamic resolution).
    await tab.evaluate(() => { window.__replay.seek(window.__replay.start); window.__replay.play(); });
    await tab.waitForTimeout(1500);
    await tab.evaluate(() => window.__replay.resetFrames());
    await tab.waitForTimeout(play * 1000);
    result.renderScale = await tab.evaluate(() => window.__replay.renderScale);
    const stats = await tab.evaluate(() => window.__replay.frameStats());
    result.frames = stats.interval && stats.interval.n;
    result.fps = stats.interval && +(1000 / stats.interval.mean).toFixed(1);
    result.intervalMs = stats.interval && { median: +stats.interval.median.toFixed(2), p95: +stats.interval.p95.toFixed(2), max: +stats.interval.max.toFixed(2) };
    result.workMs = stats.work && { mean: +stats.work.mean.toFixed(2), p95: +stats.work.p95.toFixed(2) };
    // Every control once, so that a handler that throws fails the check.
    for (const v of ['follow', 'top', 'side', 'orbit']) await tab.click(`[data-view=${v}]`);
    for (const key of ['f', 't', 's', 'o', 'ArrowRight', 'Shift+ArrowRight', 'ArrowLeft', 'ArrowUp', 'ArrowDown', 'Home', 'Space', 'Space', 'End']) await tab.keyboard.press(key);
    await tab.selectOption('#speed', '8');
    await tab.selectOption('#colour', 'flight');
    await tab.click('#play');
    const box = await (await tab.$('#scene canvas')).boundingBox();
    await tab.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await tab.mouse.down();
    await tab.mouse.move(box.x + box.width / 2 + 60, box.y + box.height / 2 + 30, { steps: 5 });
    await tab.mouse.up();
    await tab.mouse.down({ button: 'right' });
    await tab.mouse.move(box.x + box.width / 2 - 40, box.y + box.height / 2, { steps: 5 });
    await tab.mouse.up({ button: 'right' });
    await tab.mouse.wheel(0, -300);
    await tab.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
    await tab.evaluate(() => { window.__replay.setView('orbit'); window.__replay.setSpeed(1); });
    // Scrub to the end as a user would: the slider, then its input event.
    await tab.evaluate(() => {
      window.__replay.pause();
      const s = document.getElementById('slider');
      s.value = s.max;
      s.dispatchEvent(new Event('input'));
    });
    await tab.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
    const state = await tab.evaluate(() => window.__replay.flights.map((f) => ({ name: f.name, position: f.position, samples: f.samples, sample: f.sample })));
    const files = csvs ? csvs.split(',') : [];
    if (files.length && files.length !== state.length) problems.push(`the page shows ${state.length} flights, expected ${files.length}`);
    files.forEach((csv, k) => {
      const want = lastPosition(csv), got = state[k] && state[k].position;
      const off = got ? Math.hypot(got[0] - want[0], got[1] - want[1], got[2] - want[2]) : Infinity;
      if (!(off < 1e-3)) problems.push(`flight ${k} (${csv}): at t = end the vehicle is at ${JSON.stringify(got)}, the last sample is at ${JSON.stringify(want)}`);
    });
    result.endOffsetsM = files.map((csv, k) => {
      const want = lastPosition(csv), got = state[k] && state[k].position;
      return got ? +Math.hypot(got[0] - want[0], got[1] - want[1], got[2] - want[2]).toExponential(2) : null;
    });
    await tab.evaluate(() => window.__replay.seek(window.__replay.start + 0.6 * (window.__replay.end - window.__replay.start)));
    await tab.evaluate(() => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))));
    // A canvas that drew nothing is one colour; thin lines on the sky are a few per cent of it.
    const canvas = await tab.$('#scene canvas');
    const shot = await canvas.screenshot();
    result.dominantColourShare = +dominantShare(shot).toFixed(3);
    if (result.dominantColourShare > 0.995) problems.push(`the canvas is blank: ${(100 * result.dominantColourShare).toFixed(1)} % of its pixels are one colour`);
  }
  result.problems = problems;
  console.log(JSON.stringify(result));
  if (problems.length) failures++;
  await context.close();
}
await browser.close();
if (failures) {
  console.error(`browser-check: ${failures} page(s) failed`);
  process.exit(1);
}
