// browser.js - the page of `isosurf view VOLUME` against the native
// library, in headless Chromium (issue 30's target: a re-extraction in the
// page within 3x the native one-thread extraction of the same volume,
// level and method). Run by bench/browser.sh; prints a markdown table.
//   node bench/browser.js ISOSURF TMPDIR RUNS INPUT,LEVEL,OTHER[,OPTIONS...] ...
// Per case: the page's extraction of LEVEL (window.isosurfView.setLevel,
// its own timer around iso_extract), alternating with OTHER so that each
// is a re-extraction at a new level, median of RUNS; native: `isosurf bench
// INPUT -l LEVEL --threads 1 --index --runs RUNS` (warm median, the volume
// indexed once, as in the page's extractor), in the same run; and, when
// bench/vtkjs/vtk_mc.js exists (browser.sh bundles it where `npm ci` in
// bench/vtkjs has run), vtk.js's vtkImageMarchingCubes (merged points,
// normals computed) on the same samples in the same page, alternating the
// same levels.
'use strict';
const path = require('path');
const { execFileSync } = require('child_process');
const fs = require('fs');
const { chromium } = require(path.join(__dirname, '../tests/browser/node_modules/playwright-core'));
const VTK = path.join(__dirname, 'vtkjs/vtk_mc.js');
const vtk = fs.existsSync(VTK) ? fs.readFileSync(VTK, 'utf8') : null;

const [bin, tmp, runsArg, ...cases] = process.argv.slice(2);
const runs = Number(runsArg);
const median = v => { const s = [...v].sort((a, b) => a - b); return s[s.length >> 1]; };

(async () => {
  execFileSync('mkdir', ['-p', tmp]);
  const browser = await chromium.launch({
    executablePath: process.env.ISOSURF_CHROMIUM || '/usr/bin/chromium',
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  console.log('| volume | level | method | triangles | page (ms) | native 1 thread (ms) | page / native |' +
              (vtk ? ' vtk.js (ms) | its triangles | vtk.js / page |' : ''));
  console.log('|---|---|---|---|---|---|---|' + (vtk ? '---|---|---|' : ''));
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
    let vtkCells = '';
    if (vtk) {
      await page.addScriptTag({ content: vtk });
      const v = await page.evaluate(async ([l, o, n]) => {
        const info = JSON.parse(document.getElementById('isosurf-volume-info').textContent);
        const bin = atob(document.getElementById('isosurf-volume').textContent.trim());
        const bytes = new Uint8Array(bin.length);
        for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
        const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
        const buf = await new Response(stream).arrayBuffer();
        const types = { u8: Uint8Array, i8: Int8Array, u16: Uint16Array, i16: Int16Array,
                        u32: Uint32Array, i32: Int32Array, f32: Float32Array, f64: Float64Array };
        const samples = new types[info.dtype_name](buf);
        const g = info.geometry;
        const run = window.vtkMarchingCubes(samples, info.dims, g.slice(0, 3), g.slice(3, 6), true);
        const times = [];
        let last = null;
        for (let r = 0; r < n + 1; r++) {
          run(o);
          last = run(l);
          if (r > 0) times.push(last.ms);
        }
        times.sort((a, b) => a - b);
        return { ms: times[times.length >> 1], triangles: last.triangles };
      }, [Number(level), Number(other), runs]);
      vtkCells = ` ${v.ms.toFixed(1)} | ${v.triangles} | ${(v.ms / median(times)).toFixed(1)} |`;
    }
    await page.close();
    const nat = JSON.parse(execFileSync(bin, ['bench', input, ...opts, '-l', level, '-m', 'mc33',
                                              '--threads', '1', '--index', '--runs', String(runs),
                                              '--json'], { encoding: 'utf8' }));
    const p = median(times), n = 1e3 * nat.median;
    const name = path.basename(input) + (opts.length ? ' ' + opts.join(' ') : '');
    console.log(`| ${name} | ${level} | mc33 | ${tri} | ${p.toFixed(1)} | ${n.toFixed(1)} | ` +
                `${(p / n).toFixed(2)} |` + vtkCells);
    if (nat.triangles !== tri) console.log(`(triangles differ: native ${nat.triangles})`);
  }
  await browser.close();
})();
