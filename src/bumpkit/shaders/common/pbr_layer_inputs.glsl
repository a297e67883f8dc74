// The factors of glTF's material-extension layers (docs/reference/lighting.md#material-extensions),
// each declared only where its define is (a material without a layer compiles as before);
// bumpkit.techniques.material_layers holds them as parameters, bumpkit.mesh.material_layers
// reads them from the file. Read by the glTF core (common/pbr.glsl, common/pbr_layers.glsl)
// and, for the dielectric's F0, by chunks/gltf_material.frag.glsl under either core.
//   MATERIAL_SPECULAR (KHR_materials_ior, KHR_materials_specular):
//     F0 = min(((ior - 1) / (ior + 1))^2 specular_color_factor, 1), the Fresnel term weighed
//     by w = mix(specular_weight, 1, metallic) (metals keep their own reflectance)
#ifdef MATERIAL_SPECULAR
uniform float ior;
uniform float specular_weight;
uniform vec3 specular_color_factor;
#endif
#ifdef MATERIAL_CLEARCOAT
uniform float clearcoat_factor;
uniform float clearcoat_roughness_factor;
// the coat's normal, eye space: the surface's own (not the base's normal map), or its own
// normal texture's (common/shading_frame.glsl sets it before shading)
vec3 pbr_coat_normal = vec3(0.0, 0.0, 1.0);
#endif
#ifdef MATERIAL_CLEARCOAT_NORMAL_MAP
uniform float clearcoat_normal_scale;
#endif
#ifdef MATERIAL_SHEEN
uniform vec3 sheen_color_factor;
uniform float sheen_roughness_factor;
#endif
#ifdef MATERIAL_TRANSMISSION
uniform float transmission_factor;
// where the scene behind is read: gl_FragCoord.xy and the eye-space point (common/shading_frame.glsl)
vec2 pbr_fragment_xy = vec2(0.0);
vec3 pbr_surface_eye = vec3(0.0);
#endif
#ifdef MATERIAL_VOLUME
uniform mat4 eye_to_clip;  // the camera's projection: a volume's exit point is projected
uniform float thickness_factor;
uniform float attenuation_distance;
uniform vec3 attenuation_color;
#endif

// The layers' textures, each factor x texel (the texels their layers' fills without the
// texture: the factors as they are). Two 2D texture arrays hold them all
// (bumpkit.map_kinds.TEXTURE_UNITS; bumpkit.scenes.layer_maps packs them): layer_map
// (unit 14) and layer_color_map (unit 15), whose layer indices and channels
// (LAYER_MAP_COAT, CLEARCOAT_TEXEL, ...) are made from the map kinds' records
// (common/layer_arrays.glsl). Read once per pixel into <sampler>_texels by
// chunks/gltf_material.frag.glsl, before anything is lit.
#if defined(MATERIAL_SPECULAR_MAP) || defined(MATERIAL_CLEARCOAT_MAP) || defined(MATERIAL_CLEARCOAT_NORMAL_MAP) || defined(MATERIAL_SHEEN_MAP) || defined(MATERIAL_TRANSMISSION_MAP) || defined(MATERIAL_VOLUME_MAP)
#include "common/layer_arrays.glsl"
#endif

#ifdef MATERIAL_SPECULAR
vec3 layer_specular_color()
{
#ifdef MATERIAL_SPECULAR_MAP
    return specular_color_factor * SPECULAR_COLOR_TEXEL;
#else
    return specular_color_factor;
#endif
}

vec3 layer_dielectric_f0()
{
    float f = (ior - 1.0) / (ior + 1.0);
    return min(f * f * layer_specular_color(), vec3(1.0));
}

float layer_specular()
{
#ifdef MATERIAL_SPECULAR_MAP
    return specular_weight * SPECULAR_WEIGHT_TEXEL;
#else
    return specular_weight;
#endif
}

float layer_specular_weight(float metallic_share)
{
    return mix(layer_specular(), 1.0, metallic_share);
}
#endif

#ifdef MATERIAL_CLEARCOAT
float layer_clearcoat()
{
#ifdef MATERIAL_CLEARCOAT_MAP
    return clearcoat_factor * CLEARCOAT_TEXEL;
#else
    return clearcoat_factor;
#endif
}

float layer_clearcoat_roughness()
{
#ifdef MATERIAL_CLEARCOAT_MAP
    return clearcoat_roughness_factor * CLEARCOAT_ROUGHNESS_TEXEL;
#else
    return clearcoat_roughness_factor;
#endif
}

// The coat's normal in tangent space (KHR_materials_clearcoat; glTF's normalTexture rule):
// normalize((2 texel - 1) (scale, scale, 1)), +Y up; the surface's own (0, 0, 1) without it.
vec3 layer_clearcoat_normal()
{
#ifdef MATERIAL_CLEARCOAT_NORMAL_MAP
    return normalize((2.0 * CLEARCOAT_NORMAL_TEXEL - 1.0) * vec3(clearcoat_normal_scale, clearcoat_normal_scale, 1.0));
#else
    return vec3(0.0, 0.0, 1.0);
#endif
}
#endif

#ifdef MATERIAL_SHEEN
vec3 layer_sheen_color()
{
#ifdef MATERIAL_SHEEN_MAP
    return sheen_color_factor * SHEEN_COLOR_TEXEL;
#else
    return sheen_color_factor;
#endif
}

float layer_sheen_roughness()
{
#ifdef MATERIAL_SHEEN_MAP
    return sheen_roughness_factor * SHEEN_ROUGHNESS_TEXEL;
#else
    return sheen_roughness_factor;
#endif
}
#endif

#ifdef MATERIAL_TRANSMISSION
float layer_transmission()
{
#ifdef MATERIAL_TRANSMISSION_MAP
    return transmission_factor * TRANSMISSION_TEXEL;
#else
    return transmission_factor;
#endif
}
#endif

#ifdef MATERIAL_VOLUME
float layer_thickness()
{
#ifdef MATERIAL_VOLUME_MAP
    return thickness_factor * THICKNESS_TEXEL;
#else
    return thickness_factor;
#endif
}
#endif
