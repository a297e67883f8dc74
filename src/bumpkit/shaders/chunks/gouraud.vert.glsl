// Gouraud shading, vertex half (docs/lecture/02-material-mapping.md, docs/lecture/04-per-pixel-shading.md): the vertex stage computes the
// diffuse and specular intensities dc, sc with the geometric normal; the fragment stage
// only interpolates them. A gloss map, if used, is read here, per vertex.
// LIGHTING_PBR: the glTF core's BRDF per vertex, as the parts that do not depend on the
// maps (the fragment stage multiplies in c_diff and f0): dc = (E n.l / pi, (1 - v.h)^5,
// E n.l D Vis, n.v), sc = (roughness, 0, 0, 0); the gloss map gives the roughness
// (common/pbr.glsl); ENVIRONMENT_LIGHT: the environment's irradiance and prefiltered
// radiance are looked up per vertex too.
#include "common/lighting.glsl"
#ifdef LIGHTING_PBR
#include "common/pbr.glsl"
#endif
#include "chunks/gloss_map.glsl"

out vec4 dc;  // I_amb + I_diff without the colour map (glTF core: the terms above)
out vec4 sc;  // I_spec without the specular map
#if defined(LIGHTING_PBR) && defined(ENVIRONMENT_LIGHT)
out vec3 gouraud_irradiance;   // E(n) / pi at the vertex
out vec3 gouraud_prefiltered;  // the environment through the lobe about the vertex's reflection
#endif

void gouraud_vertex(vec3 l_ts, vec3 h_ts, vec2 uv)
{
#ifdef GOURAUD_GLOSS_MAP
    float shininess = gloss_to_shininess(textureLod(gloss_map, uv, 0.0).r);
#else
    float shininess = kshi;
#endif
#ifdef LIGHTING_PBR
#ifdef GOURAUD_GLOSS_MAP
    float alpha = pbr_alpha(pbr_roughness_from_shininess(shininess));
#else
    float alpha = pbr_alpha(roughness);
#endif
    vec3 n = vec3(0.0, 0.0, 1.0);
    vec3 v = normalize(view_ts);
    float nl = clamp(dot(n, l_ts), 0.0, 1.0);
    float nv = clamp(dot(n, v), 0.0, 1.0);
    float nh = clamp(dot(n, h_ts), 0.0, 1.0);
    float vh = clamp(dot(v, h_ts), 0.0, 1.0);
    float lit = light_intensity * nl;
    dc = vec4(lit / PBR_PI, pow(1.0 - vh, 5.0), lit * pbr_distribution(nh, alpha) * pbr_visibility(nl, nv, alpha), nv);
    sc = vec4(sqrt(alpha), 0.0, 0.0, 0.0);
#ifdef ENVIRONMENT_LIGHT
    vec3 n_eye = normalize(normal_eye);
    vec3 v_eye = normalize(-position_eye);
    gouraud_irradiance = environment_irradiance(eye_to_world * n_eye);
    gouraud_prefiltered = environment_radiance(eye_to_world * reflect(-v_eye, n_eye), sc.x);
#endif
#else
    blinn_phong_terms(vec3(0.0, 0.0, 1.0), l_ts, h_ts, shininess, dc, sc);
#endif
}
#define STAGE_VERTEX gouraud_vertex
