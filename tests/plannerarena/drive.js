// Drives a running Planner Arena (the R/Shiny app) with headless Chromium through playwright-core:
// Overall performance for two attributes, Progress for one, and Regression. Every plot must be
// drawn (a PNG with pixels, no Shiny error or validation message in its place), and the first
// planner's progress curve must rise (read from the plot's pixels). Writes one screenshot per
// view and report.json into the output folder; exit status 0 only when every check passed.
//
// node drive.js URL OUTDIR PERF_ATTR,PERF_ATTR PROGRESS_ATTR
'use strict';
const fs = require('fs');
const path = require('path');
const { chromium } = require('playwright-core');

const [url, outDir, perfAttrs, progressAttr] = process.argv.slice(2);
if (!url || !outDir || !perfAttrs || !progressAttr) {
    console.error('usage: node drive.js URL OUTDIR PERF_ATTR[,PERF_ATTR] PROGRESS_ATTR');
    process.exit(2);
}
const failures = [];
const report = { views: [] };

// Sets a selectize input the way a click would (the UI shows it and Shiny receives it).
async function choose(page, id, value) {
    await page.waitForFunction((id) => {
        const el = document.getElementById(id);
        return el && el.selectize;
    }, id, { timeout: 60000 });
    const options = await page.evaluate((id) => Object.keys(document.getElementById(id).selectize.options), id);
    if (!options.includes(value))
        throw new Error(`#${id} offers no '${value}' (it offers: ${options.join(', ')})`);
    await page.evaluate(([id, value]) => document.getElementById(id).selectize.setValue(value), [id, value]);
}

// Waits until the plot output `id` shows a new image (not `previous`) with Shiny idle, or until it
// (or the page holding it) has shown the same error or validation message for 5 s: messages such
// as "Select a version" show for a moment while the page's inputs arrive.
async function plotDrawn(page, id, previous) {
    const state = () => page.evaluate(([id, previous]) => {
        const busy = document.documentElement.classList.contains('shiny-busy');
        const el = document.getElementById(id);
        const errs = Array.from(document.querySelectorAll('.shiny-output-error'))
            .filter((e) => e.offsetParent !== null && e.innerText.trim() !== '')
            .map((e) => e.innerText.trim()).join(' | ');
        const img = el ? el.querySelector('img') : null;
        const drawn = !!(img && img.complete && img.naturalWidth > 0 && img.src !== previous &&
            !el.classList.contains('recalculating'));
        return {
            busy, drawn, errs,
            error: el && el.classList.contains('shiny-output-error') ? el.innerText.trim() : (el ? null : errs || 'no output'),
            src: img ? img.src : null,
            width: drawn ? img.naturalWidth : 0,
            height: drawn ? img.naturalHeight : 0,
        };
    }, [id, previous || '']);
    const t0 = Date.now();
    let last = null, since = Date.now();
    while (Date.now() - t0 < 180000) {
        const s = await state();
        if (s.drawn && !s.busy) {
            await page.waitForTimeout(500);
            return state();
        }
        const key = `${s.busy}|${s.error}|${s.errs}`;
        if (key !== last) {
            last = key;
            since = Date.now();
        } else if (!s.busy && s.error && Date.now() - since > 5000)
            return s;
        await page.waitForTimeout(250);
    }
    return { error: `${id}: not drawn within 180 s`, width: 0, height: 0 };
}

// Every Shiny error or validation message on the page (the text a user would see instead of an output).
async function pageErrors(page) {
    return page.evaluate(() =>
        Array.from(document.querySelectorAll('.shiny-output-error'))
            .filter((e) => e.offsetParent !== null && e.innerText.trim() !== '')
            .map((e) => `${e.id || e.className}: ${e.innerText.trim()}`));
}

// The first planner's curve (ggplot's first hue, #F8766D) inside the panel (the grey #EBEBEB
// area): its mean pixel row over the leftmost and the rightmost 5 % of its extent.
async function curveEnds(page, id) {
    return page.evaluate(async (id) => {
        const img = document.getElementById(id).querySelector('img');
        const c = document.createElement('canvas');
        c.width = img.naturalWidth;
        c.height = img.naturalHeight;
        const ctx = c.getContext('2d');
        ctx.drawImage(img, 0, 0);
        const d = ctx.getImageData(0, 0, c.width, c.height).data;
        const near = (i, r, g, b, tol) =>
            Math.abs(d[i] - r) <= tol && Math.abs(d[i + 1] - g) <= tol && Math.abs(d[i + 2] - b) <= tol;
        let x0 = c.width, x1 = -1, y0 = c.height, y1 = -1;
        for (let y = 0; y < c.height; ++y)
            for (let x = 0; x < c.width; ++x)
                if (near(4 * (y * c.width + x), 235, 235, 235, 1)) {
                    x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
                }
        if (x1 < 0)
            return { error: 'no plot panel found' };
        const cols = new Map();
        for (let y = y0; y <= y1; ++y)
            for (let x = x0; x <= x1; ++x)
                if (near(4 * (y * c.width + x), 248, 118, 109, 12)) {
                    if (!cols.has(x)) cols.set(x, []);
                    cols.get(x).push(y);
                }
        if (cols.size === 0)
            return { error: 'no curve of the first planner in the panel' };
        const xs = Array.from(cols.keys()).sort((a, b) => a - b);
        const span = xs[xs.length - 1] - xs[0];
        const meanRow = (sel) => {
            const ys = xs.filter(sel).flatMap((x) => cols.get(x));
            return ys.reduce((a, b) => a + b, 0) / ys.length;
        };
        return {
            panel: { x0, x1, y0, y1 },
            curveX: [xs[0], xs[xs.length - 1]],
            startRow: meanRow((x) => x <= xs[0] + 0.05 * span),
            endRow: meanRow((x) => x >= xs[xs.length - 1] - 0.05 * span),
        };
    }, id);
}

async function view(page, name, outputs, check) {
    const shot = path.join(outDir, `${name}.png`);
    const errors = await pageErrors(page);
    await page.screenshot({ path: shot, fullPage: true });
    const entry = { name, screenshot: shot, outputs, errors };
    for (const o of outputs) {
        if (o.error) failures.push(`${name}: ${o.id} shows an error: ${o.error}`);
        else if (!(o.width > 0 && o.height > 0)) failures.push(`${name}: ${o.id} not drawn`);
    }
    for (const e of errors)
        if (!outputs.some((o) => o.error && e.includes(o.error))) failures.push(`${name}: ${e}`);
    if (check) Object.assign(entry, await check());
    report.views.push(entry);
    console.log(`${name}: ${outputs.map((o) => `${o.id} ${o.width}x${o.height}${o.error ? ' ERROR' : ''}`).join(', ')}` +
        (errors.length ? ` errors: ${errors.join(' | ')}` : ''));
}

async function tab(page, value) {
    await page.click(`a[data-value="${value}"]`);
}

(async () => {
    fs.mkdirSync(outDir, { recursive: true });
    const profile = fs.mkdtempSync(path.join(outDir, 'chromium-profile-'));
    const browser = await chromium.launchPersistentContext(profile, {
        executablePath: '/usr/bin/chromium',
        headless: true,
        viewport: { width: 1400, height: 1000 },
        args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
            '--disable-component-update', '--disable-sync', '--no-first-run'],
    });
    const page = browser.pages()[0] || (await browser.newPage());
    // Only the app itself: its page also asks for an analytics script from the internet.
    const origin = new URL(url).origin;
    await page.route('**/*', (route) => (route.request().url().startsWith(origin) ? route.continue() : route.abort()));
    page.on('pageerror', (e) => failures.push(`page script error: ${e.message}`));
    try {
        await page.goto(url, { waitUntil: 'load', timeout: 60000 });
        await page.waitForFunction(() => window.Shiny && window.Shiny.shinyapp && window.Shiny.shinyapp.isConnected(),
            null, { timeout: 60000 });

        // Overall performance, one view per attribute.
        await tab(page, 'performance');
        let previous = null;
        for (const attr of perfAttrs.split(',')) {
            await choose(page, 'perf_attr', attr);
            const plot = await plotDrawn(page, 'perf_plot', previous);
            previous = plot.src;
            await page.waitForSelector('#perf_missing_data_table table', { timeout: 60000 }).catch(() => {});
            const table = await page.evaluate(() =>
                Array.from(document.querySelectorAll('#perf_missing_data_table tr'))
                    .map((tr) => Array.from(tr.children).map((td) => td.innerText.trim())));
            await view(page, `performance_${attr}`, [{ id: 'perf_plot', ...plot, src: undefined }],
                async () => ({ missingDataTable: table }));
        }

        // Progress.
        await tab(page, 'progress');
        await choose(page, 'progress', progressAttr);
        const prog = await plotDrawn(page, 'prog_plot', null);
        const counts = await plotDrawn(page, 'prog_num_measurements_plot', null);
        await view(page, `progress_${progressAttr}`,
            [{ id: 'prog_plot', ...prog, src: undefined }, { id: 'prog_num_measurements_plot', ...counts, src: undefined }],
            async () => {
                const ends = prog.error ? { error: 'no plot' } : await curveEnds(page, 'prog_plot');
                if (ends.error) failures.push(`progress: ${ends.error}`);
                // Pixel rows grow downwards: a rising curve ends on a smaller row than it starts.
                else if (!(ends.startRow - ends.endRow > 0.1 * (ends.panel.y1 - ends.panel.y0)))
                    failures.push(`progress: the first planner's curve does not rise (rows ${ends.startRow} -> ${ends.endRow})`);
                return { curve: ends };
            });

        // Regression.
        await tab(page, 'regression');
        const regr = await plotDrawn(page, 'regr_plot', null);
        await view(page, 'regression', [{ id: 'regr_plot', ...regr, src: undefined }]);
    } catch (e) {
        failures.push(`driver: ${e.message}`);
        await page.screenshot({ path: path.join(outDir, 'failure.png'), fullPage: true }).catch(() => {});
    }
    await browser.close();
    fs.rmSync(profile, { recursive: true, force: true });
    report.failures = failures;
    fs.writeFileSync(path.join(outDir, 'report.json'), JSON.stringify(report, null, 2));
    for (const f of failures) console.error(`FAIL ${f}`);
    process.exit(failures.length ? 1 : 0);
})();
