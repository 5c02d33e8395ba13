// browser.js - the page of `isosurf view VOLUME` against the native
// library, in headless Chromium (issue 30's target: a re-extraction in the
// page within 3x the native one-thread extraction of the same volume,
// level and method). Run by bench/browser.sh; prints a markdown table.
//   node bench/browser.js ISOSURF TMPDIR RUNS INPUT,LEVEL,OTHER[,OPTIONS...] ...
// Per case: the page's extraction of LEVEL (window.isosurfView.setLevel,
// its own timer around iso_extract), alternating with OTHER so that each
// is a re-extraction at a new level, median of RUNS; native: `isosurf bench
// INPUT -l LEVEL --threads 1 --index --runs RUNS` (warm median, the volume
// indexed once, as in the page's extractor), in the same run.
'use strict';
const path = require('path');
const { execFileSync } = require('child_process');
const { chromium } = require(path.join(__dirname, '../tests/browser/node_modules/playwright-core'));

const [bin, tmp, runsArg, ...cases] = process.argv.slice(2);
const runs = Number(runsArg);
const median = v => { const s = [...v].sort((a, b) => a - b); return s[s.length >> 1]; };

(async () => {
  execFileSync('mkdir', ['-p', tmp]);
  const browser = await chromium.launch({
    executablePath: process.env.ISOSURF_CHROMIUM || '/usr/bin/chromium',
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  console.log('| volume | level | method | triangles | page (ms) | native 1 thread (ms) | page / native |');
  console.log('|---|---|---|---|---|---|---|');
  for (const c of cases) {
    const [input, level, other, ...opts] = c.split(',');
    const html = path.join(tmp, 'bench.html');
    execFileSync(bin, ['view', input, ...opts, '-o', html, '-l', level, '-q']);
    const page = await browser.newPage();
    await page.goto('file://' + html);
    await page.waitForFunction(() => window.isosurfView && window.isosurfView.ready, null,
                               { timeout: 300000 });
    const times = [];
    let tri = 0;
    for (let r = 0; r < runs + 1; r++) {
      await page.evaluate(x => window.isosurfView.setLevel(x), Number(other));
      const got = await page.evaluate(x => window.isosurfView.setLevel(x), Number(level));
      if (r > 0) times.push(got.ms); // the first pays the module's compilation
      tri = got.triangles;
    }
    await page.close();
    const nat = JSON.parse(execFileSync(bin, ['bench', input, ...opts, '-l', level, '-m', 'mc33',
                                              '--threads', '1', '--index', '--runs', String(runs),
                                              '--json'], { encoding: 'utf8' }));
    const p = median(times), n = 1e3 * nat.median;
    const name = path.basename(input) + (opts.length ? ' ' + opts.join(' ') : '');
    console.log(`| ${name} | ${level} | mc33 | ${tri} | ${p.toFixed(1)} | ${n.toFixed(1)} | ` +
                `${(p / n).toFixed(2)} |`);
    if (nat.triangles !== tri) console.log(`(triangles differ: native ${nat.triangles})`);
  }
  await browser.close();
})();
