// A glTF 2.0 file (.gltf with its .bin and images, or with data: URIs; .glb) read in the
// browser as bumpkit's importer reads it (bumpkit/mesh/gltf.py, gltf_document.py,
// gltf_nodes.py, gltf_primitive.py, ported): the default scene's node tree flattened into
// world-space meshes, each with its material's factors and textures, posed by its first
// animation at a time where one is asked for (gltf_animation.js). Compressed data is decoded
// as natively, by decoders loaded only for a file that needs them: meshopt buffer views
// (gltf_meshopt.js), Draco primitives (gltf_draco.js), KTX2 images (gltf_ktx2.js). What it
// cannot read is one line naming the file and what is wrong (thrown as an Error).

import { pose, readClips } from './gltf_animation.js';
import { jointMatrices, morphed, morphWeights, skinned } from './gltf_deform.js';
import { decodePrimitives } from './gltf_draco.js';
import { decodeKtx2, isKtx2 } from './gltf_ktx2.js';
import { dataURI, glb, parseJSON } from './gltf_container.js';
import { decodeViews, fallbackBuffers } from './gltf_meshopt.js';
import { sceneLights } from './gltf_lights.js';
import { generateTangents } from './gltf_tangents.js';
import { say } from './words.js';

const COMPONENTS = { 5120: Int8Array, 5121: Uint8Array, 5122: Int16Array, 5123: Uint16Array, 5125: Uint32Array, 5126: Float32Array };
const NORMALISED = { 5120: 127, 5121: 255, 5122: 32767, 5123: 65535 };  // c / (2^bits - 1), signed: max(., -1)
const WIDTHS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
const WRAPS = { 10497: 'repeat', 33071: 'clamp', 33648: 'mirror' };
const FILTERS = { 9728: 'nearest', 9729: 'linear', 9984: 'nearest_mipmap_nearest', 9985: 'linear_mipmap_nearest',
                  9986: 'nearest_mipmap_linear', 9987: 'linear_mipmap_linear' };
const MODES = { 0: 'POINTS', 1: 'LINES', 2: 'LINE_LOOP', 3: 'LINE_STRIP', 4: 'TRIANGLES', 5: 'TRIANGLE_STRIP', 6: 'TRIANGLE_FAN' };
// what the page reads (the material layers' factors are read by gltf_draw.js, their textures
// packed by gltf_layers.js)
const SUPPORTED = ['KHR_texture_transform', 'KHR_materials_emissive_strength', 'KHR_materials_unlit', 'KHR_mesh_quantization',
                   'EXT_texture_webp', 'KHR_draco_mesh_compression', 'EXT_meshopt_compression', 'KHR_texture_basisu', 'KHR_materials_ior', 'KHR_materials_specular', 'KHR_materials_clearcoat',
                   'KHR_materials_sheen', 'KHR_materials_transmission', 'KHR_materials_volume',
                   'KHR_materials_pbrSpecularGlossiness'];  // converted by gltf_specgloss.js

// the model of source (openGltf's) posed at seconds of its first animation (null: as stored)
export async function readGltf(source, seconds = null) {
  return (await openGltf(source)).model(seconds);
}

// the file read once, to be posed at any time (its model(seconds)): source is a URL (same
// origin) or a list of File objects dropped together (the .gltf or .glb among them, the
// others its buffers and images by name)
export async function openGltf(source) {
  const files = Array.isArray(source) ? source : null;
  const main = files ? files.find(f => /\.(gltf|glb)$/i.test(f.name)) : null;
  if (files && !main) throw new Error(say('no_main_file', { files: files.map(f => f.name).join(', ') }));
  const base = files ? null : new URL(source, location.href).href;
  const name = files ? main.name : decodeURIComponent(new URL(base).pathname.split('/').pop());
  const fetchURI = async uri => {
    if (uri.startsWith('data:')) return dataURI(uri, name);
    if (files) {
      const file = files.find(f => f.name === decodeURIComponent(uri.split('/').pop()));
      if (!file) throw new Error(say('not_dropped', { name, uri }));
      return new Uint8Array(await file.arrayBuffer());
    }
    const response = await fetch(new URL(uri, base));
    if (!response.ok) throw new Error(`${name}: ${uri}: HTTP ${response.status}`);
    return new Uint8Array(await response.arrayBuffer());
  };
  const bytes = files ? new Uint8Array(await main.arrayBuffer()) : await fetchURI(base);
  const isGlb = bytes.length >= 4 && bytes[0] === 0x67 && bytes[1] === 0x6c && bytes[2] === 0x54 && bytes[3] === 0x46;
  if (/\.glb$/i.test(name) && !isGlb) glb(bytes, name);  // the GLB's own error
  const { json, bin } = isGlb ? glb(bytes, name) : { json: parseJSON(new TextDecoder().decode(bytes), name), bin: null };
  if (!json.asset || typeof json.asset.version !== 'string' || !json.asset.version.startsWith('2.')) {
    throw new Error(say('not_gltf2', { name, version: json.asset?.version ?? say('missing') }));
  }
  const required = (json.extensionsRequired || []).filter(e => !SUPPORTED.includes(e));
  if (required.length) {
    throw new Error(say('requires', { name, extensions: required.sort().join(', ') }));
  }
  // EXT_meshopt_compression's fallback buffers are neither fetched nor read (gltf_meshopt.js)
  const fallback = fallbackBuffers(json, isGlb);
  const buffers = await Promise.all((json.buffers || []).map((b, i) => (fallback.has(i) ? Promise.resolve(new Uint8Array(0))
    : b.uri === undefined ? Promise.resolve(bin) : fetchURI(b.uri))
    .then(data => {
      if (fallback.has(i)) return data;
      if (!data) throw new Error(say('buffer_no_bin', { name, index: i }));
      if (data.length < b.byteLength) throw new Error(say('buffer_short', { name, index: i, size: data.length, length: b.byteLength }));
      return data;
    })));
  const doc = new Document(json, buffers, name, fetchURI, fallback);
  await doc.decode();
  return doc;
}

class Document {
  constructor(json, buffers, name, fetchURI, fallback) {
    Object.assign(this, { json, buffers, name, fetchURI, fallback });
    this.pose = new Map();  // node -> { path: value } of the animation at the time posed
  }

  // the compressed views and primitives decoded (before anything reads an accessor), then the clips read
  async decode() {
    this.views = await decodeViews(this);  // bufferView -> its decoded bytes
    this.decoded = await decodePrimitives(this);  // accessor -> its values decoded from a Draco bitstream
    this.clips = readClips(this);
  }

  // (bytes, offset, length) of a buffer view's contents: its buffer's, or its decoded ones
  viewBytes(index, what) {
    const view = this.item('bufferViews', index, what);
    if (this.views.has(index)) return { data: this.views.get(index), offset: 0, length: this.views.get(index).length, view };
    if (this.fallback.has(view.buffer)) throw this.error(say('fallback_view', { index, buffer: view.buffer }));
    const data = this.buffers[view.buffer];
    if (!data) throw this.error(say('view_no_buffer', { view: index, buffer: view.buffer }));
    return { data, offset: view.byteOffset || 0, length: view.byteLength, view };
  }

  error(why) { return new Error(`${this.name}: ${why}`); }

  item(kind, index, what) {
    const list = this.json[kind] || [];
    if (!Number.isInteger(index) || index < 0 || index >= list.length) throw this.error(say('no_such_item', { what, kind, index }));
    return list[index];
  }

  // (bytes of a view, its stride) for count elements of size bytes at offset
  block(viewIndex, offset, count, elementSize, what) {
    const { data, offset: at, length, view } = this.viewBytes(viewIndex, what);
    const stride = view.byteStride || elementSize;
    const start = at + (offset || 0);
    const need = count ? (count - 1) * stride + elementSize : 0;
    if (offset + need > length || start + need > data.length) throw this.error(say('past_view', { what, view: viewIndex }));
    return { data, start, stride };
  }

  // an accessor's values as a flat array, count x width: floats (normalised integers
  // divided) or, with asFloat false, the stored integers; sparse substitutions applied
  accessor(index, asFloat = true) {
    const acc = this.item('accessors', index, 'a primitive');
    const Type = COMPONENTS[acc.componentType], width = WIDTHS[acc.type];
    if (!Type || !width) throw this.error(say('not_gltf_type', { index, component: acc.componentType, type: acc.type }));
    const size = Type.BYTES_PER_ELEMENT, count = acc.count;
    const out = new Type(count * width);
    const copy = (target, at, block, n) => {
      const view = new DataView(block.data.buffer, block.data.byteOffset, block.data.byteLength);
      const get = { 1: Type === Int8Array ? 'getInt8' : 'getUint8', 2: Type === Int16Array ? 'getInt16' : 'getUint16',
                    4: Type === Float32Array ? 'getFloat32' : 'getUint32' }[size];
      for (let i = 0; i < n; i++) for (let c = 0; c < width; c++) target[(at + i) * width + c] = view[get](block.start + i * block.stride + c * size, true);
    };
    if (this.decoded.has(index)) out.set(this.decoded.get(index));
    else if (acc.bufferView !== undefined) copy(out, 0, this.block(acc.bufferView, acc.byteOffset || 0, count, size * width, `accessor ${index}`), count);
    const sparse = acc.sparse;
    if (sparse && sparse.count > 0) {
      const IndexType = COMPONENTS[sparse.indices.componentType];
      if (![Uint8Array, Uint16Array, Uint32Array].includes(IndexType)) throw this.error(say('sparse_not_unsigned', { index }));
      const at = new IndexType(sparse.count);
      const block = this.block(sparse.indices.bufferView, sparse.indices.byteOffset || 0, sparse.count, IndexType.BYTES_PER_ELEMENT, `accessor ${index} (sparse)`);
      const view = new DataView(block.data.buffer, block.data.byteOffset);
      for (let i = 0; i < sparse.count; i++) {
        at[i] = [0, view.getUint8, view.getUint16, 0, view.getUint32][IndexType.BYTES_PER_ELEMENT].call(view, block.start + i * IndexType.BYTES_PER_ELEMENT, true);
        if (at[i] >= count) throw this.error(say('sparse_range', { index, at: at[i], count }));
      }
      const values = new Type(sparse.count * width);
      copy(values, 0, { ...this.block(sparse.values.bufferView, sparse.values.byteOffset || 0, sparse.count, size * width, `accessor ${index} (sparse)`), stride: size * width }, sparse.count);
      for (let i = 0; i < sparse.count; i++) out.set(values.subarray(i * width, (i + 1) * width), at[i] * width);
    }
    if (!asFloat) return { values: out, width, count };
    let floats = Float32Array.from(out);
    if (acc.normalized && NORMALISED[acc.componentType]) {
      const d = Math.fround(NORMALISED[acc.componentType]);
      floats = floats.map(v => Math.max(Math.fround(v / d), -1));
    }
    return { values: floats, width, count };
  }

  attribute(index, width, what, count) {
    if (index === undefined) return null;
    const a = this.accessor(index);
    if (what.endsWith('COLOR_0') && (a.width === 3 || a.width === 4)) {  // VEC3: alpha 1; clipped to [0, 1]
      const out = new Float32Array(a.count * 4);
      for (let i = 0; i < a.count; i++) for (let c = 0; c < 4; c++) out[i * 4 + c] = c < a.width ? Math.min(1, Math.max(0, a.values[i * a.width + c])) : 1;
      return out;
    }
    if (a.width !== width) throw this.error(say('components', { what, accessor: index, components: a.width, width }));
    if (count !== undefined && a.count !== count) throw this.error(say('elements', { what, accessor: index, count: a.count, positions: count }));
    return a.values;
  }

  triangles(primitive, count, where) {
    const mode = primitive.mode ?? 4;
    if (![4, 5, 6].includes(mode)) throw this.error(say('not_triangles', { where, mode: MODES[mode] || `mode ${mode}` }));
    let list;
    if (primitive.indices !== undefined) {
      list = this.accessor(primitive.indices, false).values;
      if (list instanceof Float32Array || list instanceof Int8Array || list instanceof Int16Array) throw this.error(say('indices_unsigned', { where }));
      for (const v of list) if (v >= count) throw this.error(say('index_range', { where, index: v, count }));
    } else {
      list = Uint32Array.from({ length: count }, (_, i) => i);
    }
    if (mode === 4) {
      if (list.length % 3) throw this.error(say('not_whole_triangles', { where, count: list.length }));
      return Uint32Array.from(list);
    }
    const out = [];  // strip: (i, i+1, i+2), odd ones (i+1, i, i+2); fan: (i+1, i+2, 0); repeated vertices dropped
    for (let i = 0; i + 2 < list.length; i++) {
      const t = mode === 5 ? (i % 2 ? [list[i + 1], list[i], list[i + 2]] : [list[i], list[i + 1], list[i + 2]]) : [list[i + 1], list[i + 2], list[0]];
      if (t[0] !== t[1] && t[1] !== t[2] && t[0] !== t[2]) out.push(...t);
    }
    return Uint32Array.from(out);
  }

  primitive(primitive, where, material, weights, joints) {
    const a = primitive.attributes || {};
    if (a.POSITION === undefined) throw this.error(say('no_position', { where }));
    let positions = this.attribute(a.POSITION, 3, `${where} POSITION`);
    const count = positions.length / 3;
    let normals = this.attribute(a.NORMAL, 3, `${where} NORMAL`, count);
    let uvs = this.attribute(a.TEXCOORD_0, 2, `${where} TEXCOORD_0`, count);
    let uvs1 = this.attribute(a.TEXCOORD_1, 2, `${where} TEXCOORD_1`, count);
    let tangents = this.attribute(a.TANGENT, 4, `${where} TANGENT`, count);
    let colors = this.attribute(a.COLOR_0, 4, `${where} COLOR_0`, count);
    ({ positions, normals, tangents } = morphed(this, primitive, where, weights, { positions, normals, tangents }));
    if (joints) ({ positions, normals, tangents } = skinned(this, primitive, where, joints, { positions, normals, tangents }));
    let indices = this.triangles(primitive, count, where);
    const hasUvs = uvs !== null;
    uvs = uvs || new Float32Array(count * 2);
    if (!normals) {  // flat normals: each corner its own vertex (gltf.py's _flat_shaded); TANGENT ignored
      const pick = (array, width) => array && Float32Array.from({ length: indices.length * width }, (_, k) => array[indices[Math.floor(k / width)] * width + k % width]);
      [positions, uvs, uvs1, colors] = [pick(positions, 3), pick(uvs, 2), pick(uvs1, 2), pick(colors, 4)];
      normals = new Float32Array(indices.length * 3);
      for (let t = 0; t < indices.length / 3; t++) {
        const p = k => [0, 1, 2].map(c => positions[(t * 3 + k) * 3 + c]);
        const [p0, p1, p2] = [p(0), p(1), p(2)];
        const e1 = p1.map((v, c) => v - p0[c]), e2 = p2.map((v, c) => v - p0[c]);
        let n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
        const length = Math.hypot(...n);
        n = length > 0 ? n.map(v => v / length) : [0, 0, 1];
        for (let k = 0; k < 3; k++) normals.set(n, (t * 3 + k) * 3);
      }
      indices = Uint32Array.from({ length: indices.length }, (_, i) => i);
      tangents = null;
    }
    const mesh = { positions, normals, uvs, uvs1, tangents, colors, indices, hasUvs };
    if (!material.normal_texture || tangents) return mesh;
    // MikkTSpace in the mesh's own space, before the node moves it, as glTF prescribes
    if (!hasUvs) throw this.error(say('no_uvs', { where }));
    return generateTangents(mesh);
  }

  // the model at seconds of the first clip (GltfPoser.model): null, or a file without
  // animations, the nodes as stored; the meshes of the nodes in rest as the file stores
  // them, in their own space, unmorphed and unskinned (to be posed in the vertex stage,
  // gltf_pose.js); this.drawn the (node, primitive) of each mesh in order
  async model(seconds = null, rest = new Set()) {
    const clip = seconds === null ? null : this.clips[0] || null;
    this.pose = clip ? pose(clip, seconds) : new Map();
    const json = this.json;
    const materials = await Promise.all((json.materials || []).map((m, i) => this.material(m, i)));
    const meshes = [];
    this.drawn = [];
    let defaultIndex = null;
    const worlds = new Map(this.sceneNodes()), scaled = new Map();
    for (const [nodeIndex, world] of worlds) {
      const node = json.nodes[nodeIndex];
      if (node.mesh === undefined) continue;
      if (Math.abs(det3(world)) < 1e-12) continue;  // a singular matrix hides the node
      const mesh = this.item('meshes', node.mesh, `node ${nodeIndex}`);
      const atRest = rest.has(nodeIndex);
      const weights = atRest ? null : morphWeights(this, nodeIndex, mesh, this.pose.get(nodeIndex)?.weights, targetCount(mesh));
      // a skinned mesh is placed by its joints (the node's own transform is ignored)
      const joints = node.skin !== undefined && !atRest ? jointMatrices(this, node.skin, worlds, mul) : null;
      for (const [k, primitive] of (mesh.primitives || []).entries()) {
        let index = primitive.material;
        if (index === undefined) {
          if (defaultIndex === null) { defaultIndex = materials.length; materials.push(defaultMaterial()); }
          index = defaultIndex;
        } else if (!materials[index]) {
          throw this.error(say('bad_material', { mesh: node.mesh, primitive: k, index, count: materials.length }));
        }
        const where = `mesh '${mesh.name || `mesh ${node.mesh}`}' primitive ${k}`;  // gltf_primitive.primitive_where's words
        if (node.skin === undefined) index = scaledVolume(materials, index, world, scaled);  // gltf_volume_scale
        const local = this.primitive(primitive, where, materials[index], weights, joints);
        meshes.push({ ...toWorld(local, joints || atRest ? IDENTITY : world), material: index });
        this.drawn.push([nodeIndex, k]);
      }
    }
    if (!meshes.length) throw this.error(say('no_triangles'));
    return { meshes, materials, cameras: this.cameras(), lights: sceneLights(this, worlds), name: this.name, animations: this.clips.length,
             clip: this.clips[0] ? { name: this.clips[0].name, duration: this.clips[0].duration } : null,
             posed: clip ? seconds : null };
  }

  // (node, world matrix) of every node of the default scene, depth first (gltf.py's _scene_nodes)
  sceneNodes() {
    const json = this.json, nodes = json.nodes || [], scenes = json.scenes || [];
    let roots;
    if (scenes.length) roots = this.item('scenes', json.scene ?? 0, say('the_default_scene')).nodes || [];
    else {
      const children = new Set(nodes.flatMap(n => n.children || []));
      roots = nodes.map((_, i) => i).filter(i => !children.has(i));
    }
    const found = [], stack = roots.slice().reverse().map(r => [r, IDENTITY, []]);
    while (stack.length) {
      const [index, parent, path] = stack.pop();
      const node = this.item('nodes', index, say('the_scene'));
      if (path.includes(index)) throw this.error(say('cycle', { index }));
      const world = mul(parent, localMatrix(node, this.pose.get(index)));
      found.push([index, world]);
      for (const child of (node.children || []).slice().reverse()) stack.push([child, world, [...path, index]]);
    }
    return found;
  }

  cameras() {
    const out = [];
    for (const [index, world] of this.sceneNodes()) {
      const node = this.json.nodes[index];
      if (node.camera === undefined) continue;
      const camera = this.item('cameras', node.camera, `node ${index}`);
      const p = camera.perspective;
      out.push({ world, kind: camera.type, yfov: p?.yfov, znear: p?.znear || 0.01, zfar: p?.zfar || null });
    }
    return out;
  }

  async material(m, index) {
    const name = m.name || `material ${index}`;
    const pbr = m.pbrMetallicRoughness || {};
    const textures = {};
    for (const [field, slot, srgb] of [['base_color_texture', pbr.baseColorTexture, true], ['metallic_roughness_texture', pbr.metallicRoughnessTexture, false],
                                       ['normal_texture', m.normalTexture, false], ['occlusion_texture', m.occlusionTexture, false],
                                       ['emissive_texture', m.emissiveTexture, true]]) {
      textures[field] = slot && slot.index !== undefined ? await this.texture(slot, `material ${JSON.stringify(name)}`, srgb) : null;
    }
    const alphaMode = m.alphaMode || 'OPAQUE';
    if (!['OPAQUE', 'MASK', 'BLEND'].includes(alphaMode)) throw this.error(say('alpha_mode', { name: JSON.stringify(name), mode: JSON.stringify(alphaMode) }));
    // the layer extensions' textures by slot (EXTENSION/property), read as stored: gltf_layers.js
    // packs them as the site's layout says (which are colour, which channels go where)
    const layerTextures = {};
    for (const [extension, props] of Object.entries(m.extensions || {})) {
      if (!SUPPORTED.includes(extension) || !props || typeof props !== 'object') continue;
      for (const [prop, info] of Object.entries(props)) {
        if (info && typeof info === 'object' && info.index !== undefined) {
          layerTextures[`${extension}/${prop}`] = { ...await this.texture(info, `material ${JSON.stringify(name)}`, false), scale: info.scale ?? 1 };
        }
      }
    }
    const strength = m.extensions?.KHR_materials_emissive_strength?.emissiveStrength ?? 1;
    return { ...textures, name, base_color: pbr.baseColorFactor || [1, 1, 1, 1], metallic: pbr.metallicFactor ?? 1,
             roughness: pbr.roughnessFactor ?? 1, alpha_mode: alphaMode, alpha_cutoff: m.alphaCutoff ?? 0.5,
             double_sided: Boolean(m.doubleSided), normal_scale: m.normalTexture?.scale ?? 1,
             occlusion_strength: m.occlusionTexture?.strength ?? 1, emissive: m.emissiveFactor || [0, 0, 0],
             emissive_strength: strength, unlit: Boolean(m.extensions?.KHR_materials_unlit),
             extensions: m.extensions || {}, layer_textures: layerTextures, where: `${this.name}: material ${pyRepr(name)}` };  // the file and material, for the layers' errors
  }

  async texture(info, where, srgb) {
    const texture = this.item('textures', info.index, where);
    // EXT_texture_webp and KHR_texture_basisu name a WebP or KTX2 image beside (or instead of) the
    // PNG/JPEG source: the browser reads WebP, gltf_ktx2.js transcodes KTX2
    const source = texture.extensions?.EXT_texture_webp?.source ?? texture.extensions?.KHR_texture_basisu?.source ?? texture.source;
    if (source === undefined) throw this.error(say('no_image_source', { where, index: info.index }));
    const sampler = texture.sampler !== undefined ? this.item('samplers', texture.sampler, `texture ${info.index}`) : {};
    const ref = { image: await this.image(source, where), srgb,
                  wrap_s: WRAPS[sampler.wrapS ?? 10497], wrap_t: WRAPS[sampler.wrapT ?? 10497],
                  mag_filter: sampler.magFilter === undefined ? 'linear' : FILTERS[sampler.magFilter],
                  min_filter: sampler.minFilter === undefined ? 'linear_mipmap_linear' : FILTERS[sampler.minFilter],
                  texcoord: info.texCoord || 0, uv_transform: null };
    if (!ref.wrap_s || !ref.wrap_t || !ref.min_filter || !['nearest', 'linear'].includes(ref.mag_filter)) {
      throw this.error(say('bad_sampler', { index: info.index, sampler: texture.sampler }));
    }
    const transform = info.extensions?.KHR_texture_transform;
    if (transform) {  // T(offset) R(rotation) S(scale), R = [[cos, sin], [-sin, cos]] (gltf.py's _texture_transform)
      const [ox, oy] = transform.offset || [0, 0], r = transform.rotation || 0, [sx, sy] = transform.scale || [1, 1];
      const c = Math.cos(r), s = Math.sin(r);
      ref.uv_transform = [c * sx, s * sy, ox, -s * sx, c * sy, oy, 0, 0, 1];
      ref.texcoord = transform.texCoord ?? ref.texcoord;
    }
    if (ref.texcoord !== 0 && ref.texcoord !== 1) ref.texcoord = 0;
    return ref;
  }

  // the image decoded by the browser, as stored (no colour conversion, no premultiplication)
  async image(index, where) {
    this.images = this.images || {};
    if (!this.images[index]) {
      const image = this.item('images', index, where);
      let bytes;
      if (image.bufferView !== undefined) {
        const { data, offset, length } = this.viewBytes(image.bufferView, `image ${index}`);
        bytes = data.subarray(offset, offset + length);
      } else if (image.uri) {
        bytes = await this.fetchURI(image.uri);
      } else {
        throw this.error(say('image_no_source', { index }));
      }
      this.images[index] = isKtx2(bytes) ? decodeKtx2(bytes, this.name, `${this.name}: ${where}: image ${index}`) : createImageBitmap(new Blob([bytes], image.mimeType ? { type: image.mimeType } : {}),
                                             { colorSpaceConversion: 'none', premultiplyAlpha: 'none' })
        .catch(() => { throw this.error(say('image_undecodable', { where, index })); });
    }
    return this.images[index];
  }
}

// a name as Python's repr quotes it (the importer's messages name materials so)
const pyRepr = text => (text.includes("'") && !text.includes('"') ? `"${text}"` : `'${text.replace(/\\/g, '\\\\').replace(/'/g, "\\'")}'`);

export const targetCount = mesh => Math.max(0, ...(mesh.primitives || []).map(p => (p.targets || []).length));

function defaultMaterial() {
  return { name: 'glTF default material', base_color: [1, 1, 1, 1], metallic: 1, roughness: 1, alpha_mode: 'OPAQUE',
           alpha_cutoff: 0.5, double_sided: false, normal_scale: 1, occlusion_strength: 1, emissive: [0, 0, 0],
           emissive_strength: 1, unlit: false, extensions: {}, layer_textures: {}, where: "material 'glTF default material'", base_color_texture: null, metallic_roughness_texture: null,
           normal_texture: null, occlusion_texture: null, emissive_texture: null };
}

// 4x4 matrices row by row (M[row][column]), float64, as numpy holds them in gltf_nodes.py
const IDENTITY = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];

// a volume's thickness under its node (bumpkit/mesh/gltf_volume_scale.py): a copy of the
// material with thickness_scale s = the mean length of the world matrix's first three
// columns (m row by row), appended once per (material, s); materialLayers multiplies by it
export function scaledVolume(materials, index, m, made) {
  const s = [0, 1, 2].reduce((sum, c) => sum + Math.hypot(m[c], m[4 + c], m[8 + c]), 0) / 3;
  if (!((materials[index].extensions?.KHR_materials_volume?.thicknessFactor ?? 0) > 0) || Math.abs(s - 1) < 1e-12) return index;
  const key = `${index} ${s}`;
  if (!made.has(key)) made.set(key, materials.push({ ...materials[index], thickness_scale: s }) - 1);
  return made.get(key);
}
export function mul(a, b) {
  const c = new Array(16).fill(0);
  for (let r = 0; r < 4; r++) for (let k = 0; k < 4; k++) for (let i = 0; i < 4; i++) c[r * 4 + k] += a[r * 4 + i] * b[i * 4 + k];
  return c;
}
export const det3 = m => m[0] * (m[5] * m[10] - m[6] * m[9]) - m[1] * (m[4] * m[10] - m[6] * m[8]) + m[2] * (m[4] * m[9] - m[5] * m[8]);

// matrix (column-major in the file), else T · R · S, each of T, R, S the animation's
// (posed: path -> value) where it moves it, else the node's (gltf_nodes.local_matrix)
export function localMatrix(node, posed = {}) {
  const moved = Object.keys(posed).some(path => path !== 'weights');
  if (node.matrix && !moved) return [0, 1, 2, 3].flatMap(r => [0, 1, 2, 3].map(c => node.matrix[c * 4 + r]));
  const scale = posed.scale ?? node.scale, rotation = posed.rotation ?? node.rotation, translation = posed.translation ?? node.translation;
  let out = IDENTITY;
  if (scale) out = mul([scale[0], 0, 0, 0, 0, scale[1], 0, 0, 0, 0, scale[2], 0, 0, 0, 0, 1], out);
  if (rotation) {
    const n = Math.hypot(...rotation) || 1;
    const [x, y, z, w] = rotation.map(v => v / n);
    out = mul([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w), 0,
               2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w), 0,
               2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y), 0, 0, 0, 0, 1], out);
  }
  if (translation) out = mul([1, 0, 0, translation[0], 0, 1, 0, translation[1], 0, 0, 1, translation[2], 0, 0, 0, 1], out);
  return out;
}

// the mesh moved by its node's world matrix M: positions by M, normals by (M⁻¹)ᵀ, tangents'
// xyz by M (renormalised), winding and tangent w flipped where det M < 0 (gltf_nodes.to_world)
function toWorld(mesh, m) {
  if (m.every((v, i) => v === IDENTITY[i])) return mesh;
  const l = [m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]], d = det3(m);
  // (M⁻¹)ᵀ of the 3x3 part: its cofactors over the determinant
  const n = [l[4] * l[8] - l[5] * l[7], l[5] * l[6] - l[3] * l[8], l[3] * l[7] - l[4] * l[6],
             l[2] * l[7] - l[1] * l[8], l[0] * l[8] - l[2] * l[6], l[1] * l[6] - l[0] * l[7],
             l[1] * l[5] - l[2] * l[4], l[2] * l[3] - l[0] * l[5], l[0] * l[4] - l[1] * l[3]].map(v => v / d);
  const apply = (array, width, a, t, unit) => {
    const out = new Float32Array(array.length);
    for (let i = 0; i < array.length / width; i++) {
      const v = [0, 1, 2].map(c => array[i * width + c]);
      let r = [0, 1, 2].map(row => a[row * 3] * v[0] + a[row * 3 + 1] * v[1] + a[row * 3 + 2] * v[2] + (t ? t[row] : 0));
      if (unit) { const length = Math.max(Math.hypot(...r), 1e-30); r = r.map(x => x / length); }
      out.set(r, i * width);
      if (width === 4) out[i * width + 3] = d < 0 ? -array[i * width + 3] : array[i * width + 3];
    }
    return out;
  };
  const out = { ...mesh, positions: apply(mesh.positions, 3, l, [m[3], m[7], m[11]], false), normals: apply(mesh.normals, 3, n, null, true) };
  if (mesh.tangents) out.tangents = apply(mesh.tangents, 4, l, null, true);
  if (d < 0) {
    out.indices = Uint32Array.from(mesh.indices);
    for (let t = 0; t < out.indices.length; t += 3) [out.indices[t + 1], out.indices[t + 2]] = [mesh.indices[t + 2], mesh.indices[t + 1]];
  }
  return out;
}
