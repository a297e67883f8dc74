// KHR_materials_pbrSpecularGlossiness in the metallic-roughness terms, as bumpkit's importer
// converts it (bumpkit/mesh/gltf_material_extensions.py's factors, bumpkit/mesh/
// specular_glossiness.py's textures, ported; tests/web/test_playground_gltf.py holds the
// texels to Python's): with the specular s = specularFactor x the texture's RGB (sRGB-
// decoded), the glossiness g = glossinessFactor x its A and the diffuse d,
//   c = d (1 - max(s)),  metallic 0,  roughness 1 - g,  F0 = s (the specular colour s / F0(ior))
// at ior, F0(ior) and the extension's name from the site (data.specular_glossiness).
import { imageTexels, srgbDecode, srgbEncode, unorm8 } from './gltf_layers.js';
import { say } from './words.js';

// (base colour texels, roughness texels) of converted_textures: diffuse (or null) and glossy
// are { width, height, texels: RGBA bytes }; the base sRGB-encoded RGBA float32 (alpha the
// diffuse's, 1 without it), the roughness RGBA float32 (1 - g in G, 1 elsewhere), both at
// the larger of the two sizes (nearest texel)
export function convertedTexels(diffuse, glossy, specularFactor, glossinessFactor) {
  const refs = [diffuse, glossy].filter(Boolean);
  const width = Math.max(...refs.map(r => r.width)), height = Math.max(...refs.map(r => r.height));
  const at = (image, x, y) => (Math.floor(y * image.height / height) * image.width + Math.floor(x * image.width / width)) * 4;
  const unit = (image, i) => Math.fround(image.texels[i] / 255);
  const base = new Float32Array(width * height * 4), roughness = new Float32Array(width * height * 4).fill(1);
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      const g = at(glossy, x, y), t = (y * width + x) * 4;
      const s = [0, 1, 2].map(c => Math.fround(Math.fround(srgbDecode(unit(glossy, g + c))) * Math.fround(specularFactor[c])));
      const keep = Math.fround(1 - Math.max(...s));
      const d = diffuse ? at(diffuse, x, y) : null;
      for (let c = 0; c < 3; c++) {
        const rgb = diffuse ? (diffuse.srgb ? Math.fround(srgbDecode(unit(diffuse, d + c))) : unit(diffuse, d + c)) : 1;
        base[t + c] = srgbEncode(Math.fround(rgb * keep));
      }
      base[t + 3] = diffuse ? unit(diffuse, d + 3) : 1;
      roughness[t + 1] = Math.fround(1 - Math.fround(Math.fround(glossinessFactor) * unit(glossy, g + 3)));
    }
  }
  return { base: { width, height, data: base }, roughness: { width, height, data: roughness } };
}

// the extension's factors, each checked as the importer checks them (in 0..1)
function factors(glossy, where, name) {
  const get = (prop, components, fallback) => {
    if (!(prop in glossy)) return fallback;
    const items = components > 1 ? glossy[prop] : [glossy[prop]];
    if (!Array.isArray(items) || items.length !== components || !items.every(v => typeof v === 'number' && v >= 0 && v <= 1)) {
      const span = components > 1 ? say('numbers', { count: components }) : say('a_number');
      throw new Error(say('layer_range', { where, property: `${name}.${prop}`, span, low: 0, high: 1 }));
    }
    return components > 1 ? items : items[0];
  };
  return { diffuse: get('diffuseFactor', 4, [1, 1, 1, 1]), specular: get('specularFactor', 3, [1, 1, 1]),
           glossiness: get('glossinessFactor', 1, 1) };
}

// the material (gltf_read.js's) as the importer converts it: factors, the specular layer's
// values (material.specular_layer, read by gltf_draw.js's materialLayers), the base colour,
// metallic-roughness and specular colour textures (converted texels: ref.texels); others as they are
export async function convertSpecularGlossiness(gl, data, material) {
  const { extension, ior, f0 } = data.specular_glossiness;
  const glossy = material.extensions[extension];
  if (!glossy || typeof glossy !== 'object') return material;
  const { diffuse, specular, glossiness } = factors(glossy, material.where, extension);
  const keep = 1 - Math.max(...specular);
  const out = { ...material, base_color: [...diffuse.slice(0, 3).map(c => c * keep), diffuse[3]], metallic: 0,
                roughness: 1 - glossiness, specular_layer: { ior, specular: 1, specular_color: specular.map(s => s / f0) } };
  const diffuseRef = material.layer_textures[`${extension}/diffuseTexture`] || null;
  const glossyRef = material.layer_textures[`${extension}/specularGlossinessTexture`] || null;
  if (diffuseRef) out.base_color_texture = { ...diffuseRef, srgb: true };
  if (glossyRef) {
    const texels = async ref => ref && { ...imageTexels(gl, await ref.image), srgb: true };
    const made = convertedTexels(await texels(diffuseRef), await texels(glossyRef), specular, glossiness);
    // the base colour decoded to linear light as the float path uploads it (RGBA16F), with its
    // sRGB-encoded 8-bit texels for a WebGL2 that cannot make half floats' mipmaps; the roughness as 8-bit texels
    const linear = made.base.data.map((v, i) => (i % 4 === 3 ? v : srgbDecode(v)));
    out.base_color = diffuse;
    out.roughness = 1;
    out.base_color_texture = { ...(diffuseRef || glossyRef), srgb: true,
                               texels: { width: made.base.width, height: made.base.height, float: true, data: linear,
                                         bytes: unorm8(made.base.data) } };
    out.metallic_roughness_texture = { ...glossyRef, srgb: false, texels: { ...made.roughness, float: false, data: unorm8(made.roughness.data) } };
    out.layer_textures = { ...material.layer_textures, [data.specular_glossiness.specular_slot]: { ...glossyRef, srgb: true } };
    for (const ref of [out.base_color_texture, out.metallic_roughness_texture]) ref.image = ref.texels;  // its own texture
  }
  return out;
}
