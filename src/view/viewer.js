// viewer.js - the browser viewer of `isosurf view` (issue 10), embedded in
// every page it writes (src/view/viewer.html). Plain WebGL (2, else 1 with
// OES_element_index_uint for meshes past 65536 vertices), no libraries.
//
// The camera is the one of isosurf_render (src/render/render.c): an
// orthographic view along the chosen direction, framed so the projected
// bounding box fills the canvas less a 5% margin, shaded with a headlight
// (Lambert, two-sided) plus ambient light. `rot` maps a world offset from
// the box's centre to view axes (x right, y up, z towards the eye); a drag
// turns it, `zoom` multiplies the framing scale, `pan` shifts the view in
// world units.
//
// The page reports to tests through data attributes on <body>: data-frames
// counts the frames drawn, data-error holds the message of a failure (also
// shown in the info line and sent to console.error).
(function () {
  'use strict';
  var AMBIENT = 0.25, MARGIN = 0.05, PLAIN = [0.80, 0.82, 0.90];
  var VIEWS = { // dir (eye into the scene) and up, as in render.c
    iso: [[-1, 1, -1], [0, 0, 1]], front: [[0, 1, 0], [0, 0, 1]],
    side: [[-1, 0, 0], [0, 0, 1]], top: [[0, 0, -1], [0, 1, 0]]
  };
  var body = document.body;
  var frames = 0;

  function fail(infoLine, message) {
    body.dataset.error = message;
    if (infoLine) infoLine.textContent = 'isosurf view: ' + message;
    console.error('isosurf view: ' + message);
  }

  // Area-weighted vertex normals (the cross products summed, then scaled).
  function computeNormals(pos, idx) {
    var nrm = new Float32Array(pos.length);
    for (var t = 0; t < idx.length; t += 3) {
      var a = 3 * idx[t], b = 3 * idx[t + 1], c = 3 * idx[t + 2];
      var ux = pos[b] - pos[a], uy = pos[b + 1] - pos[a + 1], uz = pos[b + 2] - pos[a + 2];
      var vx = pos[c] - pos[a], vy = pos[c + 1] - pos[a + 1], vz = pos[c + 2] - pos[a + 2];
      var nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
      for (var k = 0; k < 3; k++) {
        var v = 3 * idx[t + k];
        nrm[v] += nx; nrm[v + 1] += ny; nrm[v + 2] += nz;
      }
    }
    for (var i = 0; i < nrm.length; i += 3) {
      var len = Math.hypot(nrm[i], nrm[i + 1], nrm[i + 2]);
      if (len > 0) { nrm[i] /= len; nrm[i + 1] /= len; nrm[i + 2] /= len; }
    }
    return nrm;
  }

  function normalise(v) {
    var len = Math.hypot(v[0], v[1], v[2]);
    return [v[0] / len, v[1] / len, v[2] / len];
  }
  function cross(u, v) {
    return [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
  }
  function dot(u, v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; }

  // Rows: the view's right, up and back (towards the eye) in world axes.
  function viewRotation(name) {
    var dir = normalise(VIEWS[name][0]);
    var right = normalise(cross(dir, VIEWS[name][1]));
    var up = normalise(cross(right, dir));
    return [right, up, [-dir[0], -dir[1], -dir[2]]];
  }

  // Rotation by `angle` about the unit axis `k` (Rodrigues), as rows.
  function axisRotation(k, angle) {
    var c = Math.cos(angle), s = Math.sin(angle), t = 1 - c;
    return [[t * k[0] * k[0] + c, t * k[0] * k[1] - s * k[2], t * k[0] * k[2] + s * k[1]],
            [t * k[0] * k[1] + s * k[2], t * k[1] * k[1] + c, t * k[1] * k[2] - s * k[0]],
            [t * k[0] * k[2] - s * k[1], t * k[1] * k[2] + s * k[0], t * k[2] * k[2] + c]];
  }
  function multiply(m, n) { // m * n, 3x3 as rows
    return [0, 1, 2].map(function (i) {
      return [0, 1, 2].map(function (j) {
        return m[i][0] * n[0][j] + m[i][1] * n[1][j] + m[i][2] * n[2][j];
      });
    });
  }

  var VERTEX_SHADER = [
    'attribute vec3 position;',
    'attribute vec3 normal;',
    'attribute vec3 color;', // per vertex of a triangle, colouring by label
    'uniform mat3 rot;',
    'uniform vec3 centre;',
    'uniform vec2 pan;',
    'uniform vec2 scale;', // world units to clip space
    'uniform float depth;', // 1 / the box's half diagonal
    'varying vec3 viewNormal;',
    'varying vec3 worldNormal;',
    'varying vec3 labelColor;',
    'void main() {',
    '  vec3 v = rot * (position - centre);',
    '  labelColor = color;',
    '  gl_Position = vec4((v.xy + pan) * scale, -v.z * depth, 1.0);',
    '  viewNormal = rot * normal;',
    '  worldNormal = normal;',
    '}'].join('\n');
  var FRAGMENT_SHADER = [
    'precision mediump float;',
    'uniform float ambient;',
    'uniform bool byNormal;',
    'uniform bool byLabel;',
    'uniform vec3 plain;',
    'varying vec3 labelColor;',
    'varying vec3 viewNormal;',
    'varying vec3 worldNormal;',
    'vec3 unit(vec3 n) {',
    '  float len = length(n);',
    '  return len > 1e-12 ? n / len : vec3(0.0, 0.0, 1.0);',
    '}',
    'void main() {',
    '  float lambert = abs(unit(viewNormal).z);', // the headlight looks along -z
    '  float shade = ambient + (1.0 - ambient) * lambert;',
    '  vec3 base = byLabel ? labelColor : byNormal ? 0.5 + 0.5 * unit(worldNormal) : plain;',
    '  gl_FragColor = vec4(shade * base, 1.0);',
    '}'].join('\n');

  // One viewer on `canvas`; options: view (iso, front, side, top), color
  // (plain, normal, label). Returns null after fail() where WebGL is missing.
  function createViewer(canvas, infoLine, options) {
    var startView = VIEWS[options.view] ? options.view : 'iso';
    var byNormal = options.color === 'normal', byLabel = options.color === 'label';
    var lo = [0, 0, 0], hi = [0, 0, 0], centre = [0, 0, 0], radius = 1, fixedBounds = false;
    var rot = viewRotation(startView), zoom = 1, pan = [0, 0];
    var indexCount = 0, indexType;

    function setBox(l, h) {
      lo = l;
      hi = h;
      centre = [0, 1, 2].map(function (k) { return 0.5 * (lo[k] + hi[k]); });
      radius = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2 || 1;
    }
    function boxOf(positions) {
      var l = [Infinity, Infinity, Infinity], h = [-Infinity, -Infinity, -Infinity];
      for (var p = 0; p < positions.length; p += 3)
        for (var a = 0; a < 3; a++) {
          l[a] = Math.min(l[a], positions[p + a]);
          h[a] = Math.max(h[a], positions[p + a]);
        }
      return positions.length === 0 ? [[0, 0, 0], [0, 0, 0]] : [l, h];
    }

    function reset() {
      rot = viewRotation(startView);
      zoom = 1;
      pan = [0, 0];
      redraw();
    }

    // Pixels per world unit that frame the box in the first view.
    function fitScale(w, h) {
      var r0 = viewRotation(startView), ex = 0, ey = 0;
      for (var corner = 0; corner < 8; corner++) {
        var d = [0, 1, 2].map(function (k) {
          return ((corner >> k) & 1 ? hi[k] : lo[k]) - centre[k];
        });
        ex = Math.max(ex, Math.abs(dot(d, r0[0])));
        ey = Math.max(ey, Math.abs(dot(d, r0[1])));
      }
      var sx = ex > 0 ? (1 - 2 * MARGIN) * w / (2 * ex) : Infinity;
      var sy = ey > 0 ? (1 - 2 * MARGIN) * h / (2 * ey) : Infinity;
      var s = Math.min(sx, sy);
      return isFinite(s) ? s : 1;
    }

    // ---- WebGL --------------------------------------------------------------
    var attributes = { antialias: true, depth: true, preserveDrawingBuffer: !!options.preserve };
    var gl = canvas.getContext('webgl2', attributes);
    var wideIndices = !!gl;
    if (!gl) {
      gl = canvas.getContext('webgl', attributes) ||
           canvas.getContext('experimental-webgl', attributes);
      wideIndices = !!(gl && gl.getExtension('OES_element_index_uint'));
    }
    if (!gl) {
      fail(infoLine, 'WebGL is not available in this browser');
      return null;
    }
    canvas.addEventListener('webglcontextlost', function (e) {
      e.preventDefault();
      fail(infoLine, 'the WebGL context was lost');
    });

    function compile(type, source) {
      var shader = gl.createShader(type);
      gl.shaderSource(shader, source);
      gl.compileShader(shader);
      if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS) && !gl.isContextLost())
        throw new Error('shader: ' + gl.getShaderInfoLog(shader));
      return shader;
    }
    var program = gl.createProgram();
    try {
      gl.attachShader(program, compile(gl.VERTEX_SHADER, VERTEX_SHADER));
      gl.attachShader(program, compile(gl.FRAGMENT_SHADER, FRAGMENT_SHADER));
      gl.bindAttribLocation(program, 0, 'position');
      gl.bindAttribLocation(program, 1, 'normal');
      gl.bindAttribLocation(program, 2, 'color');
      gl.linkProgram(program);
      if (!gl.getProgramParameter(program, gl.LINK_STATUS) && !gl.isContextLost())
        throw new Error('program: ' + gl.getProgramInfoLog(program));
    } catch (e) {
      fail(infoLine, e.message);
      return null;
    }
    var uniform = {};
    ['rot', 'centre', 'pan', 'scale', 'depth', 'ambient', 'byNormal', 'byLabel', 'plain'].forEach(
      function (name) { uniform[name] = gl.getUniformLocation(program, name); });

    var buffers = [gl.createBuffer(), gl.createBuffer(), gl.createBuffer(), gl.createBuffer()];
    function upload(target, buffer, data, slot) {
      gl.bindBuffer(target, buffer);
      gl.bufferData(target, data, gl.STATIC_DRAW);
      if (slot !== undefined) {
        gl.enableVertexAttribArray(slot);
        gl.vertexAttribPointer(slot, 3, gl.FLOAT, false, 0, 0);
      }
    }

    // Uploads a mesh (the GPU keeps it; the arrays may be reused after).
    // Returns false after fail() where this WebGL cannot draw it.
    // `colors` (colouring by label): one word per triangle, r | g << 8 | b << 16;
    // the triangles then get vertices of their own, so each is one colour.
    function setMesh(positions, normals, indices, colors) {
      if (byLabel && colors) {
        var n = normals || computeNormals(positions, indices), nt = indices.length / 3;
        var p3 = new Float32Array(9 * nt), n3 = new Float32Array(9 * nt);
        var c3 = new Float32Array(9 * nt), i3 = new Uint32Array(3 * nt);
        for (var t = 0; t < nt; t++) {
          var w = colors[t], rgb = [(w & 255) / 255, ((w >>> 8) & 255) / 255,
                                    ((w >>> 16) & 255) / 255];
          for (var c = 0; c < 3; c++) {
            var v = indices[3 * t + c], o = 9 * t + 3 * c;
            for (var a = 0; a < 3; a++) {
              p3[o + a] = positions[3 * v + a];
              n3[o + a] = n[3 * v + a];
              c3[o + a] = rgb[a];
            }
            i3[3 * t + c] = 3 * t + c;
          }
        }
        positions = p3;
        normals = n3;
        indices = i3;
        upload(gl.ARRAY_BUFFER, buffers[3], c3, 2);
      }
      if (positions.length / 3 > 65536 && !wideIndices) {
        fail(infoLine, 'this mesh has ' + positions.length / 3 + ' vertices; drawing more ' +
             'than 65536 needs WebGL 2 or OES_element_index_uint, which this browser lacks');
        return false;
      }
      if (!fixedBounds) {
        var box = boxOf(positions);
        setBox(box[0], box[1]);
      }
      upload(gl.ARRAY_BUFFER, buffers[0], positions, 0);
      upload(gl.ARRAY_BUFFER, buffers[1], normals || computeNormals(positions, indices), 1);
      indexType = gl.UNSIGNED_INT;
      if (!wideIndices) { // WebGL 1 without the extension: at most 65536 vertices
        indices = new Uint16Array(indices);
        indexType = gl.UNSIGNED_SHORT;
      }
      upload(gl.ELEMENT_ARRAY_BUFFER, buffers[2], indices);
      indexCount = indices.length;
      redraw();
      return true;
    }

    // ---- drawing ------------------------------------------------------------
    var pending = false;
    function redraw() {
      if (!pending) {
        pending = true;
        requestAnimationFrame(draw);
      }
    }

    // The canvas size in device pixels, following the layout.
    function fitCanvas() {
      var dpr = window.devicePixelRatio || 1;
      var w = Math.max(1, Math.round(canvas.clientWidth * dpr));
      var h = Math.max(1, Math.round(canvas.clientHeight * dpr));
      if (canvas.width !== w || canvas.height !== h) {
        canvas.width = w;
        canvas.height = h;
      }
    }

    function currentScale() { return fitScale(canvas.width, canvas.height) * zoom; }

    function draw() {
      pending = false;
      if (gl.isContextLost()) return;
      fitCanvas();
      var w = canvas.width, h = canvas.height, s = currentScale();
      gl.viewport(0, 0, w, h);
      gl.clearColor(1, 1, 1, 1);
      gl.clearDepth(1);
      gl.enable(gl.DEPTH_TEST);
      gl.depthFunc(gl.LESS);
      gl.disable(gl.CULL_FACE); // two-sided
      gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
      gl.useProgram(program);
      // GLSL matrices are column-major: the columns of `rot` as uploaded are
      // the rows of the world-to-view rotation transposed, i.e. pass rot^T.
      var m = new Float32Array(9);
      for (var i = 0; i < 3; i++)
        for (var j = 0; j < 3; j++) m[3 * j + i] = rot[i][j];
      gl.uniformMatrix3fv(uniform.rot, false, m);
      gl.uniform3fv(uniform.centre, centre);
      gl.uniform2f(uniform.pan, pan[0], pan[1]);
      gl.uniform2f(uniform.scale, 2 * s / w, 2 * s / h);
      gl.uniform1f(uniform.depth, 1 / (radius * 1.01));
      gl.uniform1f(uniform.ambient, AMBIENT);
      gl.uniform1i(uniform.byNormal, byNormal ? 1 : 0);
      gl.uniform1i(uniform.byLabel, byLabel ? 1 : 0);
      gl.uniform3fv(uniform.plain, PLAIN);
      if (indexCount) gl.drawElements(gl.TRIANGLES, indexCount, indexType, 0);
      var error = gl.getError();
      if (error !== gl.NO_ERROR && !gl.isContextLost()) {
        fail(infoLine, 'WebGL error 0x' + error.toString(16) + ' while drawing');
        return;
      }
      body.dataset.frames = String(++frames);
    }

    // ---- controls ------------------------------------------------------------
    var drag = null; // {x, y, pan}
    canvas.addEventListener('pointerdown', function (e) {
      drag = { x: e.clientX, y: e.clientY, pan: e.button === 2 || e.button === 1 || e.shiftKey };
      canvas.setPointerCapture(e.pointerId);
      canvas.style.cursor = 'grabbing';
    });
    canvas.addEventListener('pointermove', function (e) {
      if (!drag) return;
      var dpr = window.devicePixelRatio || 1;
      var dx = (e.clientX - drag.x) * dpr, dy = (e.clientY - drag.y) * dpr;
      drag.x = e.clientX;
      drag.y = e.clientY;
      if (dx === 0 && dy === 0) return;
      if (drag.pan) {
        var s = currentScale();
        pan[0] += dx / s;
        pan[1] -= dy / s;
      } else {
        // Turn about the screen axis perpendicular to the drag: the near
        // side of the surface follows the pointer. 180 degrees per canvas
        // height.
        var len = Math.hypot(dx, dy);
        var angle = Math.PI * len / Math.max(1, canvas.height);
        rot = multiply(axisRotation([dy / len, dx / len, 0], angle), rot);
      }
      redraw();
    });
    function endDrag() {
      drag = null;
      canvas.style.cursor = '';
    }
    canvas.addEventListener('pointerup', endDrag);
    canvas.addEventListener('pointercancel', endDrag);
    canvas.addEventListener('contextmenu', function (e) { e.preventDefault(); });
    canvas.addEventListener('wheel', function (e) {
      e.preventDefault();
      var unit = e.deltaMode === 1 ? 16 : e.deltaMode === 2 ? 400 : 1; // lines, pages
      var factor = Math.exp(-e.deltaY * unit * 0.0015);
      // Zoom about the pointer: the world point under it stays under it.
      var rect = canvas.getBoundingClientRect(), dpr = window.devicePixelRatio || 1;
      var px = (e.clientX - rect.left) * dpr - canvas.width / 2;
      var py = canvas.height / 2 - (e.clientY - rect.top) * dpr;
      var s0 = currentScale();
      zoom = Math.min(1e4, Math.max(1e-3, zoom * factor));
      var s1 = currentScale();
      pan[0] += px / s1 - px / s0;
      pan[1] += py / s1 - py / s0;
      redraw();
    }, { passive: false });
    canvas.addEventListener('dblclick', reset);
    window.addEventListener('keydown', function (e) {
      if (e.target && (e.target.tagName === 'INPUT' || e.target.tagName === 'SELECT')) return;
      if ((e.key === 'r' || e.key === 'R') && !e.ctrlKey && !e.metaKey && !e.altKey) reset();
    });
    window.addEventListener('resize', redraw);

    return {
      setMesh: setMesh,
      setBounds: function (l, h) { fixedBounds = true; setBox(l, h); redraw(); },
      reset: reset,
      fail: function (message) { fail(infoLine, message); }
    };
  }
  window.isosurfViewer = createViewer;

  // ---- the page of a mesh: its embedded arrays ------------------------------
  var meshInfo = document.getElementById('isosurf-mesh');
  if (!meshInfo) return; // the page of a volume: volume_view.js drives a viewer
  var infoLine = document.getElementById('info');
  var littleEndian = new Uint8Array(new Uint32Array([1]).buffer)[0] === 1;

  // base64 of little-endian 32-bit words into a Float32Array or Uint32Array.
  function decode(id, Type) {
    var text = document.getElementById(id).textContent.trim();
    if (!text) return null;
    var bin = atob(text), n = bin.length, bytes = new Uint8Array(n);
    for (var i = 0; i < n; i++) bytes[i] = bin.charCodeAt(i);
    if (!littleEndian)
      for (var j = 0; j + 3 < n; j += 4) {
        var b0 = bytes[j], b1 = bytes[j + 1];
        bytes[j] = bytes[j + 3]; bytes[j + 1] = bytes[j + 2];
        bytes[j + 2] = b1; bytes[j + 3] = b0;
      }
    return new Type(bytes.buffer, 0, n >> 2);
  }

  var mesh = JSON.parse(meshInfo.textContent);
  var positions = decode('isosurf-positions', Float32Array) || new Float32Array(0);
  var indices = decode('isosurf-indices', Uint32Array) || new Uint32Array(0);
  var normals = decode('isosurf-normals', Float32Array);
  var colorsTag = document.getElementById('isosurf-colors');
  var colors = colorsTag ? decode('isosurf-colors', Uint32Array) : null;
  var help = 'drag: orbit \u00b7 wheel: zoom \u00b7 right- or shift-drag: pan \u00b7 ' +
             'double-click or R: reset';
  infoLine.textContent = '';
  infoLine.appendChild(document.createTextNode(
    mesh.name + ': ' + mesh.vertices + ' vertices, ' + mesh.triangles + ' triangles  '));
  var helpSpan = document.createElement('span');
  helpSpan.className = 'help';
  helpSpan.textContent = help;
  infoLine.appendChild(helpSpan);
  var viewer = createViewer(document.getElementById('view'), infoLine, mesh);
  if (viewer) viewer.setMesh(positions, normals, indices, colors);
})();
