// EXT_meshopt_compression in the page, as bumpkit's importer reads it (bumpkit/mesh/
// gltf_meshopt.py, ported): a buffer view that carries the extension holds count elements of
// byteStride bytes compressed in another buffer's range, in mode ATTRIBUTES (then its filter),
// TRIANGLES or INDICES; meshoptimizer's own decoder (vendor/, gltf_vendor.js) decodes them,
// filters included. The fallback buffers (marked "fallback": true, or with no uri and only
// compressed views in them) are neither fetched nor read: the decoded views replace them.

import { decoder } from './gltf_vendor.js';
import { say } from './words.js';

export const EXTENSION = 'EXT_meshopt_compression';
const MODES = ['ATTRIBUTES', 'TRIANGLES', 'INDICES'];
const FILTERS = ['NONE', 'OCTAHEDRAL', 'QUATERNION', 'EXPONENTIAL'];
const FILTER_STRIDES = { OCTAHEDRAL: [4, 8], QUATERNION: [8] };  // EXPONENTIAL: any multiple of 4

const compression = view => {
  const found = view?.extensions?.[EXTENSION];
  return found && typeof found === 'object' ? found : null;
};

// the buffers that hold no data the page reads (gltf_meshopt.fallback_buffers)
export function fallbackBuffers(json, isGlb) {
  const views = json.bufferViews || [];
  const plain = new Set(views.filter(v => !compression(v)).map(v => v.buffer));
  const found = new Set();
  (json.buffers || []).forEach((buffer, index) => {
    const marked = buffer?.extensions?.[EXTENSION]?.fallback === true;
    const placeholder = buffer.uri === undefined && !(isGlb && index === 0) && !plain.has(index);
    if (marked || placeholder) found.add(index);
  });
  return found;
}

// bufferView index -> its decoded bytes, for every compressed view of the document (none: no decoder loaded)
export async function decodeViews(doc) {
  const decoded = new Map();
  const views = (doc.json.bufferViews || []).map((view, index) => [index, view, compression(view)]).filter(([, , e]) => e);
  if (!views.length) return decoded;
  const meshopt = await decoder('meshopt', doc.name);
  for (const [index, view, extension] of views) {
    const where = `bufferView ${index} (${EXTENSION})`;
    const { mode, filter, count, stride } = checked(doc, where, view, extension);
    const source = sourceBytes(doc, where, extension);
    const target = new Uint8Array(count * stride);
    try {
      if (count) meshopt.decodeGltfBuffer(target, count, stride, source, mode, filter);
    } catch {
      throw doc.error(say('meshopt_corrupt', { where, mode, size: source.length }));
    }
    decoded.set(index, target);
  }
  return decoded;
}

// the extension's validity rules (gltf_meshopt._checked)
function checked(doc, where, view, extension) {
  const mode = extension.mode, filter = extension.filter ?? 'NONE', count = extension.count, stride = extension.byteStride;
  if (!MODES.includes(mode)) throw doc.error(say('meshopt_mode', { where, mode: pyRepr(mode), modes: MODES.join(', ') }));
  if (!FILTERS.includes(filter)) throw doc.error(say('meshopt_filter', { where, name: pyRepr(filter), filters: FILTERS.join(', ') }));
  if (![count, stride].every(v => Number.isInteger(v) && v >= 0) || stride === 0) {
    throw doc.error(say('meshopt_count', { where, count: pyRepr(count), stride: pyRepr(stride) }));
  }
  if (view.byteStride !== undefined && view.byteStride !== stride) throw doc.error(say('meshopt_view_stride', { where, stride, view_stride: view.byteStride }));
  if ((view.byteLength || 0) !== count * stride) throw doc.error(say('meshopt_length', { where, length: view.byteLength, count, stride }));
  if (mode === 'INDICES' && (![2, 4].includes(stride) || filter !== 'NONE')) throw doc.error(say('meshopt_indices', { where, stride, name: filter }));
  if (mode === 'ATTRIBUTES' && (stride % 4 || stride > 256)) throw doc.error(say('meshopt_attributes', { where, stride }));
  if (mode === 'TRIANGLES' && (![2, 4].includes(stride) || count % 3 || filter !== 'NONE')) {
    throw doc.error(say('meshopt_triangles', { where, stride, count, name: filter }));
  }
  if (FILTER_STRIDES[filter] && !FILTER_STRIDES[filter].includes(stride)) {
    throw doc.error(say('meshopt_filter_stride', { where, name: filter, strides: FILTER_STRIDES[filter].join(' or '), stride }));
  }
  return { mode, filter, count, stride };
}

function sourceBytes(doc, where, extension) {
  const buffer = extension.buffer;
  doc.item('buffers', buffer, where);
  if (doc.fallback.has(buffer)) throw doc.error(say('meshopt_in_fallback', { where, buffer }));
  const data = doc.buffers[buffer], start = extension.byteOffset ?? 0, length = extension.byteLength;
  if (!(Number.isInteger(start) && Number.isInteger(length) && start >= 0 && length > 0)) {
    throw doc.error(say('meshopt_range', { where, start: pyRepr(start), length: pyRepr(length) }));
  }
  if (start + length > data.length) throw doc.error(say('meshopt_past', { where, start, end: start + length, buffer, size: data.length }));
  return data.subarray(start, start + length);
}

// a JSON value as the importer's messages show it (Python's repr of what json.loads made)
function pyRepr(value) {
  if (value === undefined || value === null) return 'None';
  if (typeof value === 'string') return `'${value}'`;
  if (typeof value === 'boolean') return value ? 'True' : 'False';
  return JSON.stringify(value);
}
