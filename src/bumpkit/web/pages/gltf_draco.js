// KHR_draco_mesh_compression in the page, as bumpkit's importer reads it (bumpkit/mesh/
// gltf_draco.py, ported): a primitive whose vertices and triangles are one Draco bitstream
// in a buffer view, decoded by Google's Draco glTF decoder (vendor/, gltf_vendor.js). The
// extension maps each attribute semantic to a Draco attribute's unique id; the decoded
// values become the accessors' own (in each accessor's component type), so that everything
// after (normalised integers, the count checks, triangles, tangents) reads them as it reads
// any accessor. A primitive whose POSITION has a bufferView of its own is read from that
// uncompressed fallback instead, as natively.

import { decoder } from './gltf_vendor.js';
import { say } from './words.js';

export const EXTENSION = 'KHR_draco_mesh_compression';
const WIDTHS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
const TYPES = { 5120: ['DT_INT8', Int8Array], 5121: ['DT_UINT8', Uint8Array], 5122: ['DT_INT16', Int16Array],
                5123: ['DT_UINT16', Uint16Array], 5125: ['DT_UINT32', Uint32Array], 5126: ['DT_FLOAT32', Float32Array] };
const INDICES = 'indices';  // the primitive's property, as the importer names it in {what}

// (primitive, where) of each primitive of the file that needs its bitstream decoded (gltf_draco.needs_decoding)
function compressed(json) {
  const out = [];
  for (const [m, mesh] of (json.meshes || []).entries()) {
    for (const [k, primitive] of (mesh.primitives || []).entries()) {
      const extension = primitive.extensions?.[EXTENSION];
      if (!extension || typeof extension !== 'object') continue;
      const position = json.accessors?.[primitive.attributes?.POSITION];
      if (position && position.bufferView !== undefined) continue;  // the fallback data is read
      out.push([primitive, `mesh '${mesh.name || `mesh ${m}`}' primitive ${k}`]);
    }
  }
  return out;
}

// accessor index -> its decoded values (a typed array of its component type, count x width)
export async function decodePrimitives(doc) {
  const decoded = new Map();
  const primitives = compressed(doc.json);
  if (!primitives.length) return decoded;
  const draco = await decoder('draco', doc.name);
  for (const [primitive, where] of primitives) decodeOne(doc, draco, primitive, where, decoded);
  return decoded;
}

function decodeOne(doc, draco, primitive, where, decoded) {
  const extension = primitive.extensions[EXTENSION], viewIndex = extension.bufferView;
  const view = doc.item('bufferViews', viewIndex, `${where} ${EXTENSION}`);
  doc.item('buffers', view.buffer, `bufferView ${viewIndex}`);
  const data = doc.buffers[view.buffer], start = view.byteOffset || 0;
  if (!data || start + view.byteLength > data.length) throw doc.error(say('draco_outside', { where, extension: EXTENSION, view_index: viewIndex }));
  const bytes = data.subarray(start, start + view.byteLength);
  const dracoDecoder = new draco.Decoder(), mesh = new draco.Mesh();
  try {
    const status = dracoDecoder.DecodeArrayToMesh(new Int8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength), bytes.byteLength, mesh);
    if (!status.ok() || mesh.ptr === 0) throw doc.error(say('draco_undecodable', { where, view_index: viewIndex, exc: status.error_msg() }));
    const ids = extension.attributes || {};
    for (const [semantic, accessor] of Object.entries(primitive.attributes || {})) {
      if (!(semantic in ids)) continue;  // the accessor has data of its own
      const attribute = dracoDecoder.GetAttributeByUniqueId(mesh, ids[semantic]);
      if (!attribute || attribute.ptr === 0) throw doc.error(say('draco_no_attribute', { where, semantic, attribute: ids[semantic] }));
      const acc = doc.item('accessors', accessor, `${where} ${semantic}`);
      const [dataType, Type] = TYPES[acc.componentType] || [];
      if (!Type) throw doc.error(say('draco_component', { accessor, component: acc.componentType }));
      const components = attribute.num_components(), points = mesh.num_points();
      check(doc, acc, accessor, points, components, `${where} ${semantic}`);
      const length = points * components * Type.BYTES_PER_ELEMENT, pointer = draco._malloc(length);
      dracoDecoder.GetAttributeDataArrayForAllPoints(mesh, attribute, draco[dataType], length, pointer);
      decoded.set(accessor, new Type(draco.HEAPF32.buffer, pointer, points * components).slice());
      draco._free(pointer);
    }
    if (primitive.indices !== undefined) {
      const acc = doc.item('accessors', primitive.indices, `${where} ${INDICES}`), count = mesh.num_faces() * 3;
      check(doc, acc, primitive.indices, count, 1, `${where} ${INDICES}`);
      const Type = TYPES[acc.componentType]?.[1];
      if (!Type) throw doc.error(say('draco_component', { accessor: primitive.indices, component: acc.componentType }));
      const pointer = draco._malloc(count * 4);
      dracoDecoder.GetTrianglesUInt32Array(mesh, count * 4, pointer);
      decoded.set(primitive.indices, Type.from(new Uint32Array(draco.HEAPF32.buffer, pointer, count)));
      draco._free(pointer);
    }
  } finally {
    draco.destroy(mesh);
    draco.destroy(dracoDecoder);
  }
}

function check(doc, acc, accessor, count, components, what) {
  if (count !== acc.count || components !== WIDTHS[acc.type]) {
    throw doc.error(say('draco_count', { what, count, components, accessor, elements: acc.count, width: WIDTHS[acc.type] }));
  }
}
