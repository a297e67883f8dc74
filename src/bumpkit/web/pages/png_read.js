// A PNG file's samples as stored, decoded here rather than by the browser: a canvas
// gives 8 bits per channel (16-bit files lose their low byte) and may apply colour
// management, while bumpkit reads every sample as it is (bumpkit.io.images): 8- and
// 16-bit samples kept, palettes expanded to RGB (RGBA with a tRNS), a tRNS colour key
// adding alpha, 1/2/4-bit grey scaled to 0..255, gAMA/iCCP ignored. Interlaced (Adam7)
// files are refused with a line that says so.
import { crc32 } from './png.js';
import { say } from './words.js';

export const SIGNATURE = [137, 80, 78, 71, 13, 10, 26, 10];
const CHANNELS = { 0: 1, 2: 3, 3: 1, 4: 2, 6: 4 };  // colour type -> samples per pixel in the file

export function isPNG(bytes) {
  return bytes.length >= 8 && SIGNATURE.every((b, i) => bytes[i] === b);
}

// the header only: {width, height, bits, colourType, interlace}
export function pngHeader(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (!isPNG(bytes) || bytes.length < 33 || String.fromCharCode(...bytes.subarray(12, 16)) !== 'IHDR') {
    throw new Error(say('not_png'));
  }
  return { width: view.getUint32(16), height: view.getUint32(20), bits: bytes[24], colourType: bytes[25],
           interlace: bytes[28] };
}

function chunks(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength), out = [];
  for (let at = 8; at + 12 <= bytes.length;) {
    const length = view.getUint32(at), type = String.fromCharCode(...bytes.subarray(at + 4, at + 8));
    if (at + 12 + length > bytes.length) throw new Error(say('png_chunk_past_end', { chunk: type }));
    const data = bytes.subarray(at + 8, at + 8 + length);
    if (crc32(bytes.subarray(at + 4, at + 8 + length)) !== view.getUint32(at + 8 + length)) {
      throw new Error(say('png_crc', { chunk: type }));
    }
    out.push({ type, data });
    if (type === 'IEND') return out;
    at += 12 + length;
  }
  throw new Error(say('png_no_iend'));
}

async function inflate(parts) {
  const stream = new Blob(parts).stream().pipeThrough(new DecompressionStream('deflate'));
  try {
    return new Uint8Array(await new Response(stream).arrayBuffer());
  } catch {
    throw new Error(say('png_inflate'));
  }
}

// the five filters of PNG; bpp = bytes per pixel (at least 1)
function unfilter(raw, rowBytes, rows, bpp) {
  const out = new Uint8Array(rowBytes * rows);
  for (let y = 0; y < rows; y++) {
    const kind = raw[y * (rowBytes + 1)], line = raw.subarray(y * (rowBytes + 1) + 1, (y + 1) * (rowBytes + 1));
    const row = out.subarray(y * rowBytes, (y + 1) * rowBytes);
    const up = y ? out.subarray((y - 1) * rowBytes, y * rowBytes) : new Uint8Array(rowBytes);
    if (kind === 0) row.set(line);
    else if (kind === 1) for (let i = 0; i < rowBytes; i++) row[i] = line[i] + (i >= bpp ? row[i - bpp] : 0);
    else if (kind === 2) for (let i = 0; i < rowBytes; i++) row[i] = line[i] + up[i];
    else if (kind === 3) for (let i = 0; i < rowBytes; i++) row[i] = line[i] + (((i >= bpp ? row[i - bpp] : 0) + up[i]) >> 1);
    else if (kind === 4) {
      for (let i = 0; i < rowBytes; i++) {
        const a = i >= bpp ? row[i - bpp] : 0, b = up[i], c = i >= bpp ? up[i - bpp] : 0;
        const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c);
        row[i] = line[i] + (pa <= pb && pa <= pc ? a : pb <= pc ? b : c);
      }
    } else throw new Error(say('png_filter', { row: y, filter: kind }));
  }
  return out;  // a Uint8Array wraps each sum to 0..255, as PNG's arithmetic modulo 256 does
}

// {width, height, channels (1..4: L, LA, RGB, RGBA), bits (8 or 16), samples}, row 0 = top
export async function decodePNG(bytes) {
  const header = pngHeader(bytes), { width, height, bits, colourType } = header;
  const planes = CHANNELS[colourType];
  if (!planes || ![1, 2, 4, 8, 16].includes(bits)) throw new Error(say('png_format', { colour_type: colourType, bits }));
  if (header.interlace) throw new Error(say('png_interlaced'));
  const all = chunks(bytes), palette = all.find(c => c.type === 'PLTE')?.data, key = all.find(c => c.type === 'tRNS')?.data;
  if (colourType === 3 && !palette) throw new Error(say('png_no_palette'));
  const rowBytes = Math.ceil(width * planes * bits / 8);
  const raw = await inflate(all.filter(c => c.type === 'IDAT').map(c => c.data));
  if (raw.length < height * (rowBytes + 1)) throw new Error(say('png_short'));
  const data = unfilter(raw, rowBytes, height, Math.max(1, planes * bits / 8));
  const n = width * height;
  const sample = (y, i) => {  // sample i of row y, as stored
    if (bits === 16) return (data[y * rowBytes + 2 * i] << 8) | data[y * rowBytes + 2 * i + 1];
    if (bits === 8) return data[y * rowBytes + i];
    const perByte = 8 / bits, byte = data[y * rowBytes + Math.floor(i / perByte)];
    return (byte >> (8 - bits * (1 + i % perByte))) & ((1 << bits) - 1);
  };
  if (colourType === 3) {  // palette: RGB, or RGBA where tRNS gives alphas
    const channels = key ? 4 : 3, samples = new Uint8Array(n * channels);
    for (let y = 0; y < height; y++) for (let x = 0; x < width; x++) {
      const index = sample(y, x), at = (y * width + x) * channels;
      if (3 * index + 2 >= palette.length) throw new Error(say('png_palette_index', { index }));
      samples.set(palette.subarray(3 * index, 3 * index + 3), at);
      if (key) samples[at + 3] = index < key.length ? key[index] : 255;
    }
    return { width, height, channels, bits: 8, samples };
  }
  const outBits = bits === 16 ? 16 : 8, top = outBits === 16 ? 65535 : 255;
  const scale = bits < 8 ? 255 / ((1 << bits) - 1) : 1;  // 1/2/4-bit grey becomes 0..255
  const keyed = key && (colourType === 0 || colourType === 2);
  if (!keyed && bits === 8) return { width, height, channels: planes, bits: 8, samples: data };  // the rows are the samples
  if (!keyed && bits === 16) {
    const samples = new Uint16Array(n * planes);
    for (let i = 0; i < samples.length; i++) samples[i] = (data[2 * i] << 8) | data[2 * i + 1];
    return { width, height, channels: planes, bits: 16, samples };
  }
  const keyValues = keyed ? Array.from({ length: planes }, (_, k) => (key[2 * k] << 8) | key[2 * k + 1]) : null;
  const channels = planes + (keyed ? 1 : 0);
  const samples = outBits === 16 ? new Uint16Array(n * channels) : new Uint8Array(n * channels);
  for (let y = 0; y < height; y++) for (let x = 0; x < width; x++) {
    const at = (y * width + x) * channels;
    let matches = keyed;
    for (let k = 0; k < planes; k++) {
      const v = sample(y, x * planes + k);
      if (keyed && v !== keyValues[k]) matches = false;
      samples[at + k] = v * scale;
    }
    if (keyed) samples[at + planes] = matches ? 0 : top;
  }
  return { width, height, channels, bits: outBits, samples };
}
