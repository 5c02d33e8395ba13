// test_view.js - the page of `isosurf view` in headless Chromium (issue 10).
// Usage: node test_view.js PATH_TO_ISOSURF TMPDIR (run.sh checks the set-up).
//
// Each page is loaded from a file:// URL with every network request refused
// and counted; the test waits until the page says it drew a frame
// (data-frames on <body>) and fails on any console error, page exception or
// data-error (WebGL missing, context lost, shader or draw errors). The
// pictures are screenshots of the canvas, decoded by png.js, and the checks
// compare what is drawn (pixels unlike the background) with the framing the
// page promises: the projected bounding box fills the canvas less a 5%
// margin (as isosurf render), orthographic.
'use strict';
const fs = require('fs');
const path = require('path');
const { execFileSync } = require('child_process');
const { chromium } = require('playwright-core');
const { decodePng } = require('./png.js');
const { openPage } = require('./page.js');

const [bin, tmp] = process.argv.slice(2);
const CHROMIUM = process.env.ISOSURF_CHROMIUM || '/usr/bin/chromium';
const VIEWPORT = { width: 640, height: 480 };
const MARGIN = 0.05;
let passed = 0, failed = 0;

function check(ok, what) {
  if (ok) passed++;
  else { failed++; console.error('FAIL: ' + what); }
}
function isosurf(...args) { return execFileSync(bin, args, { encoding: 'utf8' }); }
function file(name) { return path.join(tmp, name); }

// A pixel is drawn when a channel differs from the background by more than
// this: the brightest plain shade (204, 209, 229) is 51 from white, and a
// silhouette pixel (dark, about 57) counts from about 10% coverage.
const DRAWN = 20;
function drawnMask(img) {
  const bg = img.rgb.slice(0, 3); // the top-left corner is background
  const mask = new Uint8Array(img.width * img.height);
  for (let i = 0; i < mask.length; i++) {
    const d = Math.max(Math.abs(img.rgb[3 * i] - bg[0]), Math.abs(img.rgb[3 * i + 1] - bg[1]),
                       Math.abs(img.rgb[3 * i + 2] - bg[2]));
    mask[i] = d > DRAWN ? 1 : 0;
  }
  return mask;
}
function stats(img, mask) {
  let n = 0, sx = 0, sy = 0;
  for (let y = 0; y < img.height; y++)
    for (let x = 0; x < img.width; x++)
      if (mask[y * img.width + x]) { n++; sx += x + 0.5; sy += y + 0.5; }
  return { area: n, cx: sx / n, cy: sy / n };
}
function differing(a, b) {
  let n = 0;
  for (let i = 0; i < a.rgb.length; i += 3)
    if (a.rgb[i] !== b.rgb[i] || a.rgb[i + 1] !== b.rgb[i + 1] || a.rgb[i + 2] !== b.rgb[i + 2]) n++;
  return n;
}

// Pixels per world unit of the first view, from the mesh's bounding box
// (isosurf check --json) and the view's right and up axes.
function fitScale(bbox, right, up, w, h) {
  let ex = 0, ey = 0;
  for (let corner = 0; corner < 8; corner++) {
    const d = [0, 1, 2].map(k => ((corner >> k) & 1 ? bbox.max[k] : bbox.min[k]) -
                                 0.5 * (bbox.min[k] + bbox.max[k]));
    ex = Math.max(ex, Math.abs(d[0] * right[0] + d[1] * right[1] + d[2] * right[2]));
    ey = Math.max(ey, Math.abs(d[0] * up[0] + d[1] * up[1] + d[2] * up[2]));
  }
  return Math.min((1 - 2 * MARGIN) * w / (2 * ex), (1 - 2 * MARGIN) * h / (2 * ey));
}
function bboxOf(mesh) { return JSON.parse(isosurf('check', mesh, '--json')).bbox; }

// Opens a page; returns {page, problems, requests, shot(), frames(), nextFrame()}.
async function open(browser, html) {
  const { page, problems, requests } =
    await openPage(browser, html, { viewport: VIEWPORT, ready: 'frames', timeout: 60000 });
  const frames = () => page.evaluate(() => Number(document.body.dataset.frames || 0));
  const canvas = page.locator('#view');
  return {
    page, problems, requests, frames,
    box: await canvas.boundingBox(),
    // Waits for a frame after `before` frames, then one more for it to be shown.
    async nextFrame(before) {
      await page.waitForFunction(n => Number(document.body.dataset.frames) > n, before,
                                 { timeout: 30000 });
      await page.evaluate(() => new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r))));
    },
    async shot() { return decodePng(await canvas.screenshot()); },
  };
}

function checkClean(v, what) {
  check(v.problems.length === 0, `${what}: ${v.problems.join('; ')}`);
  check(v.requests.length === 0, `${what}: the page asked for ${v.requests.join(', ')}`);
}

function checkSelfContained(html) {
  const text = fs.readFileSync(html, 'latin1');
  const refs = text.match(/https?:\/\/|\bsrc\s*=|<link\b|@import|url\(/gi);
  check(!refs, `${html}: external references ${refs}`);
}

// The sphere, default (iso) view: a disc of radius 0.75 * scale at the centre.
async function testSphere(browser) {
  const mesh = file('sphere.ply'), html = file('sphere.html');
  isosurf('extract', 'gen:sphere:64', '-o', mesh, '-q');
  isosurf('view', mesh, '-o', html, '-q');
  checkSelfContained(html);
  const v = await open(browser, html);
  checkClean(v, 'sphere');
  const img = await v.shot();
  check(img.width === Math.round(v.box.width) && img.height === Math.round(v.box.height),
        `sphere: screenshot ${img.width}x${img.height}, canvas ${v.box.width}x${v.box.height}`);
  const s3 = Math.sqrt(3), s2 = Math.sqrt(2), s6 = Math.sqrt(6);
  const scale = fitScale(bboxOf(mesh), [1 / s2, 1 / s2, 0], [-1 / s6, 1 / s6, 2 / s6],
                         img.width, img.height);
  const r = 0.75 * scale, mask = drawnMask(img), st = stats(img, mask);
  const want = Math.PI * r * r;
  check(Math.abs(st.area / want - 1) < 0.02,
        `sphere: drawn area ${st.area} px, the disc of radius ${r.toFixed(1)} has ${want.toFixed(0)}`);
  check(Math.hypot(st.cx - img.width / 2, st.cy - img.height / 2) < 1,
        `sphere: disc centre (${st.cx.toFixed(2)}, ${st.cy.toFixed(2)}), want the canvas centre`);
  // A disc: nothing drawn beyond r + 2 px, nothing missing within r - 2 px.
  let outside = 0, holes = 0;
  for (let y = 0; y < img.height; y++)
    for (let x = 0; x < img.width; x++) {
      const d = Math.hypot(x + 0.5 - img.width / 2, y + 0.5 - img.height / 2);
      if (d > r + 2 && mask[y * img.width + x]) outside++;
      if (d < r - 2 && !mask[y * img.width + x]) holes++;
    }
  check(outside === 0 && holes === 0,
        `sphere: ${outside} pixels drawn outside the disc, ${holes} missing inside`);
  console.log(`sphere: ${img.width}x${img.height}, disc radius ${r.toFixed(1)} px, area ` +
              `${st.area} / ${want.toFixed(0)}, centre ${st.cx.toFixed(2)}, ${st.cy.toFixed(2)}`);

  // The wheel zooms about the pointer: at the centre, the disc's radius
  // grows by exp(200 * 0.0015).
  let n = await v.frames();
  await v.page.mouse.move(v.box.x + img.width / 2, v.box.y + img.height / 2);
  await v.page.mouse.wheel(0, -200);
  await v.nextFrame(n);
  const zoomed = stats(img, drawnMask(await v.shot()));
  const grow = Math.exp(0.3);
  check(Math.abs(zoomed.area / (want * grow * grow) - 1) < 0.03,
        `sphere: zoomed area ${zoomed.area}, want ${(want * grow * grow).toFixed(0)}`);
  check(Math.hypot(zoomed.cx - img.width / 2, zoomed.cy - img.height / 2) < 1.5,
        `sphere: zoomed about the centre, the disc moved to ${zoomed.cx}, ${zoomed.cy}`);

  // Shift-drag pans: the disc follows the pointer by as many pixels.
  n = await v.frames();
  await v.page.keyboard.down('Shift');
  await v.page.mouse.down();
  await v.page.mouse.move(v.box.x + img.width / 2 + 60, v.box.y + img.height / 2 - 20,
                          { steps: 4 });
  await v.page.mouse.up();
  await v.page.keyboard.up('Shift');
  await v.nextFrame(n);
  const panned = stats(img, drawnMask(await v.shot()));
  check(Math.abs(panned.cx - zoomed.cx - 60) < 1.5 && Math.abs(panned.cy - zoomed.cy + 20) < 1.5,
        `sphere: panned by (60, -20), the disc moved by (${(panned.cx - zoomed.cx).toFixed(2)}, ` +
        `${(panned.cy - zoomed.cy).toFixed(2)})`);

  // Double-click resets zoom and pan: the first picture again.
  n = await v.frames();
  await v.page.mouse.dblclick(v.box.x + 20, v.box.y + 20);
  await v.nextFrame(n);
  check(differing(img, await v.shot()) === 0, 'sphere: double-click did not restore the first view');
  checkClean(v, 'sphere after the controls');
  await v.page.close();
}

// The torus from the top: a ring from 0.30 to 0.80 around a background hole.
async function testTorusTop(browser) {
  const mesh = file('torus.ply'), html = file('torus_top.html');
  isosurf('extract', 'gen:torus:64', '-o', mesh, '-q');
  isosurf('view', mesh, '-o', html, '--view', 'top', '-q');
  checkSelfContained(html);
  const v = await open(browser, html);
  checkClean(v, 'torus top');
  const img = await v.shot(), mask = drawnMask(img);
  const scale = fitScale(bboxOf(mesh), [1, 0, 0], [0, 1, 0], img.width, img.height);
  const cx = img.width / 2, cy = img.height / 2;
  const at = (x, y) => mask[Math.floor(y) * img.width + Math.floor(x)];
  check(!at(cx, cy), 'torus top: the centre pixel is drawn, want the hole');
  // Along 72 rays: background to 0.30 * scale, drawn to 0.80 * scale, then
  // background; each edge within 2 px.
  const inner = 0.30 * scale, outer = 0.80 * scale;
  let bad = 0;
  for (let i = 0; i < 72; i++) {
    const a = 2 * Math.PI * i / 72, ux = Math.cos(a), uy = Math.sin(a);
    for (let d = 0; d < outer + 10; d += 0.5) {
      const want = d > inner + 2 && d < outer - 2 ? 1 : d < inner - 2 || d > outer + 2 ? 0 : -1;
      if (want >= 0 && at(cx + d * ux, cy + d * uy) !== want) { bad++; break; }
    }
  }
  check(bad === 0, `torus top: ${bad} of 72 rays do not cross hole, ring, outside at ` +
                   `${inner.toFixed(1)} and ${outer.toFixed(1)} px`);
  await v.page.close();
}

// The torus in the iso view: a drag turns it (the picture changes), R
// brings the first view back exactly.
async function testDragReset(browser) {
  const html = file('torus.html');
  isosurf('view', file('torus.ply'), '-o', html, '--color', 'normal', '-q');
  const v = await open(browser, html);
  checkClean(v, 'torus iso');
  const first = await v.shot();
  let n = await v.frames();
  await v.page.mouse.move(v.box.x + 300, v.box.y + 200);
  await v.page.mouse.down();
  await v.page.mouse.move(v.box.x + 380, v.box.y + 240, { steps: 5 });
  await v.page.mouse.up();
  await v.nextFrame(n);
  const turned = await v.shot();
  const changed = differing(first, turned);
  check(changed > 0.02 * first.width * first.height,
        `torus iso: a drag changed only ${changed} pixels`);
  n = await v.frames();
  await v.page.keyboard.press('r');
  await v.nextFrame(n);
  check(differing(first, await v.shot()) === 0, 'torus iso: R did not restore the first view');
  checkClean(v, 'torus iso after the controls');
  await v.page.close();
}

// A flat 300 x 300 grid (90000 vertices, no normals: the page computes
// them) seen from the top: the whole square is drawn, including the rows
// whose indices pass 65535 (16-bit indices would wrap onto the first rows).
async function testWideIndices(browser) {
  const N = 300, mesh = file('grid.ply'), html = file('grid.html');
  const nv = N * N, nt = 2 * (N - 1) * (N - 1);
  const header = `ply\nformat binary_little_endian 1.0\nelement vertex ${nv}\n` +
                 'property float x\nproperty float y\nproperty float z\n' +
                 `element face ${nt}\nproperty list uchar uint vertex_indices\nend_header\n`;
  const data = Buffer.alloc(header.length + 12 * nv + 13 * nt);
  let o = data.write(header, 'latin1');
  for (let j = 0; j < N; j++)
    for (let i = 0; i < N; i++) {
      o = data.writeFloatLE(i / (N - 1), o);
      o = data.writeFloatLE(j / (N - 1), o);
      o = data.writeFloatLE(0, o);
    }
  for (let j = 0; j + 1 < N; j++)
    for (let i = 0; i + 1 < N; i++) {
      const a = j * N + i, b = a + 1, c = a + N, d = c + 1;
      for (const [p, q, r] of [[a, b, d], [a, d, c]]) {
        o = data.writeUInt8(3, o);
        o = data.writeUInt32LE(p, o);
        o = data.writeUInt32LE(q, o);
        o = data.writeUInt32LE(r, o);
      }
    }
  fs.writeFileSync(mesh, data);
  isosurf('view', mesh, '-o', html, '--view', 'top', '--color', 'normal', '-q');
  checkSelfContained(html);
  const v = await open(browser, html);
  checkClean(v, 'grid');
  const info = await v.page.evaluate(() => document.getElementById('info').textContent);
  check(info.includes('90000 vertices') && info.includes(`${nt} triangles`), `grid: info '${info}'`);
  const img = await v.shot(), mask = drawnMask(img);
  const half = (1 - 2 * MARGIN) * Math.min(img.width, img.height) / 2;
  let outside = 0, missing = 0, topMissing = 0;
  for (let y = 0; y < img.height; y++)
    for (let x = 0; x < img.width; x++) {
      const dx = Math.abs(x + 0.5 - img.width / 2), dy = Math.abs(y + 0.5 - img.height / 2);
      const m = mask[y * img.width + x];
      if (Math.max(dx, dy) > half + 1.5 && m) outside++;
      if (Math.max(dx, dy) < half - 1.5 && !m) {
        missing++;
        if (y < img.height / 2 - 0.5 * half) topMissing++; // grid rows j > 224
      }
    }
  check(outside === 0 && missing === 0,
        `grid: ${outside} pixels drawn outside the square of side ${(2 * half).toFixed(1)}, ` +
        `${missing} missing inside (${topMissing} in the top quarter)`);
  await v.page.close();
}

// Two boxes of labels 1 and 2 side by side along x, front view, coloured by
// label: the left and the right half of the drawn pixels have different
// colours, each that of its label (isosurf_label_color, shaded: the same
// channel order); plain, both halves are alike.
async function testLabelColors(browser) {
  const nx = 24, ny = 12, nz = 12, v = Buffer.alloc(nx * ny * nz);
  for (let k = 2; k < nz - 2; k++)
    for (let j = 2; j < ny - 2; j++)
      for (let i = 2; i < nx - 2; i++) v[i + nx * (j + ny * k)] = i < nx / 2 ? 1 : 2;
  const raw = file('boxes.raw'), mesh = file('boxes.ply');
  fs.writeFileSync(raw, v);
  isosurf('extract', raw, '--dims', `${nx},${ny},${nz}`, '--type', 'u8', '--labels', '-o', mesh,
          '-q');
  const halves = async (color) => {
    const html = file(`boxes_${color}.html`);
    isosurf('view', mesh, '-o', html, '--view', 'front', '--color', color, '-q');
    const p = await open(browser, html);
    checkClean(p, `boxes ${color}`);
    const img = await p.shot(), mask = drawnMask(img);
    const sum = [[0, 0, 0, 0], [0, 0, 0, 0]];
    for (let y = 0; y < img.height; y++)
      for (let x = 0; x < img.width; x++) {
        if (!mask[y * img.width + x] || Math.abs(x - img.width / 2) < 8) continue;
        const h = sum[x < img.width / 2 ? 0 : 1], i = 3 * (y * img.width + x);
        h[0] += img.rgb[i]; h[1] += img.rgb[i + 1]; h[2] += img.rgb[i + 2]; h[3]++;
      }
    await p.page.close();
    return sum.map(h => [h[0] / h[3], h[1] / h[3], h[2] / h[3]]);
  };
  const lab = await halves('label'), plain = await halves('plain');
  const apart = (a, b) => Math.max(...[0, 1, 2].map(c => Math.abs(a[c] - b[c])));
  check(apart(lab[0], lab[1]) > 40,
        `boxes by label: both halves ${lab[0].map(Math.round)} / ${lab[1].map(Math.round)}`);
  check(apart(plain[0], plain[1]) < 10,
        `boxes plain: halves differ ${plain[0].map(Math.round)} / ${plain[1].map(Math.round)}`);
}

(async () => {
  fs.rmSync(tmp, { recursive: true, force: true });
  fs.mkdirSync(tmp, { recursive: true });
  // SwiftShader: a software GL, the same on every machine; --no-sandbox
  // because CI runs as root.
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
  });
  try {
    for (const t of [testSphere, testTorusTop, testDragReset, testWideIndices, testLabelColors]) {
      try {
        await t(browser);
      } catch (e) {
        check(false, `${t.name}: ${e.stack || e}`);
      }
    }
  } finally {
    await browser.close();
  }
  console.log(`${passed} passed, ${failed} failed`);
  process.exit(failed ? 1 : 0);
})();
