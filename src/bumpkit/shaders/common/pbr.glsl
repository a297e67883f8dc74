// glTF 2.0's metallic-roughness BRDF, the second lighting core beside the lecture's
// Blinn-Phong (common/lighting.glsl); docs/reference/lighting.md#lighting-cores. The glTF 2.0 specification,
// Appendix B, with base colour c, metallic m, perceptual roughness r, alpha = r^2 and unit
// n, l, v, h = normalize(l + v), every dot product clamped to [0, 1]:
//   c_diff = mix(c, 0, m)       f0 = mix(0.04 k_spec, c, m)   metals: no diffuse, tinted specular
//   F   = f0 + (1 - f0) (1 - v.h)^5                                         Schlick's Fresnel
//   D   = alpha^2 / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2)                      GGX (Trowbridge-Reitz)
//   Vis = 1 / (2 (n.l sqrt((n.v)^2 (1 - alpha^2) + alpha^2) + n.v sqrt((n.l)^2 (1 - alpha^2) + alpha^2)))
//                                     Smith's height-correlated G / (4 n.l n.v), 0 where the sum is 0
//   f   = (1 - F) c_diff / pi + F D Vis
// A directional light of irradiance E (light_intensity) from l reflects f E n.l, and with
// ENVIRONMENT_LIGHT the environment adds its share (pbr_environment, below). k_spec is
// the specular map's colour (1 without one; glTF materials have none), which scales the
// dielectric 4 %, as KHR_materials_specular's colour does. r is clamped to PBR_MIN_ROUGHNESS
// so that D stays finite on a perfect mirror. glTF's material extensions change the
// dielectric's F0 and Fresnel weight (MATERIAL_SPECULAR), take the transmitted share of the
// diffuse lobe (MATERIAL_TRANSMISSION) and lay sheen and clearcoat over the result
// (common/pbr_layers.glsl); without their defines none of it is compiled.
// Every light, the directional one and each of the file's (common/punctual_lights.glsl), is
// added to one PbrShares by pbr_add_light, base and layers alike, the environment once by
// pbr_add_environment; pbr_shares_color lays the layers over the sum. The layers weigh what
// lies below them by factors of n.v alone, so that gathering light by light is the same as
// layering each light: colour = sum over lights (base_i, layer_i) combined once.
#include "common/material.glsl"
#include "common/surface.glsl"
#if defined(MATERIAL_SPECULAR) || defined(MATERIAL_CLEARCOAT) || defined(MATERIAL_SHEEN) || defined(MATERIAL_TRANSMISSION)
#include "common/pbr_layer_inputs.glsl"
#endif
#ifdef ENVIRONMENT_LIGHT
#include "common/environment.glsl"
#endif

const float PBR_PI = 3.14159265358979;
const float PBR_DIELECTRIC_F0 = 0.04;
const float PBR_MIN_ROUGHNESS = 0.03;

float pbr_alpha(float perceptual_roughness)
{
    float r = clamp(perceptual_roughness, PBR_MIN_ROUGHNESS, 1.0);
    return r * r;
}

vec3 pbr_f0(Surface s)
{
    return mix(min(PBR_DIELECTRIC_F0 * s.specular.rgb, vec3(1.0)), s.albedo.rgb, s.metallic);
}

vec3 pbr_diffuse_color(Surface s)
{
#ifdef MATERIAL_TRANSMISSION
    // the share of the diffuse lobe that is not passed through (common/pbr_layers.glsl adds that)
    return s.albedo.rgb * (1.0 - s.metallic) * (1.0 - layer_transmission());
#else
    return s.albedo.rgb * (1.0 - s.metallic);
#endif
}

vec3 pbr_fresnel(vec3 f0, float vh)
{
    return f0 + (1.0 - f0) * pow(1.0 - vh, 5.0);
}

float pbr_distribution(float nh, float alpha)
{
    float a2 = alpha * alpha;
    float d = nh * nh * (a2 - 1.0) + 1.0;
    return a2 / (PBR_PI * d * d);
}

float pbr_visibility(float nl, float nv, float alpha)
{
    float a2 = alpha * alpha;
    float sum = nl * sqrt(nv * nv * (1.0 - a2) + a2) + nv * sqrt(nl * nl * (1.0 - a2) + a2);
    return sum > 0.0 ? 0.5 / sum : 0.0;
}

// The BRDF's two lobes for one light direction, times n.l: (1 - F) n.l / pi (multiply by
// c_diff) and F D Vis n.l.
void pbr_lobes(Surface s, vec3 n, vec3 l, vec3 v, out vec3 diffuse, out vec3 specular)
{
    vec3 h = normalize(l + v);
    float nl = clamp(dot(n, l), 0.0, 1.0);
    float nv = clamp(dot(n, v), 0.0, 1.0);
    float nh = clamp(dot(n, h), 0.0, 1.0);
    float vh = clamp(dot(v, h), 0.0, 1.0);
    float alpha = pbr_alpha(s.roughness);
    vec3 F = pbr_fresnel(pbr_f0(s), vh);
#ifdef MATERIAL_SPECULAR
    F *= layer_specular_weight(s.metallic);  // f = c_diff (1 - w F) / pi + w F D Vis
#endif
    diffuse = (1.0 - F) * nl / PBR_PI;
    specular = F * pbr_distribution(nh, alpha) * pbr_visibility(nl, nv, alpha) * nl;
}

// One light's share of the base, f E n.l for the irradiance E from l, in the shadow of
// the height field (s.light) and where highlights may be (s.specular_mask). n, l, v: unit,
// one space.
vec3 pbr_light(Surface s, vec3 n, vec3 l, vec3 v, vec3 irradiance)
{
    vec3 diffuse, specular;
    pbr_lobes(s, n, l, v, diffuse, specular);
    return irradiance * s.light * (diffuse * pbr_diffuse_color(s) + s.specular_mask * specular);
}

// The light gathered so far, before the layers lie over the base (pbr_shares_color).
struct PbrShares {
    vec3 base;     // the metallic-roughness BRDF's light
#if defined(MATERIAL_CLEARCOAT) || defined(MATERIAL_SHEEN) || defined(MATERIAL_TRANSMISSION)
    vec3 through;  // KHR_materials_transmission: what passes through, before its weights
    vec3 sheen;    // KHR_materials_sheen's lobe
    vec3 coat;     // KHR_materials_clearcoat's lobe, before the coat's weight
#endif
};

PbrShares pbr_no_light()
{
    PbrShares shares;
    shares.base = vec3(0.0);
#if defined(MATERIAL_CLEARCOAT) || defined(MATERIAL_SHEEN) || defined(MATERIAL_TRANSMISSION)
    shares.through = vec3(0.0);
    shares.sheen = vec3(0.0);
    shares.coat = vec3(0.0);
#endif
    return shares;
}

#if defined(MATERIAL_CLEARCOAT) || defined(MATERIAL_SHEEN) || defined(MATERIAL_TRANSMISSION)
#include "common/pbr_layers.glsl"
#endif

// Adds one light of irradiance E from l, to the base and to every layer.
void pbr_add_light(inout PbrShares shares, Surface s, vec3 n, vec3 l, vec3 v, vec3 irradiance)
{
    shares.base += pbr_light(s, n, l, v, irradiance);
#if defined(MATERIAL_CLEARCOAT) || defined(MATERIAL_SHEEN) || defined(MATERIAL_TRANSMISSION)
    pbr_layers_light(shares, s, n, l, v, irradiance);
#endif
}

// Lambert's share alone (the diffuse-only techniques, Dot3 and emboss): c_diff E n.l / pi.
vec3 pbr_lambert(vec3 diffuse_color, float nl)
{
    return diffuse_color * light_intensity * max(nl, 0.0) / PBR_PI;
}

// Roughness from the lecture's K_shi by the inverse of bumpkit.mesh.pbr's rule
// K_shi = 2 / r^4 - 2: r = (2 / (K_shi + 2))^(1/4). A gloss map drives the glTF core
// through it.
float pbr_roughness_from_shininess(float k_shi)
{
    return pow(2.0 / (max(k_shi, 0.0) + 2.0), 0.25);
}

#ifdef ENVIRONMENT_LIGHT
// The environment's light by the split sum with Fdez-Aguera's multiple scattering
// (JCGT 8(1), 2019), as the Khronos sample viewer lights glTF models:
//   k_S = f0 + (max(1 - r, f0) - f0) (1 - n.v)^5,  FssEss = k_S A + B,
//   Ems = 1 - (A + B),  F_avg = f0 + (1 - f0) / 21,  FmsEms = Ems FssEss F_avg / (1 - F_avg Ems),
//   light = FssEss prefiltered(reflect) + (FmsEms + c_diff (1 - FssEss - FmsEms)) E(n) / pi
// so a white dielectric in a uniform white environment reflects exactly 1 (white furnace);
// the occlusion (glTF's occlusion texture) scales it all.
// irradiance = E(n) / pi and prefiltered come from common/environment.glsl (per pixel) or
// from the vertex stage (Gouraud).
vec3 pbr_environment_terms(Surface s, float nv, vec3 irradiance, vec3 prefiltered)
{
    vec2 ab = environment_split_sum(nv, s.roughness);
    vec3 f0 = pbr_f0(s);
    float r = clamp(s.roughness, 0.0, 1.0);
    vec3 k_s = f0 + (max(vec3(1.0 - r), f0) - f0) * pow(1.0 - nv, 5.0);
    vec3 fss_ess = k_s * ab.x + ab.y;
    float ems = 1.0 - (ab.x + ab.y);
    vec3 f_avg = f0 + (1.0 - f0) / 21.0;
    vec3 fms_ems = ems * fss_ess * f_avg / (1.0 - f_avg * ems);
#ifdef MATERIAL_SPECULAR
    fss_ess *= layer_specular_weight(s.metallic);
    fms_ems *= layer_specular_weight(s.metallic);
#endif
    vec3 k_d = pbr_diffuse_color(s) * (1.0 - fss_ess - fms_ems);
    return s.occlusion * (s.specular_mask * (fss_ess * prefiltered + fms_ems * irradiance) + k_d * irradiance);
}

vec3 pbr_environment(Surface s, vec3 n, vec3 v)
{
    float nv = clamp(dot(n, v), 0.0, 1.0);
    vec3 r = reflect(-v, n);
    return pbr_environment_terms(s, nv, environment_irradiance(eye_to_world * n),
                                 environment_radiance(eye_to_world * r, s.roughness));
}
#endif

// Adds the environment's light (ENVIRONMENT_LIGHT; none without it), to the base and to
// every layer, and what shows through a transmissive surface (the scene behind).
void pbr_add_environment(inout PbrShares shares, Surface s, vec3 n, vec3 v)
{
#ifdef ENVIRONMENT_LIGHT
    shares.base += pbr_environment(s, n, v);
#if defined(MATERIAL_CLEARCOAT) || defined(MATERIAL_SHEEN) || defined(MATERIAL_TRANSMISSION)
    pbr_layers_environment(shares, s, n, v);
#endif
#endif
#ifdef MATERIAL_TRANSMISSION
    shares.through += pbr_transmitted_behind(s, n, v);
#endif
}

// The picture of the gathered light: the layers over the base (common/pbr_layers.glsl).
vec4 pbr_shares_color(PbrShares shares, Surface s, vec3 n, vec3 v)
{
#if defined(MATERIAL_CLEARCOAT) || defined(MATERIAL_SHEEN) || defined(MATERIAL_TRANSMISSION)
    return vec4(pbr_layered(shares, s, n, v), s.albedo.a);
#else
    return vec4(shares.base, s.albedo.a);
#endif
}

// The directional light (light_eye, light_intensity) and the environment.
vec4 shade_pbr(Surface s, vec3 n, vec3 l, vec3 v)
{
    PbrShares shares = pbr_no_light();
    pbr_add_light(shares, s, n, l, v, vec3(light_intensity));
    pbr_add_environment(shares, s, n, v);
    return pbr_shares_color(shares, s, n, v);
}
