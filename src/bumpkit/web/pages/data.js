// The site's binary data (bumpkit/web/blobs.py writes it): gzip-compressed, after a byte
// shuffle of 2- and 4-byte values and, where the descriptor says `delta`, a byte delta.
// A host that unpacked the file on the way (it arrives with the raw length) is taken as it
// comes.
import { say } from './words.js';

export async function fetchBytes(desc) {
  const response = await fetch(desc.file);
  if (!response.ok) throw new Error(say('http', { file: desc.file, status: response.status }));
  let bytes = new Uint8Array(await response.arrayBuffer());
  if (bytes.length === desc.packed && isGzip(bytes)) bytes = await gunzip(bytes);
  if (bytes.length !== desc.bytes) throw new Error(say('byte_count', { file: desc.file, count: bytes.length, expected: desc.bytes }));
  if (desc.delta) undelta(bytes, desc.delta);
  return unshuffle(bytes, desc.width);
}

function isGzip(bytes) {
  return bytes.length > 2 && bytes[0] === 0x1f && bytes[1] === 0x8b;
}

async function gunzip(bytes) {
  const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('gzip'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

// blobs.delta's inverse, in place: b[i] += b[i - stride] (mod 256, the array wraps)
export function undelta(bytes, stride) {
  for (let i = stride; i < bytes.length; i++) bytes[i] += bytes[i - stride];
  return bytes;
}

// byte k of value i sits at k * n + i (blobs.shuffle); put it back at i * width + k
export function unshuffle(bytes, width) {
  if (width === 1) return bytes;
  const n = bytes.length / width, out = new Uint8Array(bytes.length);
  for (let k = 0; k < width; k++) {
    const plane = bytes.subarray(k * n, (k + 1) * n);
    for (let i = 0; i < n; i++) out[i * width + k] = plane[i];
  }
  return out;
}

// a JSON document of the site, gzip-compressed (blobs.write_json) or unpacked by the host
export async function fetchJSON(path) {
  const response = await fetch(path);
  if (!response.ok) throw new Error(say('http', { file: path, status: response.status }));
  let bytes = new Uint8Array(await response.arrayBuffer());
  if (isGzip(bytes)) bytes = await gunzip(bytes);
  return JSON.parse(new TextDecoder().decode(bytes));
}
