// png.js - decodes the 8-bit RGB or RGBA, non-interlaced PNGs that
// Chromium's screenshots are into {width, height, rgb: Uint8Array (3 per
// pixel, rows top to bottom)}, with node's zlib: no npm package needed.
'use strict';
const zlib = require('zlib');

function paeth(a, b, c) {
  const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
  return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

function decodePng(buf) {
  const signature = [137, 80, 78, 71, 13, 10, 26, 10];
  signature.forEach((b, i) => { if (buf[i] !== b) throw new Error('not a PNG'); });
  let off = 8, width = 0, height = 0, channels = 0;
  const idat = [];
  while (off < buf.length) {
    const len = buf.readUInt32BE(off), type = buf.toString('latin1', off + 4, off + 8);
    const data = buf.subarray(off + 8, off + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      const depth = data[8], colour = data[9], interlace = data[12];
      if (depth !== 8 || (colour !== 2 && colour !== 6) || interlace !== 0)
        throw new Error(`unsupported PNG: depth ${depth}, colour type ${colour}, interlace ${interlace}`);
      channels = colour === 6 ? 4 : 3;
    } else if (type === 'IDAT') {
      idat.push(data);
    } else if (type === 'IEND') {
      break;
    }
    off += 12 + len;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels, rgb = new Uint8Array(width * height * 3);
  let prev = new Uint8Array(stride), row = new Uint8Array(stride);
  for (let y = 0; y < height; y++) {
    const base = y * (stride + 1), filter = raw[base];
    for (let x = 0; x < stride; x++) {
      const v = raw[base + 1 + x], a = x >= channels ? row[x - channels] : 0, b = prev[x];
      const c = x >= channels ? prev[x - channels] : 0;
      row[x] = (filter === 0 ? v : filter === 1 ? v + a : filter === 2 ? v + b
                : filter === 3 ? v + ((a + b) >> 1) : v + paeth(a, b, c)) & 255;
    }
    for (let x = 0; x < width; x++)
      for (let k = 0; k < 3; k++) rgb[3 * (y * width + x) + k] = row[x * channels + k];
    [prev, row] = [row, prev];
  }
  return { width, height, rgb };
}

module.exports = { decodePng };
