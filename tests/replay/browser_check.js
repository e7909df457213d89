/* Renders a replay.html in headless Chromium (Debian's, WebGL through SwiftShader) and checks it:
   no console error, no request beyond the page's own file, a canvas that is not blank, a slider
   that changes the voxels drawn and the vehicle's position, a section view that hides the vehicle
   and the trajectory below their height (pixels of each drawn alone), the problem name shown as
   text. Prints the page's time to its first frame (performance marks), which it does not judge.
   usage: node browser_check.js REPLAY_HTML SCREENSHOT_PREFIX EXPECTED_PROBLEM_NAME
   Prints one JSON line of measurements; exit 0 when every check passed. */
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const zlib = require('zlib');
const { chromium } = require('playwright-core');

/** RGBA pixels of a PNG (8-bit RGB or RGBA, not interlaced: what Chromium writes). */
function decodePng(buf) {
  let p = 8, w = 0, h = 0, type = 0;
  const idat = [];
  while (p < buf.length) {
    const len = buf.readUInt32BE(p), kind = buf.toString('latin1', p + 4, p + 8), body = buf.subarray(p + 8, p + 8 + len);
    if (kind === 'IHDR') {
      w = body.readUInt32BE(0); h = body.readUInt32BE(4); type = body[9];
      if (body[8] !== 8 || body[12] !== 0 || (type !== 2 && type !== 6)) throw new Error('unsupported PNG');
    } else if (kind === 'IDAT') idat.push(body);
    p += 12 + len;
  }
  const bpp = type === 6 ? 4 : 3, stride = w * bpp, raw = zlib.inflateSync(Buffer.concat(idat));
  const out = Buffer.alloc(w * h * 4), prev = Buffer.alloc(stride), cur = Buffer.alloc(stride);
  for (let y = 0; y < h; ++y) {
    const f = raw[y * (stride + 1)];
    raw.copy(cur, 0, y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let i = 0; i < stride; ++i) {
      const a = i >= bpp ? cur[i - bpp] : 0, b = prev[i], c = i >= bpp ? prev[i - bpp] : 0;
      let v = cur[i];
      if (f === 1) v += a;
      else if (f === 2) v += b;
      else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) { const pa = Math.abs(b - c), pb = Math.abs(a - c), pc = Math.abs(a + b - 2 * c); v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      cur[i] = v & 255;
    }
    for (let x = 0; x < w; ++x) {
      out[4 * (y * w + x)] = cur[bpp * x]; out[4 * (y * w + x) + 1] = cur[bpp * x + 1]; out[4 * (y * w + x) + 2] = cur[bpp * x + 2];
      out[4 * (y * w + x) + 3] = bpp === 4 ? cur[bpp * x + 3] : 255;
    }
    cur.copy(prev);
  }
  return { w, h, px: out };
}

/** Share of pixels that differ from the most common colour (the background), and colours seen. */
function busyness(png) {
  const counts = new Map();
  for (let i = 0; i < png.px.length; i += 4) {
    const k = (png.px[i] << 16) | (png.px[i + 1] << 8) | png.px[i + 2];
    counts.set(k, (counts.get(k) || 0) + 1);
  }
  let top = 0;
  for (const c of counts.values()) top = Math.max(top, c);
  return { foreground: 1 - top / (png.w * png.h), colours: counts.size };
}

async function main() {
  const [html, shotPrefix, expectedName] = process.argv.slice(2);
  const failures = [];
  const check = (ok, what) => { if (!ok) failures.push(what); };
  const userData = fs.mkdtempSync(path.join(os.tmpdir(), 'replay-chromium-'));
  const t0 = Date.now();
  const ctx = await chromium.launchPersistentContext(userData, {
    executablePath: '/usr/bin/chromium', headless: true, viewport: { width: 1280, height: 800 },
    args: ['--headless', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking',
           '--disable-component-update', '--disable-sync', '--no-first-run'] });
  const pageUrl = 'file://' + path.resolve(html);
  const errors = [], requests = [];
  ctx.on('request', (r) => { if (r.url() !== pageUrl) requests.push(r.url()); });
  const page = ctx.pages()[0] || (await ctx.newPage());
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  const tNav = Date.now();
  await page.goto(pageUrl);
  await page.waitForFunction(() => window.replay && (window.replay.ready || document.getElementById('error').textContent), null, { timeout: 120000 });
  const openMs = Date.now() - tNav;
  const st = await page.evaluate(() => ({ ready: window.replay.ready, frames: window.replay.frames, timing: window.replay.timing,
                                            title: document.title, shownName: document.getElementById('title').textContent,
                                            scripts: document.scripts.length, error: document.getElementById('error').textContent }));
  check(st.ready, 'page ready (' + st.error + ')');
  check(st.title.indexOf(expectedName) === 0, 'document.title starts with the problem name as text: ' + JSON.stringify(st.title));
  check(st.shownName.indexOf(expectedName) === 0, 'panel title shows the problem name as text: ' + JSON.stringify(st.shownName));
  check(st.scripts === 5, 'the page has its 5 script elements, no more: ' + st.scripts);
  const state = () => page.evaluate(() => ({ voxels: +document.getElementById('status').dataset.voxels, vehicle: window.replay.vehicle,
                                             frame: window.replay.frame }));
  // The slider at a quarter of the run and at its end, moved with the keyboard as a user would.
  await page.focus('#time');
  await page.keyboard.press('Home');
  await page.keyboard.press('PageUp');  // a tenth of the range
  await page.keyboard.press('PageUp');
  const early = await state();
  await page.waitForTimeout(300);
  const shotEarly = await page.locator('#view canvas').screenshot({ path: shotPrefix + '_early.png' });
  await page.keyboard.press('End');
  const late = await state();
  // The region legend at the first skeleton snapshot with regions (SCOPE records one every few iterations).
  const legend = await page.evaluate(() => {
    const r = window.replay;
    for (const f of r.snapshotFrames) {
      r.setFrame(f);
      if (r.regions > 0) return { frame: f, regions: r.regions, rows: document.querySelectorAll('#legend tr').length };
    }
    return { regions: 0, snapshots: r.snapshotFrames.length };
  });
  check(legend.regions > 0 && legend.rows === 1 + Math.min(20, legend.regions) + (legend.regions > 20 ? 1 : 0),
        'the legend lists the regions of a snapshot: ' + JSON.stringify(legend));
  await page.evaluate((f) => window.replay.setFrame(f), late.frame);
  await page.waitForTimeout(300);
  const shotLate = await page.locator('#view canvas').screenshot({ path: shotPrefix + '.png' });
  // The section hides what is above it: each part drawn alone, from a view that follows the vehicle.
  await page.evaluate(() => window.replay.view('follow'));
  const clip = await page.evaluate(() => {
    const r = window.replay, z = r.vehicle[2], rad = r.vehicleRadius;
    const at = (h) => { r.section(h); return { z: h, vehicle: r.pixels('vehicle'), frustum: r.pixels('frustum'), trajectory: r.pixels('trajectory') }; };
    return { above: at(Math.max(z + rad, r.trajectoryZ[1]) + 0.05), belowVehicle: at(z - rad - 0.05),
             belowFlight: at(Math.min(z - rad, r.trajectoryZ[0]) - 0.05) };
  });
  check(clip.above.vehicle > 0 && clip.above.frustum > 0 && clip.above.trajectory > 0, 'vehicle, frustum and trajectory drawn below the section: ' + JSON.stringify(clip.above));
  check(clip.belowVehicle.vehicle === 0, 'a section below the vehicle hides it: ' + JSON.stringify(clip.belowVehicle));
  check(clip.belowVehicle.frustum < clip.above.frustum, 'a section below the vehicle cuts its frustum: ' + JSON.stringify(clip.belowVehicle));
  check(clip.belowFlight.trajectory === 0 && clip.belowFlight.vehicle === 0, 'a section below the flight hides the trajectory: ' + JSON.stringify(clip.belowFlight));
  await page.evaluate(() => window.replay.view('3d'));
  await page.check('#section');
  await page.evaluate(() => window.replay.section(1.2));
  await page.waitForTimeout(300);
  await page.locator('#view canvas').screenshot({ path: shotPrefix + '_section.png' });
  const b1 = busyness(decodePng(shotEarly)), b2 = busyness(decodePng(shotLate));
  check(b2.foreground > 0.02 && b2.colours > 50, 'canvas is not blank: ' + JSON.stringify(b2));
  check(early.frame > 0 && late.frame === st.frames - 1, 'slider moved the frame: ' + early.frame + ' -> ' + late.frame);
  check(late.voxels > early.voxels && early.voxels > 0, 'voxels drawn change with the slider: ' + early.voxels + ' -> ' + late.voxels);
  const moved = Math.hypot(late.vehicle[0] - early.vehicle[0], late.vehicle[1] - early.vehicle[1], late.vehicle[2] - early.vehicle[2]);
  check(moved > 0.1, 'vehicle position changes with the slider: ' + moved.toFixed(3) + ' m');
  await ctx.close();
  fs.rmSync(userData, { recursive: true, force: true });
  check(errors.length === 0, 'no console errors: ' + JSON.stringify(errors));
  check(requests.length === 0, 'no request beyond the page: ' + JSON.stringify(requests));
  const tm = st.timing || {};
  console.log('time to first frame ' + tm['first-frame'] + ' ms from navigation start (script ' + tm.start + ', inflated ' + tm.inflated +
              ', decoded ' + tm.decoded + ', WebGL context ' + tm.context + ', scene built ' + tm.built + '), load average ' + os.loadavg()[0].toFixed(1));
  console.log(JSON.stringify({ openMs, timing: st.timing, frames: st.frames, early, late, clip, legend, canvas: b2, totalMs: Date.now() - t0, failures }));
  process.exit(failures.length ? 1 : 0);
}
main().catch((e) => { console.error(e); process.exit(2); });
