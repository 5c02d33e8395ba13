// test_volume_view.js - the page of `isosurf view VOLUME` in headless
// Chromium (issue 30). Usage: node test_volume_view.js PATH_TO_ISOSURF TMPDIR
// (run.sh checks the set-up; ISOSURF_CH2 names the ch2 MRI, default
// Debian's mricron-data copy, skipped with a note where it is missing).
//
// For the gyroid and the ch2 MRI (every second sample), at 5 levels with mc33 and one each with
// mc and sn, the page's window.isosurfView.setLevel counts equal those of
// `isosurf extract` at that level and method, and meshBytes('ply') is the
// PLY the CLI writes, byte for byte (the WebAssembly build runs the
// library's own C with the same IEEE arithmetic; where bytes differ the
// test says so and fails); one GLB too. Moving the slider (an input event
// on #level) changes the picture and the counts; the page asks for nothing
// over the network and logs no console error; a volume over the cap is
// refused with the message, and nothing is written.
'use strict';
const fs = require('fs');
const path = require('path');
const { execFileSync, spawnSync } = require('child_process');
const { chromium } = require('playwright-core');
const { decodePng } = require('./png.js');
const { openPage } = require('./page.js');

const [bin, tmp] = process.argv.slice(2);
const CHROMIUM = process.env.ISOSURF_CHROMIUM || '/usr/bin/chromium';
const CH2 = process.env.ISOSURF_CH2 || '/usr/share/mricron/templates/ch2.nii.gz';
let passed = 0, failed = 0;

function check(ok, what) {
  if (ok) passed++;
  else { failed++; console.error('FAIL: ' + what); }
}
function isosurf(...args) { return execFileSync(bin, args, { encoding: 'utf8' }); }
function file(name) { return path.join(tmp, name); }

// The counts in a PLY's header.
function plyCounts(bytes) {
  const head = Buffer.from(bytes.slice(0, 600)).toString('latin1');
  const v = /element vertex (\d+)/.exec(head), f = /element face (\d+)/.exec(head);
  return { vertices: Number(v[1]), triangles: Number(f[1]) };
}

// The page's bytes (a Uint8Array in the page) come back as base64: an
// array of numbers through page.evaluate would take minutes.
const TO_BASE64 = `function (u) {
  let s = '';
  for (let i = 0; i < u.length; i += 32768)
    s += String.fromCharCode.apply(null, u.subarray(i, i + 32768));
  return btoa(s);
}`;

function open(browser, html) {
  return openPage(browser, html, { viewport: { width: 800, height: 600 }, ready: 'ready',
                                   timeout: 120000 });
}

function checkClean(v, what) {
  check(v.problems.length === 0, `${what}: ${v.problems.join('; ')}`);
  check(v.requests.length === 0, `${what}: the page asked for ${v.requests.join(', ')}`);
}

// The page's mesh at `level` and `method` against the CLI's.
async function compareLevel(v, input, name, level, method) {
  const what = `${name} ${method} at ${level}`;
  const ply = file(`${name}-${method}-${level}.ply`);
  isosurf('extract', ...input, '-l', String(level), '-m', method, '-o', ply, '-q');
  const cli = fs.readFileSync(ply);
  const got = await v.page.evaluate(async ([l, m, toBase64]) => {
    await window.isosurfView.setMethod(m);
    const r = await window.isosurfView.setLevel(l);
    const bytes = await window.isosurfView.meshBytes('ply');
    return { r, bytes: (0, eval)('(' + toBase64 + ')')(bytes) };
  }, [level, method, TO_BASE64]);
  got.bytes = Buffer.from(got.bytes, 'base64');
  const want = plyCounts(cli);
  check(got.r.level === level, `${what}: the page says level ${got.r.level}`);
  check(got.r.vertices === want.vertices && got.r.triangles === want.triangles,
        `${what}: page ${got.r.vertices} vertices, ${got.r.triangles} triangles; CLI ` +
        `${want.vertices}, ${want.triangles}`);
  check(want.triangles > 0, `${what}: the CLI's mesh is empty (a level outside the data)`);
  check(got.r.ms >= 0 && got.r.ms < 60000, `${what}: time ${got.r.ms} ms`);
  const same = Buffer.compare(got.bytes, cli) === 0;
  check(same, `${what}: the page's PLY (${got.bytes.length} bytes) differs from the CLI's ` +
              `(${cli.length} bytes)`);
}

async function testVolume(browser, input, name, levels) {
  const html = file(`${name}.html`);
  isosurf('view', ...input, '-o', html, '-l', String(levels[0]), '-q');
  const v = await open(browser, html);
  const ready = await v.page.evaluate(() => window.isosurfView.ready);
  check(ready === true, `${name}: window.isosurfView.ready is ${ready}`);
  // the page marks `isosurf info`'s suggestions
  const marks = await v.page.evaluate(() =>
    JSON.parse(document.getElementById('isosurf-volume-info').textContent).marks);
  const sug = JSON.parse(isosurf('info', ...input, '--json')).suggested_levels;
  const want = [...sug.otsu1, ...sug.otsu2, ...Object.values(sug.ct || {})];
  check(JSON.stringify(marks.map(m => m.level)) === JSON.stringify(want),
        `${name}: marks ${JSON.stringify(marks)}, info suggests ${JSON.stringify(want)}`);
  for (const level of levels) await compareLevel(v, input, name, level, 'mc33');
  await compareLevel(v, input, name, levels[2], 'mc');
  await compareLevel(v, input, name, levels[3], 'sn');
  // one GLB, as the CLI writes it
  const glb = file(`${name}.glb`);
  isosurf('extract', ...input, '-l', String(levels[1]), '-m', 'mc33', '-o', glb, '-q');
  const pageGlb = Buffer.from(await v.page.evaluate(async ([l, toBase64]) => {
    await window.isosurfView.setMethod('mc33');
    await window.isosurfView.setLevel(l);
    return (0, eval)('(' + toBase64 + ')')(await window.isosurfView.meshBytes('glb'));
  }, [levels[1], TO_BASE64]), 'base64');
  const cliGlb = fs.readFileSync(glb);
  check(Buffer.compare(pageGlb, cliGlb) === 0,
        `${name}: the page's GLB (${pageGlb.length} bytes) differs from the CLI's (${cliGlb.length})`);
  await testSlider(v, name);
  checkClean(v, name);
  await v.page.close();
}

// An input event on the slider re-extracts: other counts, another picture.
async function testSlider(v, name) {
  const canvas = v.page.locator('#view');
  const frame = () => v.page.evaluate(() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r))));
  await frame();
  const before = decodePng(await canvas.screenshot());
  const countsBefore = await v.page.evaluate(() => document.getElementById('counts').textContent);
  await v.page.evaluate(() => {
    const s = document.getElementById('level');
    s.value = String(Math.round(0.25 * Number(s.max)));
    s.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await v.page.waitForFunction(c => document.getElementById('counts').textContent !== c,
                               countsBefore, { timeout: 30000 });
  await frame();
  const after = decodePng(await canvas.screenshot());
  let differ = 0;
  for (let i = 0; i < before.rgb.length; i += 3)
    if (before.rgb[i] !== after.rgb[i] || before.rgb[i + 1] !== after.rgb[i + 1]) differ++;
  check(differ > 1000, `${name}: moving the slider changed ${differ} pixels`);
}

function testCap() {
  const html = file('capped.html');
  const r = spawnSync(bin, ['view', 'gen:gyroid:40', '-o', html, '--max-samples', '1000'],
                      { encoding: 'utf8' });
  check(r.status === 1, `cap: exit status ${r.status}`);
  check(/64000 samples are more than the page's cap of 1000; raise it with --max-samples/.test(r.stderr),
        `cap: message '${r.stderr.trim()}'`);
  check(!fs.existsSync(html), 'cap: a page was written');
  const m = spawnSync(bin, ['view', 'gen:gyroid:20', '-o', html, '-m', 'mt'], { encoding: 'utf8' });
  check(m.status === 2 && /mc33, mc or sn/.test(m.stderr), `-m mt: ${m.status} '${m.stderr.trim()}'`);
}

(async () => {
  fs.rmSync(tmp, { recursive: true, force: true });
  fs.mkdirSync(tmp, { recursive: true });
  testCap();
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  try {
    await testVolume(browser, ['gen:gyroid:48'], 'gyroid', [0, -0.9, 0.45, 1.2, -0.35]);
    // every second sample (--step 2, 91 x 109 x 91), so that the test's
    // meshes (up to 10 MB of PLY each) pass quickly through the page
    if (fs.existsSync(CH2))
      await testVolume(browser, [CH2, '--step', '2'], 'ch2', [50, 20, 80, 120, 160]);
    else
      console.log(`note: ${CH2} is missing (Debian's mricron-data): the MRI part is skipped`);
  } catch (e) {
    check(false, e.stack || String(e));
  } finally {
    await browser.close();
  }
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
})();
