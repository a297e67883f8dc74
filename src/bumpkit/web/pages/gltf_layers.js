// The glTF material extensions' textures packed into the two 2D texture arrays bumpkit's
// programs read them from (layer_map, layer_color_map), as bumpkit.scenes.layer_maps packs
// them for bumpkit render: the layout (which texture's channels go into which layer and
// channels, each layer's fill, which textures are sRGB colour) is the site's
// (gltf/materials.json layers.packed, bumpkit/web/gltf_layer_data.py, from the map kinds'
// records); every layer at the largest of the kind's textures' sizes, nearest texel
// (row i of H reads row floor(i h / H) of an image of h rows); colour decoded to linear as
// packed; float, uploaded as RGBA16F (native's format; arrayTexture) with the first texture's sampler.

const CHANNELS = 'rgba';

// bumpkit.maps.color_space.srgb_decode: c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055)^2.4
export const srgbDecode = c => (c <= 0.04045 ? c / 12.92 : ((Math.max(c, 0.04045) + 0.055) / 1.055) ** 2.4);

// bumpkit.maps.color_space.srgb_encode, clamped to [0, 1] first
export const srgbEncode = v => {
  const c = Math.min(Math.max(v, 0), 1);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * Math.max(c, 0.0031308) ** (1 / 2.4) - 0.055;
};

// numpy's round (half to even) of x >= 0
const roundEven = x => (x % 1 === 0.5 ? 2 * Math.round(x / 2) : Math.round(x));

// gl.textures.to_unorm8: round(clip(v, 0, 1) * 255), each value in float32 as numpy does
export const unorm8 = values => Uint8Array.from(values, v => roundEven(Math.fround(Math.min(Math.max(v, 0), 1) * 255)));

// the material with its layer textures under their MaterialDesc fields (the site's slots)
export function withLayerTextures(data, material) {
  const out = { ...material };
  for (const kind of data.layers.packed) {
    for (const [field, slot] of Object.entries(kind.slots)) out[field] = material.layer_textures?.[slot] || null;
  }
  return out;
}

// the kind's packed texels: images is field -> { width, height, texels: RGBA bytes, top row
// first } of the textures the material has; { width, height, layers, data: Float32Array
// (layers, H, W, 4) } or null where it has none
export function packLayers(kind, images) {
  const present = kind.fields.filter(f => images[f]);
  if (!present.length) return null;
  const width = Math.max(...present.map(f => images[f].width)), height = Math.max(...present.map(f => images[f].height));
  const out = new Float32Array(kind.layers.length * height * width * 4);
  kind.layers.forEach((layer, index) => {
    const base = index * height * width * 4;
    for (let t = 0; t < height * width; t++) out.set(layer.fill, base + t * 4);
    for (const [field, read, into] of layer.sources) {
      const image = images[field];
      if (!image?.texels) continue;
      const colour = kind.colour_fields.includes(field);
      for (let y = 0; y < height; y++) {
        const row = Math.floor(y * image.height / height);
        for (let x = 0; x < width; x++) {
          const from = (row * image.width + Math.floor(x * image.width / width)) * 4, to = base + (y * width + x) * 4;
          for (let k = 0; k < read.length; k++) {
            const channel = CHANNELS.indexOf(read[k]);
            const value = Math.fround(image.texels[from + channel] / 255);
            out[to + CHANNELS.indexOf(into[k])] = colour && channel < 3 ? srgbDecode(value) : value;
          }
        }
      }
    }
  });
  return { width, height, layers: kind.layers.length, data: out };
}

// an image's RGBA bytes as stored (top row first): drawn into a texture and read back, so
// that no canvas premultiplies or converts them
export function imageTexels(gl, bitmap) {
  const tex = gl.createTexture(), fbo = gl.createFramebuffer();
  gl.bindTexture(gl.TEXTURE_2D, tex);
  gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
  gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
  gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, bitmap);
  const before = gl.getParameter(gl.FRAMEBUFFER_BINDING);
  gl.bindFramebuffer(gl.FRAMEBUFFER, fbo);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, tex, 0);
  const texels = new Uint8Array(bitmap.width * bitmap.height * 4);
  gl.readPixels(0, 0, bitmap.width, bitmap.height, gl.RGBA, gl.UNSIGNED_BYTE, texels);
  gl.bindFramebuffer(gl.FRAMEBUFFER, before);
  gl.deleteFramebuffer(fbo);
  gl.deleteTexture(tex);
  return { width: bitmap.width, height: bitmap.height, texels };
}

// sampler -> { target, tex } of the packed kinds the material (withLayerTextures's) has
// textures for, each read with the sampler of its first texture (model_scene's rule)
export async function layerTextures(gl, data, material) {
  const out = {};
  for (const kind of data.layers.packed) {
    const images = {};
    for (const field of kind.fields) if (material[field]) images[field] = imageTexels(gl, await material[field].image);
    // without any: the stand-in, each layer its fill (MapKind.stand_in_array)
    const packed = packLayers(kind, images) || packLayers(kind, { [kind.fields[0]]: { width: 1, height: 1, texels: null } });
    const ref = material[kind.fields.find(f => material[f])] || STAND_IN;
    out[kind.sampler] = arrayTexture(gl, kind, packed, ref);
  }
  return out;
}

const STAND_IN = { min_filter: 'linear', mag_filter: 'linear', wrap_s: 'repeat', wrap_t: 'repeat' };

// the kind's packed texels as 8-bit ones, { format, bytes }: where every RGB channel its
// layers take from a texture is a colour texture's, sRGB-encoded (SRGB8_ALPHA8, the sampler
// decodes it), so that they are that texture's own bytes; else round(255 v) (RGBA8), the
// bytes of the linear textures' too. Only each layer's fill may round (0.5: 128 / 255)
export function eightBitLayers(kind, packed) {
  const colour = kind.colour_fields.length > 0 && kind.layers.every(layer => layer.sources.every(
    ([field, , into]) => kind.colour_fields.includes(field) || ![...into].some(c => c !== 'a')));
  const bytes = unorm8(colour ? packed.data.map((v, i) => (i % 4 < 3 ? srgbEncode(v) : v)) : packed.data);
  return { format: colour ? 'SRGB8_ALPHA8' : 'RGBA8', bytes };
}

function arrayTexture(gl, kind, packed, ref) {
  const tex = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D_ARRAY, tex);
  const min = ref.min_filter.toUpperCase(), mipmaps = min.includes('MIPMAP');
  // RGBA16F (native's) is filterable in WebGL2; generating its mipmaps needs it colour-renderable
  // (EXT_color_buffer_float). Without that, 8-bit texels (tests/web/test_playground_8bit_fallbacks.py)
  if (!mipmaps || gl.getExtension('EXT_color_buffer_float')) {
    gl.texImage3D(gl.TEXTURE_2D_ARRAY, 0, gl.RGBA16F, packed.width, packed.height, packed.layers, 0, gl.RGBA, gl.FLOAT, packed.data);
  } else {
    const { format, bytes } = eightBitLayers(kind, packed);
    gl.texImage3D(gl.TEXTURE_2D_ARRAY, 0, gl[format], packed.width, packed.height, packed.layers, 0, gl.RGBA, gl.UNSIGNED_BYTE, bytes);
  }
  if (mipmaps) gl.generateMipmap(gl.TEXTURE_2D_ARRAY);
  gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MIN_FILTER, gl[min]);
  gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_MAG_FILTER, gl[ref.mag_filter.toUpperCase()]);
  const wraps = { repeat: gl.REPEAT, clamp: gl.CLAMP_TO_EDGE, mirror: gl.MIRRORED_REPEAT };
  gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_WRAP_S, wraps[ref.wrap_s]);
  gl.texParameteri(gl.TEXTURE_2D_ARRAY, gl.TEXTURE_WRAP_T, wraps[ref.wrap_t]);
  return { target: gl.TEXTURE_2D_ARRAY, tex };
}
