// KTX2 texture images (KHR_texture_basisu) in the page, as bumpkit's importer reads them
// (bumpkit/mesh/gltf_ktx2.py, ported): the first level, layer and face transcoded to RGBA8 by
// Basis Universal's transcoder (vendor/, gltf_vendor.js; ETC1S and UASTC, Zstandard
// supercompression included), the samples as stored, in the file's transfer function, so that
// the material slot decides the colour space exactly as for a PNG. Row 0 is the top
// (KTXorientation "rd", the default); a file that says "u" (y up) or "l" (x left) is flipped.

import { decoder } from './gltf_vendor.js';
import { say } from './words.js';

const MAGIC = [0xab, 0x4b, 0x54, 0x58, 0x20, 0x32, 0x30, 0xbb, 0x0d, 0x0a, 0x1a, 0x0a];  // «KTX 20»\r\n\x1a\n
const RGBA32 = 13;  // the transcoder's transcoder_texture_format.cTFRGBA32

export const isKtx2 = bytes => bytes.length >= 12 && MAGIC.every((b, i) => bytes[i] === b);

// the ImageBitmap of a KTX2 file's RGBA8 picture; label ("<file>: <image>") names it in errors
export async function decodeKtx2(bytes, name, label) {
  const { width, height, orientation } = header(bytes, label);
  const basis = await decoder('basis', name);
  const file = new basis.KTX2File(bytes);
  let pixels;
  try {
    if (!file.isValid() || !file.startTranscoding()) throw new Error(say('ktx2_undecodable', { label, exc: 'KTX2File' }));
    if (file.getWidth() !== width || file.getHeight() !== height) {
      throw new Error(say('ktx2_size', { label, decoded_width: file.getWidth(), decoded_height: file.getHeight(), width, height }));
    }
    pixels = new Uint8Array(file.getImageTranscodedSizeInBytes(0, 0, 0, RGBA32));
    if (!file.transcodeImage(pixels, 0, 0, 0, RGBA32, 0, -1, -1)) throw new Error(say('ktx2_undecodable', { label, exc: 'transcodeImage' }));
  } finally {
    file.close();
    file.delete();
  }
  const rows = new Uint8ClampedArray(width * height * 4), up = orientation[1] === 'u', left = orientation[0] === 'l';
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const from = ((up ? height - 1 - y : y) * width + (left ? width - 1 - x : x)) * 4;
      rows.set(pixels.subarray(from, from + 4), (y * width + x) * 4);
    }
  }
  return createImageBitmap(new ImageData(rows, width, height), { colorSpaceConversion: 'none', premultiplyAlpha: 'none' });
}

// width, height and KTXorientation ("rd" where it says none) from the header and key/value data
function header(bytes, label) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (bytes.length < 80 || !isKtx2(bytes)) throw new Error(say('not_ktx2', { label }));
  const width = view.getUint32(20, true), height = view.getUint32(24, true);
  const kvdOffset = view.getUint32(56, true), kvdLength = view.getUint32(60, true);
  if (width === 0 || height === 0 || kvdOffset + kvdLength > bytes.length) {
    throw new Error(say('ktx2_header', { label, width, height, kvd_offset: kvdOffset, kvd_end: kvdOffset + kvdLength, size: bytes.length }));
  }
  let orientation = 'rd';
  for (let at = kvdOffset; at + 4 <= kvdOffset + kvdLength;) {  // uint32 length, key\0value, padded to 4 bytes
    const length = view.getUint32(at, true), entry = bytes.subarray(at + 4, at + 4 + length);
    const nul = entry.indexOf(0), key = new TextDecoder().decode(entry.subarray(0, nul < 0 ? entry.length : nul));
    if (key === 'KTXorientation' && nul >= 0) {
      const value = entry.subarray(nul + 1), end = value.indexOf(0);
      orientation = new TextDecoder('ascii').decode(value.subarray(0, end < 0 ? value.length : end)) || 'rd';
      break;
    }
    at += 4 + length + ((4 - (length % 4)) % 4);
  }
  return { width, height, orientation };
}
