// volume_view.js - the page of `isosurf view VOLUME` (issue 30), embedded
// after viewer.js and the WebAssembly extractor (wasm/isosurf_wasm.c, as
// the global IsosurfWasm) by src/view/volume_view.c.
//
// At load: the samples (base64 of their zlib compression) are inflated by
// the browser's DecompressionStream, copied into the module's memory and
// handed to iso_volume, which indexes them once (isosurf_extractor); then
// every level the slider, the text field or a mark asks for is one
// iso_extract on this thread, and its mesh (world coordinates, as the CLI
// writes it) replaces the viewer's (window.isosurfViewer). Slider moves are
// folded to one extraction per animation frame, the latest level winning.
//
// Scripting hook (tests, automation): window.isosurfView.ready (true once
// loaded), .setLevel(x) -> Promise of {level, vertices, triangles, ms},
// .setMethod(name) -> the same at the current level, .meshBytes('ply' |
// 'glb') -> Promise of a Uint8Array, the bytes the download buttons give.
// <body data-ready="1"> once loaded; data-error and console.error on failure.
(function () {
  'use strict';
  var METHODS = { mc: 1, mc33: 2, sn: 3 }; // isosurf_method
  var SLIDER_STEPS = 1000;
  var body = document.body, infoLine = document.getElementById('info');
  var info = JSON.parse(document.getElementById('isosurf-volume-info').textContent);
  var slider = document.getElementById('level'), field = document.getElementById('level-value');
  var methodSelect = document.getElementById('method'), counts = document.getElementById('counts');
  var histogram = document.getElementById('histogram');
  var lo = info.range[0], hi = info.range[1];
  var M = null, viewer = null, method = METHODS[info.method] ? info.method : 'mc33';
  var current = null; // the last extraction's {level, vertices, triangles, ms}
  var failed = null;

  var hook = window.isosurfView = {
    ready: false,
    setLevel: function (x) { return loaded.then(function () { return extract(Number(x)); }); },
    setMethod: function (name) {
      return loaded.then(function () {
        if (!METHODS[name]) throw new Error('unknown method ' + name + ' (mc33, mc or sn)');
        method = name;
        methodSelect.value = name;
        return extract(current ? current.level : info.level);
      });
    },
    meshBytes: function (format) { return loaded.then(function () { return meshBytes(format); }); }
  };

  function fail(message) {
    failed = message;
    body.dataset.error = message;
    infoLine.textContent = 'isosurf view: ' + message;
    console.error('isosurf view: ' + message);
  }

  // ---- loading ---------------------------------------------------------------
  function base64Bytes(id) {
    var bin = atob(document.getElementById(id).textContent.trim());
    var bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return bytes;
  }
  function inflate(bytes) {
    if (typeof DecompressionStream === 'undefined')
      return Promise.reject(new Error('this browser has no DecompressionStream to inflate the ' +
                                      'samples'));
    var stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate'));
    return new Response(stream).arrayBuffer();
  }
  function message() { return M.UTF8ToString(M._iso_error()); }
  function cString(text) { // a NUL-terminated ASCII string in the module's memory
    var p = M._malloc(text.length + 1);
    for (var i = 0; i < text.length; i++) M.HEAPU8[p + i] = text.charCodeAt(i);
    M.HEAPU8[p + text.length] = 0;
    return p;
  }

  var loaded = (async function () {
    if (typeof IsosurfWasm !== 'function') throw new Error('the WebAssembly extractor is missing');
    var samples = await inflate(base64Bytes('isosurf-volume'));
    M = await IsosurfWasm();
    var p = M._malloc(samples.byteLength), g = M._malloc(8 * info.geometry.length);
    if (!p || !g) throw new Error('cannot allocate ' + samples.byteLength + ' bytes for the samples');
    M.HEAPU8.set(new Uint8Array(samples), p);
    M.HEAPF64.set(info.geometry, g >> 3);
    var st = M._iso_volume(p, info.dtype, info.dims[0], info.dims[1], info.dims[2], g);
    M._free(g);
    if (st !== 0) throw new Error(message());
    viewer = window.isosurfViewer(document.getElementById('view'), infoLine, info);
    if (!viewer) throw new Error(body.dataset.error || 'no viewer');
    viewer.setBounds(info.bounds[0], info.bounds[1]);
    methodSelect.value = method;
    drawHistogram();
    extract(info.level);
  })();
  loaded.then(function () {
    hook.ready = true;
    body.dataset.ready = '1';
  }, function (e) { fail(e.message); });

  // ---- extraction ------------------------------------------------------------
  function extract(level) {
    if (failed) throw new Error(failed);
    if (!isFinite(level)) throw new Error('level ' + level + ' is not a number');
    var t0 = performance.now();
    var st = M._iso_extract(level, METHODS[method]);
    var ms = performance.now() - t0;
    if (st !== 0) throw new Error(message());
    var nv = M._iso_vertex_count(), nt = M._iso_triangle_count();
    // Views of the module's memory (taken after the extraction, which may
    // have grown it); the viewer copies them to the GPU at once.
    var pos = new Float32Array(M.HEAPF32.buffer, M._iso_positions(), 3 * nv);
    var nrm = M._iso_normals() ? new Float32Array(M.HEAPF32.buffer, M._iso_normals(), 3 * nv) : null;
    var idx = new Uint32Array(M.HEAPU32.buffer, M._iso_indices(), 3 * nt);
    viewer.setMesh(pos, nrm, idx);
    current = { level: level, vertices: nv, triangles: nt, ms: ms };
    showLevel(level);
    counts.textContent = nv + ' vertices, ' + nt + ' triangles, ' + ms.toFixed(1) + ' ms';
    infoLine.textContent = info.name + ' (' + info.dims.join(' x ') + ' ' + info.dtype_name +
      '): ' + method + ' at ' + format(level) + '  ';
    var help = document.createElement('span');
    help.className = 'help';
    help.textContent = 'drag: orbit \u00b7 wheel: zoom \u00b7 right- or shift-drag: pan \u00b7 ' +
                       'double-click or R: reset';
    infoLine.appendChild(help);
    return { level: level, vertices: nv, triangles: nt, ms: ms };
  }

  function meshBytes(format) {
    if (format !== 'ply' && format !== 'glb') throw new Error('meshBytes: ply or glb, not ' + format);
    var path = '/mesh.' + format, p = cString(path);
    var st = M._iso_write(p);
    M._free(p);
    if (st !== 0) throw new Error(message());
    var bytes = M.FS.readFile(path);
    M.FS.unlink(path);
    return bytes;
  }

  // ---- controls --------------------------------------------------------------
  function format(x) { return Number(x.toPrecision(6)).toString(); }
  function toSlider(level) {
    return hi > lo ? Math.round((level - lo) / (hi - lo) * SLIDER_STEPS) : 0;
  }
  function fromSlider(v) { return lo + (hi - lo) * v / SLIDER_STEPS; }
  function showLevel(level) {
    slider.value = String(toSlider(level));
    if (document.activeElement !== field) field.value = format(level);
  }
  slider.max = String(SLIDER_STEPS);

  var wanted = null; // the level of the next animation frame's extraction
  function want(level) {
    if (wanted === null)
      requestAnimationFrame(function () {
        var level = wanted;
        wanted = null;
        try { extract(level); } catch (e) { fail(e.message); }
      });
    wanted = level;
  }
  slider.addEventListener('input', function () {
    if (hook.ready) want(fromSlider(Number(slider.value)));
  });
  field.addEventListener('keydown', function (e) {
    if (e.key !== 'Enter' || !hook.ready) return;
    var x = Number(field.value);
    if (isFinite(x) && field.value.trim() !== '') want(x);
  });
  methodSelect.addEventListener('change', function () {
    if (!hook.ready) return;
    method = methodSelect.value;
    want(current ? current.level : info.level);
  });
  function download(kind) {
    var bytes = meshBytes(kind);
    var a = document.createElement('a');
    a.href = URL.createObjectURL(new Blob([bytes], { type: 'application/octet-stream' }));
    a.download = info.name.replace(/\.[^.]*$/, '') + '-' + format(current.level) + '.' + kind;
    document.body.appendChild(a);
    a.click();
    setTimeout(function () { URL.revokeObjectURL(a.href); a.remove(); }, 0);
  }
  document.getElementById('download-ply').addEventListener('click', function () {
    if (hook.ready) download('ply');
  });
  document.getElementById('download-glb').addEventListener('click', function () {
    if (hook.ready) download('glb');
  });

  // The histogram (log counts) over the slider's range, the marks on it.
  function drawHistogram() {
    var dpr = window.devicePixelRatio || 1;
    var w = histogram.width = Math.max(1, Math.round(histogram.clientWidth * dpr));
    var h = histogram.height = Math.max(1, Math.round(histogram.clientHeight * dpr));
    var c = histogram.getContext('2d');
    c.clearRect(0, 0, w, h);
    var x = function (level) { return hi > lo ? (level - lo) / (hi - lo) * w : 0; };
    var hist = info.histogram;
    if (hist) {
      var n = hist.counts.length, top = 0;
      for (var b = 0; b < n; b++) top = Math.max(top, Math.log1p(hist.counts[b]));
      c.fillStyle = '#9aa4b8';
      var bw = (hist.range[1] - hist.range[0]) / n;
      for (b = 0; b < n; b++) {
        var bh = top > 0 ? Math.log1p(hist.counts[b]) / top * (h - 10 * dpr) : 0;
        var x0 = x(hist.range[0] + b * bw), x1 = x(hist.range[0] + (b + 1) * bw);
        c.fillRect(x0, h - bh, Math.max(1, x1 - x0), bh);
      }
    }
    c.font = Math.round(9 * dpr) + 'px sans-serif';
    info.marks.forEach(function (m, i) {
      var mx = x(m.level);
      c.fillStyle = c.strokeStyle = i % 2 ? '#c0392b' : '#1f6fb2';
      c.fillRect(mx - dpr / 2, 0, dpr, h);
      c.fillText(m.name, Math.min(mx + 2 * dpr, w - c.measureText(m.name).width), 9 * dpr);
    });
  }
  histogram.addEventListener('click', function (e) {
    if (!hook.ready || !info.marks.length) return;
    var rect = histogram.getBoundingClientRect(), best = null;
    var at = lo + (hi - lo) * (e.clientX - rect.left) / Math.max(1, rect.width);
    info.marks.forEach(function (m) {
      if (best === null || Math.abs(m.level - at) < Math.abs(best.level - at)) best = m;
    });
    want(best.level);
  });
  window.addEventListener('resize', function () { if (hook.ready) drawHistogram(); });
})();
