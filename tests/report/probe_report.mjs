// Opens a cavopt report in headless Chromium (Debian's) and says, as JSON on
// stdout, what the page did: console errors, network requests, plots drawn,
// case-table rows per study, and what sorting and ticking a case changed.
// Screenshots of each study section go to the given folder.
//   node probe_report.mjs REPORT_DIR(report/, for playwright-core) PAGE.html SHOTS_DIR
import { createRequire } from 'node:module';
import { pathToFileURL } from 'node:url';
import path from 'node:path';
import fs from 'node:fs';

const [reportDir, pageFile, shotsDir] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(reportDir), 'package.json'));
const { chromium } = require('playwright-core');

// Playwright gives the browser a fresh profile of its own. Without the
// background-networking flags Chromium tries to reach Google's hosts at start.
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
         '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const out = { console_errors: [], page_errors: [], requests: [], studies: {} };
try {
  const context = await browser.newContext({ viewport: { width: 1400, height: 1000 } });
  const page = await context.newPage();
  const url = pathToFileURL(path.resolve(pageFile)).href;
  page.on('console', m => { if (m.type() === 'error') out.console_errors.push(m.text()); });
  page.on('pageerror', e => out.page_errors.push(String(e)));
  page.on('request', r => { if (r.url() !== url && !r.url().startsWith('data:')) out.requests.push(r.url()); });
  const t0 = Date.now();
  await page.goto(url, { waitUntil: 'load' });
  const settle = () => page.waitForFunction(
    () => window.cavoptReport && window.cavoptReport.plotsPending === 0, null, { timeout: 60000 });
  await settle();
  out.first_view_ms = Date.now() - t0;
  out.plots_on_load = await page.evaluate(() => window.cavoptReport.plotsDrawn);
  if (shotsDir) {
    fs.mkdirSync(shotsDir, { recursive: true });
    await page.screenshot({ path: path.join(shotsDir, 'top.png') });
  }
  // Open every study; each draws its plots when opened.
  await page.evaluate(() => document.querySelectorAll('details.study').forEach(d => { d.open = true; }));
  await page.waitForTimeout(200);
  await settle();
  out.all_open_ms = Date.now() - t0;
  out.plot_boxes = await page.locator('div.plot').count();
  out.plots_drawn = await page.evaluate(() => window.cavoptReport.plotsDrawn);
  out.plots_with_svg = await page.locator('div.plot.drawn .main-svg').evaluateAll(
    svgs => new Set(svgs.map(s => s.closest('div.plot'))).size);
  out.report_errors = await page.evaluate(() => window.cavoptReport.errors);
  for (const name of await page.locator('details.study').evaluateAll(ds => ds.map(d => d.dataset.study))) {
    const sec = page.locator(`details.study[data-study="${name}"]`);
    const s = {
      rows: await sec.locator('table.cases tbody tr').count(),
      plots: await sec.locator('div.plot.drawn').count(),
      failures: await sec.locator('div.failure').count(),
      logs: await sec.locator('div.failure pre.log').count(),
      plot_titles: await sec.locator('div.plot').evaluateAll(ds => ds.map(d => d.dataset.title)),
    };
    // Sorting: J ascending, then the column read back.
    const jHead = sec.locator('table.cases th[data-col="cost_J"]');
    if (await jHead.count()) {
      await jHead.click();
      s.sorted_J = await sec.locator('table.cases').evaluate(t => {
        const i = [...t.querySelectorAll('thead th')].findIndex(h => h.dataset.col === 'cost_J');
        return [...t.querySelectorAll('tbody tr')].map(r => r.children[i].textContent)
          .filter(x => x !== '').map(Number);
      });
    }
    // On demand: the traces of the first trajectory plot before and after
    // ticking one more case.
    const boxes = sec.locator('table.cases input.pick');
    if (await boxes.count()) {
      const traces = () => sec.locator('div.plot[data-title="Altitude against time"]')
        .evaluate(d => (d.data || []).length);
      s.traces_before = await traces();
      const unticked = sec.locator('table.cases input.pick:not(:checked)');
      if (await unticked.count()) {
        await unticked.first().check();
        await settle();
        s.traces_after = await traces();
      }
      // Axis titles of every drawn plot (units in brackets).
      s.axis_titles = await sec.locator('div.plot.drawn').evaluateAll(ds => ds.map(d => [
        d.layout && d.layout.xaxis && d.layout.xaxis.title && d.layout.xaxis.title.text,
        d.layout && d.layout.yaxis && d.layout.yaxis.title && d.layout.yaxis.title.text]));
    }
    if (shotsDir) {
      await sec.screenshot({ path: path.join(shotsDir, `study-${name}.png`) });
    }
    out.studies[name] = s;
  }
} finally {
  await browser.close();
}
console.log(JSON.stringify(out, null, 1));
