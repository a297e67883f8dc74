// glTF's material-extension layers over the metallic-roughness base, as the Khronos sample
// viewer draws them (docs/reference/lighting.md#material-extensions), each layer compiled
// only where its define is. common/pbr.glsl gathers every light's share of each layer
// (pbr_layers_light, with E the light's irradiance), the environment's once
// (pbr_layers_environment), and lays the sums over the base's (pbr_layered): each layer
// weighs what is below it by a factor of n.v alone, so a sum of lights layers as each would.
// n, l, v: unit, eye space; the coat's normal n_c is the surface's own (pbr_coat_normal: a
// normal map bends the base, not the coat), or the coat's normal texture's in the same
// tangent frame (MATERIAL_CLEARCOAT_NORMAL_MAP), for the coat's lobe and its Fresnel.
//   MATERIAL_TRANSMISSION (KHR_materials_transmission, the thin-walled approximation), with
//   MATERIAL_VOLUME (KHR_materials_volume) what passes through is the scene behind (the frame's opaque
//   objects drawn first, scene_behind on unit 13, bumpkit.render.scene_behind) where the ray leaves
//   (this pixel; a volume's exit p + thickness normalize(d), projected), the environment elsewhere:
//     d = -v (thin walls, or ior 0) or refract(-v, n, 1 / ior),  r_t = r clamp(2 ior - 2, 0, 1),  lod = log2(width) r_t
//     T = attenuation_color ^ (thickness / attenuation_distance)   (Beer-Lambert; 1 without a volume)
//     f_t = (1 - (f0 A + B)) c T (behind.rgb + (1 - behind.a) radiance(d, r_t)),  added as transmission
//     (1 - metallic) f_t (pbr_diffuse_color keeps 1 - transmission of the diffuse lobe). A light behind
//     shines through a thin wall by the GGX lobe about its direction mirrored to the front,
//     l' = l - 2 (n.l) n (alpha_t = alpha clamp(2 ior - 2, 0, 1)):
//     (1 - F(v.h')) c D(n.h') Vis(n.l', n.v) T E |n.l|,  h' = normalize(l' + v)
//   MATERIAL_SHEEN (KHR_materials_sheen): the Charlie fibre lobe (bumpkit.maps.sheen_albedo
//   has it in numpy), alpha = max(r_s, 0.07)^2, over the base scaled by its albedo E(n.v, r_s)
//   (channel B of the brdf_lut table on unit 10, common/brdf_lut.glsl; the simplified n.v form of the extension):
//     D = (2 + 1/alpha) sin(theta_h)^(1/alpha) / (2 pi),  V = 1 / ((1 + L(n.v) + L(n.l)) 4 n.v n.l)
//     colour = c_s D V n.l E + c_s E(n.v) E(n) / pi + colour (1 - max(c_s) E(n.v))
//     (the environment's share through the irradiance: what a uniform light gives exactly)
//   MATERIAL_CLEARCOAT (KHR_materials_clearcoat): a dielectric coat (ior 1.5, F0 = 0.04) of
//   weight k and roughness r_c over everything below:
//     F_c = F0 + (1 - F0) (1 - n_c.v)^5,  f_c = F D Vis n_c.l E (alpha = r_c^2) + the environment's
//     split sum at r_c,   colour = colour (1 - k F_c) + k f_c
#include "common/pbr_layer_inputs.glsl"
#if defined(MATERIAL_SHEEN) || defined(MATERIAL_TRANSMISSION)
#include "common/samplers.glsl"
#include "common/brdf_lut.glsl"
#endif

const float PBR_COAT_F0 = 0.04;

float pbr_layer_ior()
{
#ifdef MATERIAL_SPECULAR
    return ior;
#else
    return 1.5;
#endif
}

#ifdef MATERIAL_TRANSMISSION
vec3 pbr_volume_transmittance()
{
#ifdef MATERIAL_VOLUME
    return pow(attenuation_color, vec3(layer_thickness() / attenuation_distance));
#else
    return vec3(1.0);
#endif
}

float pbr_transmission_blur()
{
    return clamp(2.0 * pbr_layer_ior() - 2.0, 0.0, 1.0);
}

// A light behind the surface, through the thin wall: the GGX lobe about l mirrored to the front.
vec3 pbr_transmitted_light(Surface s, vec3 n, vec3 l, vec3 v, vec3 irradiance)
{
    float nv = clamp(dot(n, v), 0.0, 1.0);
    vec3 mirrored = l - 2.0 * dot(n, l) * n;
    vec3 h = normalize(mirrored + v);
    float alpha = max(pbr_alpha(s.roughness) * pbr_transmission_blur(), PBR_MIN_ROUGHNESS * PBR_MIN_ROUGHNESS);
    float behind_light = clamp(-dot(n, l), 0.0, 1.0);
    vec3 F = pbr_fresnel(pbr_f0(s), clamp(dot(v, h), 0.0, 1.0));
    return irradiance * s.light * behind_light * (1.0 - F)
           * pbr_distribution(clamp(dot(n, h), 0.0, 1.0), alpha)
           * pbr_visibility(clamp(dot(n, mirrored), 0.0, 1.0), nv, alpha);
}

// The scene behind (the frame's objects, else the environment), less what the surface reflects.
vec3 pbr_transmitted_behind(Surface s, vec3 n, vec3 v)
{
    float nv = clamp(dot(n, v), 0.0, 1.0);
    float blur = clamp(s.roughness, 0.0, 1.0) * pbr_transmission_blur();
    vec2 size = vec2(textureSize(scene_behind, 0)), ab = environment_split_sum(nv, s.roughness);
#ifdef MATERIAL_VOLUME
    float ior_now = pbr_layer_ior();
    vec3 d = ior_now > 0.0 ? refract(-v, n, 1.0 / ior_now) : -v;  // ior 0 (KHR_materials_ior's F0 = 1): no bend
    vec4 exit = eye_to_clip * vec4(pbr_surface_eye + layer_thickness() * normalize(d), 1.0);
    vec4 behind = textureLod(scene_behind, 0.5 * exit.xy / exit.w + 0.5, log2(size.x) * blur);
#else
    vec3 d = -v;
    vec4 behind = textureLod(scene_behind, pbr_fragment_xy / size, log2(size.x) * blur);
#endif
#ifdef ENVIRONMENT_LIGHT
    behind.rgb += (1.0 - behind.a) * environment_radiance(eye_to_world * d, blur);
#endif
    return (1.0 - (pbr_f0(s) * ab.x + ab.y)) * behind.rgb;
}

// What passed through, weighed: transmission (1 - metallic) c T.
vec3 pbr_transmission(Surface s, vec3 through)
{
    return layer_transmission() * (1.0 - s.metallic) * s.albedo.rgb * pbr_volume_transmittance() * through;
}
#endif

#ifdef MATERIAL_SHEEN
const float PBR_MIN_SHEEN_ROUGHNESS = 0.07;

float pbr_sheen_lambda_exponent(float x, float alpha)
{
    float t = (1.0 - alpha) * (1.0 - alpha);
    float a = mix(21.5473, 25.3245, t);
    float b = mix(3.82987, 3.32435, t);
    float c = mix(0.19823, 0.16801, t);
    float d = mix(-1.97760, -1.27393, t);
    float e = mix(-4.32054, -4.85967, t);
    return a / (1.0 + b * pow(x, c)) + d * x + e;
}

float pbr_sheen_lambda(float cos_theta, float alpha)
{
    float x = abs(cos_theta);
    return x < 0.5 ? exp(pbr_sheen_lambda_exponent(x, alpha))
                   : exp(2.0 * pbr_sheen_lambda_exponent(0.5, alpha) - pbr_sheen_lambda_exponent(1.0 - x, alpha));
}

// The sheen's directional albedo E(n.v, r_s) (the brdf_lut table's B).
float pbr_sheen_albedo(vec3 n, vec3 v)
{
    return sheen_directional_albedo(clamp(dot(n, v), 0.0, 1.0), layer_sheen_roughness());
}

// The fibres' lobe for one light: c_s D V n.l E.
vec3 pbr_sheen_light(Surface s, vec3 n, vec3 l, vec3 v, vec3 irradiance)
{
    float r = max(layer_sheen_roughness(), PBR_MIN_SHEEN_ROUGHNESS);
    float alpha = r * r;
    vec3 h = normalize(l + v);
    float nl = clamp(dot(n, l), 0.0, 1.0);
    float nv = clamp(dot(n, v), 0.0, 1.0);
    float nh = clamp(dot(n, h), 0.0, 1.0);
    float d = (2.0 + 1.0 / alpha) * pow(max(1.0 - nh * nh, 0.0), 0.5 / alpha) / (2.0 * PBR_PI);
    float denominator = (1.0 + pbr_sheen_lambda(nv, alpha) + pbr_sheen_lambda(nl, alpha)) * 4.0 * nv * nl;
    float vis = denominator > 0.0 ? 1.0 / denominator : 0.0;
    return irradiance * s.light * s.specular_mask * layer_sheen_color() * d * vis * nl;
}

// below (1 - max(c_s) E(n.v)) + the sheen.
vec3 pbr_sheen_over(vec3 n, vec3 v, vec3 sheen, vec3 below)
{
    float strongest = max(max(layer_sheen_color().r, layer_sheen_color().g), layer_sheen_color().b);
    return sheen + below * (1.0 - strongest * pbr_sheen_albedo(n, v));
}
#endif

#ifdef MATERIAL_CLEARCOAT
// The coat's lobe for one light: F(v.h) D Vis n_c.l E at the coat's roughness.
vec3 pbr_clearcoat_light(Surface s, vec3 n, vec3 l, vec3 v, vec3 irradiance)
{
    float nv = clamp(dot(n, v), 0.0, 1.0);
    vec3 h = normalize(l + v);
    float nl = clamp(dot(n, l), 0.0, 1.0);
    float nh = clamp(dot(n, h), 0.0, 1.0);
    float vh = clamp(dot(v, h), 0.0, 1.0);
    float alpha = pbr_alpha(layer_clearcoat_roughness());
    float f = PBR_COAT_F0 + (1.0 - PBR_COAT_F0) * pow(1.0 - vh, 5.0);
    return irradiance * s.light * s.specular_mask * f * pbr_distribution(nh, alpha) * pbr_visibility(nl, nv, alpha) * nl;
}

// below (1 - k F_c(n_c.v)) + k coat.
vec3 pbr_clearcoat_over(vec3 n, vec3 v, vec3 coat, vec3 below)
{
    float nv = clamp(dot(n, v), 0.0, 1.0);
    float fresnel = PBR_COAT_F0 + (1.0 - PBR_COAT_F0) * pow(1.0 - nv, 5.0);
    return below * (1.0 - layer_clearcoat() * fresnel) + layer_clearcoat() * coat;
}
#endif

// Adds one light's share of each layer.
void pbr_layers_light(inout PbrShares shares, Surface s, vec3 n, vec3 l, vec3 v, vec3 irradiance)
{
#ifdef MATERIAL_TRANSMISSION
    shares.through += pbr_transmitted_light(s, n, l, v, irradiance);
#endif
#ifdef MATERIAL_SHEEN
    shares.sheen += pbr_sheen_light(s, n, l, v, irradiance);
#endif
#ifdef MATERIAL_CLEARCOAT
    shares.coat += pbr_clearcoat_light(s, pbr_coat_normal, l, v, irradiance);
#endif
}

#ifdef ENVIRONMENT_LIGHT
// Adds the environment's share of each layer: the sheen's by the irradiance (what a
// uniform light gives exactly), the coat's split sum at r_c (what shows through:
// pbr_transmitted_behind, with or without an environment).
void pbr_layers_environment(inout PbrShares shares, Surface s, vec3 n, vec3 v)
{
#ifdef MATERIAL_SHEEN
    shares.sheen += s.occlusion * s.specular_mask * layer_sheen_color() * pbr_sheen_albedo(n, v)
                    * environment_irradiance(eye_to_world * n);
#endif
#ifdef MATERIAL_CLEARCOAT
    vec3 c = pbr_coat_normal;
    float nv = clamp(dot(c, v), 0.0, 1.0);
    float r = clamp(layer_clearcoat_roughness(), 0.0, 1.0);
    vec2 ab = environment_split_sum(nv, r);
    float k_s = PBR_COAT_F0 + (max(1.0 - r, PBR_COAT_F0) - PBR_COAT_F0) * pow(1.0 - nv, 5.0);
    shares.coat += s.occlusion * s.specular_mask * (k_s * ab.x + ab.y)
                   * environment_radiance(eye_to_world * reflect(-v, c), r);
#endif
}
#endif

// The layers over the gathered base: transmission added, the sheen over it, the coat over all
// (the emission too: shading_frame.glsl's shade_surface leaves it to the coat).
vec3 pbr_layered(PbrShares shares, Surface s, vec3 n, vec3 v)
{
    vec3 color = shares.base;
#ifdef MATERIAL_TRANSMISSION
    color += pbr_transmission(s, shares.through);
#endif
#ifdef MATERIAL_SHEEN
    color = pbr_sheen_over(n, v, shares.sheen, color);
#endif
#ifdef MATERIAL_CLEARCOAT
    // the coat over everything below it, the emission too (KHR_materials_clearcoat)
    color = pbr_clearcoat_over(pbr_coat_normal, v, shares.coat, color + s.emission);
#endif
    return color;
}
