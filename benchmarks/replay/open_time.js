/* Time to a replay's first frame in headless Chromium (Debian's, WebGL through SwiftShader, the
   flags of tests/replay/browser_check.js), from the page's performance marks (replay.timing):
   ROUNDS fresh browsers, each opening the page once cold (the browser's first page, which also
   starts its GPU process) and WARM more times (a new page in the same browser).
   usage: NODE_PATH=<dir with playwright-core> node open_time.js REPLAY_HTML [ROUNDS [WARM]]
   Prints the medians of the parts (ms) and the load average; judges nothing. */
'use strict';
const fs = require('fs');
const os = require('os');
const path = require('path');
const { chromium } = require('playwright-core');

const parts = [['parse', 'start'], ['inflate', 'inflated'], ['decode', 'decoded'], ['context', 'context'],
               ['scene', 'built'], ['draw', 'first-frame']];

async function openOnce(page, url) {
  await page.goto('about:blank');
  await page.goto(url);
  await page.waitForFunction(() => window.replay && (window.replay.ready || document.getElementById('error').textContent), null,
                             { timeout: 300000 });
  const t = await page.evaluate(() => window.replay.timing || null);
  if (!t) throw new Error(url + ': the page failed: ' + (await page.textContent('#error')));
  return Object.assign({ load: os.loadavg()[0] }, t);
}

function median(a) {
  const s = a.slice().sort((x, y) => x - y), m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}

function summary(kind, rows) {
  if (!rows.length) return;
  let prev = 0;
  const out = [];
  for (const [name, mark] of parts) {
    const at = median(rows.map((r) => r[mark]));
    out.push(name + ' ' + Math.round(at - prev));
    prev = at;
  }
  const ff = rows.map((r) => r['first-frame']), load = rows.map((r) => r.load);
  console.log(kind + ' (' + rows.length + '): first frame ' + Math.round(median(ff)) + ' ms (' + Math.min(...ff) + ' to ' + Math.max(...ff) +
              '); parts ' + out.join(', ') + '; load average ' + Math.min(...load).toFixed(1) + ' to ' + Math.max(...load).toFixed(1));
}

async function main() {
  const [html, rounds = '3', warm = '2'] = process.argv.slice(2);
  const url = 'file://' + path.resolve(html), cold = [], hot = [];
  for (let r = 0; r < +rounds; ++r) {
    const userData = fs.mkdtempSync(path.join(os.tmpdir(), 'replay-open-'));
    const ctx = await chromium.launchPersistentContext(userData, {
      executablePath: '/usr/bin/chromium', headless: true, viewport: { width: 1280, height: 800 },
      args: ['--headless', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking',
             '--disable-component-update', '--disable-sync', '--no-first-run'] });
    const page = ctx.pages()[0] || (await ctx.newPage());
    cold.push(await openOnce(page, url));
    for (let w = 0; w < +warm; ++w) hot.push(await openOnce(page, url));
    await ctx.close();
    fs.rmSync(userData, { recursive: true, force: true });
  }
  console.log(html + ' (' + (fs.statSync(html).size / 1e6).toFixed(2) + ' MB)');
  summary('cold', cold);
  summary('warm', hot);
}
main().catch((e) => { console.error(e); process.exit(2); });
