// The containers of a glTF file read in the browser: a GLB's chunks, the JSON, a data: URI
// (as bumpkit/mesh/gltf_document.py reads them); each problem one line naming the file.

import { say } from './words.js';

// the GLB container: a 12-byte header, a JSON chunk, an optional BIN chunk
export function glb(bytes, name) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const bad = why => new Error(say('not_glb', { name, why }));
  if (bytes.length < 20 || view.getUint32(0, true) !== 0x46546c67) throw bad(say('glb_magic'));
  if (view.getUint32(4, true) !== 2) throw bad(say('glb_version', { version: view.getUint32(4, true) }));
  if (view.getUint32(8, true) > bytes.length) throw bad(say('glb_length', { length: view.getUint32(8, true), size: bytes.length }));
  let json = null, bin = null;
  for (let at = 12; at + 8 <= view.getUint32(8, true);) {
    const length = view.getUint32(at, true), type = view.getUint32(at + 4, true);
    if (at + 8 + length > bytes.length) throw bad(say('glb_chunk'));
    const body = bytes.subarray(at + 8, at + 8 + length);
    if (type === 0x4e4f534a && json === null) json = body;
    else if (type === 0x004e4942 && bin === null) bin = body;
    at += 8 + length;
  }
  if (json === null) throw bad(say('glb_no_json'));
  return { json: parseJSON(new TextDecoder().decode(json), name), bin };
}

export function parseJSON(text, name) {
  try {
    return JSON.parse(text);
  } catch (err) {
    throw new Error(say('not_json', { name, problem: err.message.split('\n')[0] }));
  }
}

export function dataURI(uri, name) {
  const comma = uri.indexOf(',');
  if (!/;base64$/.test(uri.slice(0, comma))) return new TextEncoder().encode(decodeURIComponent(uri.slice(comma + 1)));
  try {
    return Uint8Array.from(atob(uri.slice(comma + 1)), c => c.charCodeAt(0));
  } catch {
    throw new Error(say('bad_base64', { name }));
  }
}
