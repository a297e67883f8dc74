// A glTF model (gltf_read.js) as a frame draw.js draws, as bumpkit render --mesh FILE
// draws it (bumpkit/scenes/model_scene.py, framing.py): each mesh with its material's
// program, the first one the scene's own object and the others static objects, lit by
// glTF's core with the default environment, framed by the file's first camera or the
// three-quarter orbit. Which defines a primitive's program has, and the program texts,
// come from the site (gltf/materials.json, bumpkit/web/gltf_programs.py, learnt from the
// Python rules); what is read off the file here is which of those properties it has.
import { fetchBytes, fetchJSON } from './data.js';
import { activeUniforms, program, texture } from './draw.js';
import { behindTexture } from './gltf_behind.js';
import { layerTextures, withLayerTextures } from './gltf_layers.js';
import { convertSpecularGlossiness } from './gltf_specgloss.js';
import { generateTangents } from './gltf_tangents.js';
import { lookAt } from './matrices.js';
import { withProducts } from './query.js';
import { say } from './words.js';

let DATA = null;
export function gltfData() {
  DATA = DATA || fetchJSON('gltf/materials.json').then(async data => {
    // each program's stages as [head, tail]: indices into the texts the programs share (gltf_programs.programs)
    const { texts, programs } = JSON.parse(new TextDecoder().decode(await fetchBytes(data.programs)));
    const stage = pair => pair.map(i => texts[i]);
    return { ...data, programs: Object.fromEntries(Object.entries(programs).map(
      ([key, p]) => [key, { ...p, vertex: stage(p.vertex), fragment: stage(p.fragment) }])) };
  });
  return DATA;
}

const glows = m => Boolean(m.emissive_texture) || m.emissive.some(c => c !== 0);

// the material's extension layers (gltf_material_extensions.apply_material_extensions's
// factors, data.layers from Python): each extension's properties checked against their
// ranges (or the few values a schema allows beside them), the others the defaults (an open end, a clear volume's distance: infinity)
export function materialLayers(data, material) {
  const open = v => (v === null ? Infinity : v);
  const layers = Object.fromEntries(Object.entries(data.layers.defaults).map(([k, v]) => [k, Array.isArray(v) ? v : open(v)]));
  for (const [name, props] of Object.entries(data.layers.extensions)) {
    const extension = material.extensions[name];
    if (!extension || typeof extension !== 'object' || Array.isArray(extension)) continue;
    for (const [prop, [field, components, low, high, also]] of Object.entries(props)) {
      if (!(prop in extension)) continue;
      const items = components > 1 ? extension[prop] : [extension[prop]];
      const fine = Array.isArray(items) && items.length === components &&
        items.every(v => typeof v === 'number' && ((v >= low && v <= open(high)) || also.includes(v)));
      if (!fine) {
        const span = components > 1 ? say('numbers', { count: components }) : say('a_number');
        throw new Error(say('layer_range', { where: material.where, property: `${name}.${prop}`, span, low,
                                             high: high === null ? 'inf' : high }));
      }
      layers[field] = components > 1 ? items : items[0];
    }
  }
  layers.thickness *= material.thickness_scale ?? 1;  // its node's scale (gltf_read.js scaledVolume)
  return { ...layers, ...material.specular_layer };  // specular-glossiness's F0 (gltf_specgloss.js)
}

// MaterialLayers.features's rule: which layers differ from nothing added (the specular one
// also where only its textures do: material_layer_features), then the textures each layer
// drawn has (the properties of gltf_programs.MAP_UNDER, data.features' under and fields)
function layerProperties(data, layers, material) {
  const differs = name => JSON.stringify(layers[name]) !== JSON.stringify(data.layers.defaults[name]);
  const textured = p => data.features[p].fields.some(f => material[f]);
  const has = { specular: ['ior', 'specular', 'specular_color'].some(differs) || textured('specular_map'),
                clearcoat: layers.clearcoat > 0, sheen: layers.sheen_color.some(c => c !== 0),
                transmission: layers.transmission > 0, volume: layers.transmission > 0 && layers.thickness > 0 };
  for (const [p, { under }] of Object.entries(data.features)) if (under) has[p] = has[under] && textured(p);
  return has;
}

// the first of the fields the material has a texture in (a packed kind's: any of its own)
const firstRef = (material, fields) => fields.map(f => material[f]).find(Boolean) || null;

// the properties of gltf_programs.py's MATERIAL_PROPERTIES and MESH_PROPERTIES a primitive has
export function properties(data, material, mesh) {
  const layers = layerProperties(data, materialLayers(data, material), material);
  if (material.unlit) for (const p of Object.keys(layers)) layers[p] = false;  // unlit: no layers
  const has = { ...layers,
    'alpha_mode=MASK': material.alpha_mode === 'MASK', 'alpha_mode=BLEND': material.alpha_mode === 'BLEND',
    occlusion: Boolean(material.occlusion_texture), emission: glows(material), unlit: material.unlit,
    normal_map: Boolean(material.normal_texture), double_sided: material.double_sided,
    uv_transforms: Object.values(data.uv_fields).map(f => firstRef(material, f)).some(r => r && (r.texcoord !== 0 || r.uv_transform)),
    tangents: Boolean(mesh.tangents), vertex_colors: Boolean(mesh.colors), texcoord_1: Boolean(mesh.uvs1),
  };
  const unknown = Object.keys(data.features).filter(p => !(p in has));
  if (unknown.length) throw new Error(say('site_properties', { properties: unknown.join(', ') }));
  return Object.keys(data.features).filter(p => has[p]);
}

// the program of a primitive with these properties: the site's text for its chunk list,
// the define block of the plain probe's defines changed by each property's; a mesh posed in
// the vertex stage adds its deformation's (gltf_pose.js: its properties' defines, those
// that take the mesh's numbers given them; gltf_programs.deformation_features)
// a scene lit by lightCount lights of its file adds their defines (gltf_programs.light_features);
// extra: defines of the renderer's own (linear_output: the objects behind a transmissive one)
export function programFor(data, props, deformation = null, lightCount = 0, extra = {}) {
  const defines = { ...data.base_defines };
  for (const p of props) for (const name of data.features[p].drop) delete defines[name];
  for (const p of props) Object.assign(defines, data.features[p].defines);
  for (const p of deformation ? deformation.props : []) {
    const { defines: own, counts } = data.deformation_features[p];
    Object.assign(defines, own);
    for (const [name, number] of Object.entries(counts)) defines[name] = deformation.numbers[number];
  }
  if (lightCount) {
    Object.assign(defines, data.light_features.defines);
    for (const name of Object.keys(data.light_features.counts)) defines[name] = lightCount;
  }
  Object.assign(defines, extra);
  // the text: the chunk list's, and the class of the properties that change it otherwise (gltf_programs.text_key)
  const deformed = (deformation ? deformation.props : []).some(p => data.deformation_features[p].deformed);
  const maps = props.some(p => data.features[p].under) ? [data.layer_maps] : [];  // any layer texture: one text
  const texts = [...props.filter(p => data.features[p].text && !data.features[p].under).sort(), ...maps, ...(deformed ? [data.deformed] : []),
                 ...(lightCount ? [data.lit] : [])].join(',');
  const key = `${props.filter(p => data.features[p].chunks.length).sort().join(',') || 'plain'}#${data.text_classes[texts]}`;
  const source = data.programs[key];
  const block = Object.keys(defines).sort().map(name => `#define ${name} ${defines[name]}`).join('\n');
  const join = ([head, tail]) => [head, ...(block ? [block] : []), tail].join('\n');
  return { vertex: join(source.vertex), fragment: join(source.fragment), defaults: source.defaults, key, defines };
}

// model_scene.material_params for a glTF material: the factors, clamped to the parameters' ranges
export function materialUniforms(data, material) {
  const clamp = (v, lo, hi) => Math.min(Math.max(v, lo), hi);
  const coverage = material.alpha_mode === 'OPAQUE' ? 1 : material.base_color[3];
  const r = Math.max(material.roughness * material.roughness, 1e-6) ** 2;  // pbr.roughness_to_shininess
  const out = { ...data.uniforms, kspec: [1, 1, 1, 1], kshi: clamp(clamp(2 / r - 2, 1, 1024), 1, 1024),
                base_color_factor: [...material.base_color.slice(0, 3), coverage].map(c => clamp(c, 0, 1)),
                metallic: material.metallic, roughness: material.roughness };
  if (material.occlusion_texture) out.occlusion_strength = clamp(material.occlusion_strength, 0, 1);
  if (glows(material)) out.emissive_factor = material.emissive.map(c => Math.min(c * material.emissive_strength, data.emissive_maximum));
  if (material.alpha_mode === 'MASK') out.alpha_threshold = material.alpha_cutoff;
  if (material.normal_texture) out.normal_scale = material.normal_scale;
  if (!material.unlit) {  // material_layers.layer_values: each layer's uniforms clamped to their ranges
    const layers = materialLayers(data, material), has = layerProperties(data, layers, material);
    const defines = new Set(Object.keys(has).filter(p => has[p]).flatMap(p => Object.keys(data.features[p].defines)));
    for (const [define, uniforms] of Object.entries(data.layers.uniforms)) {
      if (!defines.has(define)) continue;
      for (const [name, field, low, high, components] of uniforms) {
        const one = v => (Number.isFinite(v) ? clamp(v, low, high) : high);
        out[name] = components > 1 ? layers[field].map(one) : one(layers[field]);
      }
    }
    const coat = data.layers.coat_normal_scale;  // material_layers.layer_map_values
    if (defines.has(coat.define)) out[coat.name] = clamp(material[coat.field].scale, coat.low, coat.high);
  }
  for (const [sampler, fields] of Object.entries(data.uv_fields)) {  // model_scene.texture_uv_matrices, column-major
    const ref = firstRef(material, fields);
    if (!ref || (ref.texcoord === 0 && !ref.uv_transform)) continue;
    const t = ref.uv_transform || [1, 0, 0, 0, 1, 0, 0, 0, 1], zero = new Array(9).fill(0);
    const columns = [0, 3, 6, 1, 4, 7, 2, 5, 8].map(i => t[i]);
    out[`${sampler}_uv0`] = ref.texcoord === 0 ? columns : zero;
    out[`${sampler}_uv1`] = ref.texcoord === 1 ? columns : zero;
  }
  return withProducts(data, out);
}

// framing.model_camera without a request: the file's first perspective camera, else the
// orbit from azimuth 30, elevation 20 at the distance that shows the bounds (frame_bounds)
export function modelCamera(data, model, aspect) {  // model: its meshes in world space
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  for (const mesh of model.meshes) {
    for (let i = 0; i < mesh.positions.length; i++) {
      lo[i % 3] = Math.min(lo[i % 3], mesh.positions[i]);
      hi[i % 3] = Math.max(hi[i % 3], mesh.positions[i]);
    }
  }
  const corners = [0, 1, 2, 3, 4, 5, 6, 7].map(k => [k & 4 ? hi[0] : lo[0], k & 2 ? hi[1] : lo[1], k & 1 ? hi[2] : lo[2]]);
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const file = model.cameras.find(c => c.kind === 'perspective');
  if (file) {
    const w = file.world, eye = [w[3], w[7], w[11]];
    const unit = v => v.map(x => x / Math.hypot(...v));
    const forward = unit([-w[2], -w[6], -w[10]]), up = unit([w[1], w[5], w[9]]);
    const reach = Math.max(...corners.map(c => Math.hypot(...c.map((v, i) => v - eye[i]))));
    return { eye, target: eye.map((v, i) => v + forward[i]), up, orbit_up: up, fovy: file.yfov, near: file.znear,
             far: file.zfar ?? Math.max(reach * 1.05, file.znear * 10) };
  }
  const { azimuth, elevation, fovy, margin } = data.framing;
  const a = azimuth * Math.PI / 180, e = elevation * Math.PI / 180;
  const direction = [Math.cos(e) * Math.sin(a), Math.sin(e), Math.cos(e) * Math.cos(a)];
  const up = [-Math.sin(e) * Math.sin(a), Math.cos(e), -Math.sin(e) * Math.cos(a)];
  const side = [-(direction[1] * up[2] - direction[2] * up[1]), -(direction[2] * up[0] - direction[0] * up[2]),
                -(direction[0] * up[1] - direction[1] * up[0])];
  const centre = lo.map((v, i) => (v + hi[i]) / 2);
  const tanY = Math.tan(fovy / 2) / margin, tanX = tanY * aspect;
  const needed = corners.map(c => c.map((v, i) => v - centre[i]))
    .map(c => dot(c, direction) + Math.max(Math.abs(dot(c, side)) / tanX, Math.abs(dot(c, up)) / tanY));
  const radius = Math.hypot(...hi.map((v, i) => v - lo[i])) / 2;
  const d = Math.max(Math.max(...needed), 1e-3 * Math.max(1, radius));
  // the orbit's up is the view's (native's first frame); dragging turns about the world's +y
  // as the orbit's azimuth does, so the picture keeps no roll (lookAt with +y gives the same
  // view at this eye)
  return { eye: centre.map((v, i) => v + d * direction[i]), target: centre, up, orbit_up: [0, 1, 0], fovy,
           near: Math.max(d - 1.01 * radius, d * 1e-3), far: d + 1.01 * radius + 1e-6 * Math.max(d, 1) };
}

// a material's image on the GPU with the sampling state the native renderer gives its kind
function imageTexture(gl, data, sampler, ref, bitmap) {
  const state = data.sampling[sampler];
  const tex = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, tex);
  gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
  gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
  gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
  const srgb = data.srgb_samplers.includes(sampler) && ref.srgb, made = ref.texels;  // texels made here (gltf_specgloss.js)
  // a map of a kind the file samples (model_scene.file_sampled) as its texture's sampler says, the
  // others as the native renderer's state for their kind
  const own = data.file_sampled.includes(sampler);
  const [min, mag] = own ? [ref.min_filter.toUpperCase(), ref.mag_filter.toUpperCase()] : [state.min, state.mag];
  const mipmaps = min.includes('MIPMAP');
  // half floats (native's) filter in every WebGL2; making their mipmaps needs them colour-renderable
  // (EXT_color_buffer_float). Without it the made texels' 8-bit form (made.bytes), as a file's
  // 8-bit texels are drawn: sRGB-encoded colour decoded by the sampler
  if (made && made.float && (!mipmaps || gl.getExtension('EXT_color_buffer_float'))) {
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA16F, made.width, made.height, 0, gl.RGBA, gl.FLOAT, made.data);
  } else if (made) {
    gl.texImage2D(gl.TEXTURE_2D, 0, srgb ? gl.SRGB8_ALPHA8 : gl.RGBA8, made.width, made.height, 0, gl.RGBA,
                  gl.UNSIGNED_BYTE, made.float ? made.bytes : made.data);
  } else {
    gl.texImage2D(gl.TEXTURE_2D, 0, srgb ? gl.SRGB8_ALPHA8 : gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, bitmap);
  }
  if (mipmaps) gl.generateMipmap(gl.TEXTURE_2D);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl[min]);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl[mag]);
  const wraps = { repeat: gl.REPEAT, clamp: gl.CLAMP_TO_EDGE, mirror: gl.MIRRORED_REPEAT };
  const [s, t] = own ? [ref.wrap_s, ref.wrap_t] : state.repeat.map(r => (r ? 'repeat' : 'clamp'));
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, wraps[s]);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, wraps[t]);
  return { target: gl.TEXTURE_2D, tex };
}

function vertexArray(gl, p, mesh) {
  const vao = gl.createVertexArray();
  gl.bindVertexArray(vao);
  for (const [name, array, width] of [['pv', mesh.positions, 3], ['nv', mesh.normals, 3], ['tv', mesh.uvs, 2],
                                      ['tangent', mesh.tangents, 4], ['cv', mesh.colors, 4], ['tv1', mesh.uvs1, 2],
                                      ...(mesh.deformation ? mesh.deformation.attributes : [])]) {
    const location = gl.getAttribLocation(p, name);
    if (!array || location < 0) continue;
    gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
    gl.bufferData(gl.ARRAY_BUFFER, array, gl.STATIC_DRAW);
    gl.enableVertexAttribArray(location);
    gl.vertexAttribPointer(location, width, gl.FLOAT, false, 0, 0);
  }
  gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, gl.createBuffer());
  gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, mesh.indices, gl.STATIC_DRAW);
  gl.bindVertexArray(null);
  return vao;
}

// MaterialDesc.vertex_alpha: COLOR_0's alpha is coverage, 1 for OPAQUE
function vertexColours(mesh, material) {
  if (!mesh.colors || material.alpha_mode !== 'OPAQUE') return mesh;
  const colors = Float32Array.from(mesh.colors);
  for (let i = 3; i < colors.length; i += 4) colors[i] = 1;
  return { ...mesh, colors };
}

// the frame (draw.js's fields) and the GPU states of its objects: the extras first, the
// first mesh last and "main", as scene_data.frame_data lists a scene's draws; framed on
// framed's meshes (model's where they are in world space; a model posed in the vertex
// stage is framed on its pose at the time drawn, as bumpkit render frames it)
export async function prepareModel(gl, data, model, aspect, framed = model) {
  const camera = modelCamera(data, framed, aspect);
  const frame = { view: lookAt(camera.eye, camera.target, camera.up), camera, base_model: null, spin_rate: 0,
                  cycle_seconds: data.cycle_seconds, clear_color: data.clear_color, passes: false, samples: 0,
                  products: data.products, technique: `material:${model.materials[model.meshes[0].material].name}` };
  const environment = {};
  for (const [name, info] of Object.entries(data.environment.samplers)) {
    environment[name] = [info.unit, await texture(gl, info, Promise.all((info.faces || info.levels).map(fetchBytes)))];
  }
  const standIns = {};
  for (const [name, info] of Object.entries(data.samplers)) {
    standIns[name] = await texture(gl, info, Promise.all(info.levels.map(fetchBytes)));
  }
  const textures = new Map();  // one texture per (sampler, image)
  const states = [], sources = [];
  const materials = await Promise.all(model.materials.map(async m => withLayerTextures(data, await convertSpecularGlossiness(gl, data, m))));
  const packed = new Map();
  for (const [k, { material: index, ...raw }] of model.meshes.entries()) {
    const material = materials[index];
    if (!packed.has(index)) packed.set(index, await layerTextures(gl, data, material));
    // the coat's normal texture needs a tangent frame too, made once placed (model_scene.drawn_meshes)
    const coated = material[data.layers.coat_normal_scale.field] && !raw.tangents && raw.hasUvs;
    const mesh = vertexColours(coated ? generateTangents(raw) : raw, material);
    const props = properties(data, material, mesh);
    const source = programFor(data, props, mesh.deformation, framed.lights.length);
    const p = program(gl, source);
    const uniforms = activeUniforms(gl, p);
    const units = [];
    for (const [sampler, unit] of Object.entries(data.sampler_units)) {
      if (!uniforms[sampler]) continue;
      const ref = material[data.sampler_fields[sampler]];
      let t = packed.get(index)[sampler] || standIns[sampler];
      if (ref && !packed.get(index)[sampler]) {
        // a texture per image, sampler and sampling state: materials share images with other samplers
        if (!textures.has(ref.image)) textures.set(ref.image, new Map());
        const own = textures.get(ref.image), key = [sampler, ref.wrap_s, ref.wrap_t, ref.mag_filter, ref.srgb].join();
        if (!own.has(key)) own.set(key, imageTexture(gl, data, sampler, ref, await ref.image));
        t = own.get(key);
      }
      if (!t) throw new Error(say('site_texture', { name: model.name, sampler }));
      units.push([sampler, unit, t]);
    }
    for (const [name, [unit, t]] of Object.entries(environment)) if (uniforms[name]) units.push([name, unit, t]);
    for (const [name, info] of Object.entries(data.samplers)) {  // the renderer's stand-ins (scene_behind: nothing behind)
      if (uniforms[name] && !(name in data.sampler_units)) units.push([name, info.unit, standIns[name]]);
    }
    const item = { main: k === 0, program: source, model: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1],
                   uniforms: materialUniforms(data, material), blend: material.alpha_mode === 'BLEND' ? 'alpha' : 'opaque',
                   double_sided: material.double_sided, mesh: { count: mesh.indices.length },
                   environment: { sh_irradiance: data.environment.sh_irradiance, environment_levels: data.environment.environment_levels } };
    states.push({ item, program: p, vao: vertexArray(gl, p, mesh), uniforms, units });
    sources.push({ props, mesh });
  }
  // the scene behind the transmissive objects (gltf_behind.js): the other opaque ones again, in linear light
  const reading = states.filter(s => s.uniforms.scene_behind);
  if (reading.length) {
    const behind = { texture: behindTexture(gl), reading, states: [] };
    for (const s of reading) s.units = s.units.map(([name, unit, t]) => [name, unit, name === 'scene_behind' ? behind.texture : t]);
    states.forEach((s, k) => {
      if (s.item.blend !== 'opaque' || s.uniforms.scene_behind) return;
      const source = programFor(data, sources[k].props, sources[k].mesh.deformation, framed.lights.length, data.linear_output);
      const p = program(gl, source);
      behind.states.push({ ...s, item: { ...s.item, program: source }, program: p, uniforms: activeUniforms(gl, p),
                           vao: vertexArray(gl, p, sources[k].mesh) });
    });
    frame.behind = behind;
  }
  states.push(states.shift());
  return { frame, states, values: states[states.length - 1].item.uniforms };
}
