// glTF's material inputs beyond the base colour (glTF 2.0 §3.9), for either lighting core:
//   metallic = metallic x texel.b, roughness = roughness x texel.g   (unit 8; white without a texture)
//   MATERIAL_OCCLUSION: occlusion = 1 + occlusion_strength (ao - 1), ao the texel's R (unit 11;
//     often the metallic-roughness image itself, one texture for both)
//   MATERIAL_SPECULAR (KHR_materials_ior, _specular): the dielectric's F0 is
//     min(((ior - 1) / (ior + 1))^2 specular colour, 1) instead of 0.04 (common/pbr_layer_inputs.glsl),
//     under the glTF core as k_spec = F0 / 0.04 (common/pbr.glsl scales 0.04 by it), under the
//     lecture's as K_spec's dielectric part, times the specular factor
//   the layers' textures (MATERIAL_*_MAP) are read here once, times their factors where the
//     layers are lit (common/pbr_layer_inputs.glsl)
//   MATERIAL_EMISSION: emission = emissive_factor x the texel (unit 12; the factor holds
//     glTF's emissiveFactor x KHR_materials_emissive_strength; the texel is decoded to linear
//     light by the sampler under the glTF core, read as stored under the lecture's)
// The glTF core (common/pbr.glsl) reads metallic and roughness as they are and lets the
// occlusion darken the environment's light. For the lecture's Blinn-Phong core they become
// its terms by bumpkit.mesh.pbr's rule, per pixel (docs/lecture/01-lighting.md):
//   K_diff = c (1 - m),   K_spec = 0.04 (1 - m) + c m,   K_shi = clamp(2 / r^4 - 2, 1, 1024)
// (the specular factor multiplies K_spec, so a glTF material's kspec is 1), and the
// occlusion scales the ambient term. The emission is added by either core.
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/samplers.glsl"
#include "common/texture_coordinates.glsl"
#if defined(MATERIAL_SPECULAR) || defined(MATERIAL_CLEARCOAT) || defined(MATERIAL_SHEEN) || defined(MATERIAL_TRANSMISSION)
#include "common/pbr_layer_inputs.glsl"
#endif

#ifdef MATERIAL_OCCLUSION
uniform float occlusion_strength;
#endif
#ifdef MATERIAL_EMISSION
uniform vec3 emissive_factor;
#endif

void apply_gltf_material(inout Surface s, ShadingFrame f)
{
    // the layers' textures (the arrays on units 14 and 15, common/pbr_layer_inputs.glsl), for
    // the lighting: each layer where a texture packed into it is drawn
#if defined(MATERIAL_CLEARCOAT_MAP) || defined(MATERIAL_TRANSMISSION_MAP) || defined(MATERIAL_VOLUME_MAP)
    layer_map_texels[LAYER_MAP_COAT] = texture(layer_map, vec3(LAYER_UV(s.uv), float(LAYER_MAP_COAT)));
#endif
#ifdef MATERIAL_CLEARCOAT_NORMAL_MAP
    layer_map_texels[LAYER_MAP_COAT_NORMAL] = texture(layer_map, vec3(LAYER_UV(s.uv), float(LAYER_MAP_COAT_NORMAL)));
#endif
#ifdef MATERIAL_SHEEN_MAP
    layer_color_map_texels[LAYER_COLOR_MAP_SHEEN] =
        texture(layer_color_map, vec3(LAYER_COLOR_UV(s.uv), float(LAYER_COLOR_MAP_SHEEN)));
#endif
#ifdef MATERIAL_SPECULAR_MAP
    layer_color_map_texels[LAYER_COLOR_MAP_SPECULAR] =
        texture(layer_color_map, vec3(LAYER_COLOR_UV(s.uv), float(LAYER_COLOR_MAP_SPECULAR)));
#endif
    vec4 texel = texture(metallic_roughness_map, METALLIC_ROUGHNESS_UV(s.uv));
    s.metallic = clamp(metallic * texel.b, 0.0, 1.0);
    s.roughness = clamp(roughness * texel.g, 0.0, 1.0);
#ifdef MATERIAL_OCCLUSION
    s.occlusion = 1.0 + occlusion_strength * (texture(occlusion_map, OCCLUSION_UV(s.uv)).r - 1.0);
#endif
#ifdef MATERIAL_EMISSION
    s.emission = emissive_factor * texture(emissive_map, EMISSIVE_UV(s.uv)).rgb;
#endif
#if defined(MATERIAL_SPECULAR) && defined(LIGHTING_PBR)
    s.specular.rgb = layer_dielectric_f0() / 0.04;
#endif
#ifndef LIGHTING_PBR
    float m = s.metallic;
    float alpha = max(s.roughness * s.roughness, 1e-6);  // as mesh/pbr.py clamps it
    float alpha2 = alpha * alpha;
#ifdef MATERIAL_SPECULAR
    s.specular = vec4(mix(layer_dielectric_f0() * layer_specular(), s.albedo.rgb, m), 1.0);
#else
    s.specular = vec4(mix(vec3(0.04), s.albedo.rgb, m), 1.0);
#endif
    s.albedo.rgb *= 1.0 - m;
    s.shininess = clamp(2.0 / alpha2 - 2.0, 1.0, 1024.0);
#endif
}
#define STAGE_MATERIAL apply_gltf_material
