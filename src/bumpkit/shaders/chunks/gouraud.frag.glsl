// Gouraud shading, fragment half (docs/lecture/02-material-mapping.md): the slide's
//   fc = texture(dmap, tc) * dc + texture(smap, tc) * sc
// with s.albedo and s.specular standing for the two maps.
// LIGHTING_PBR: the glTF core's BRDF from the vertex terms (chunks/gouraud.vert.glsl):
//   F = f0 + (1 - f0) dc.y,   fc = (1 - F) c_diff dc.x + F dc.z
// plus, with ENVIRONMENT_LIGHT, the split sum of the vertex's environment lookups.
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#ifdef LIGHTING_PBR
#include "common/pbr.glsl"
#endif

in vec4 dc;
in vec4 sc;
#if defined(LIGHTING_PBR) && defined(ENVIRONMENT_LIGHT)
in vec3 gouraud_irradiance;
in vec3 gouraud_prefiltered;
#endif

vec4 shade_gouraud(Surface s, ShadingFrame f)
{
#ifdef LIGHTING_PBR
    vec3 f0 = pbr_f0(s);
    vec3 F = f0 + (1.0 - f0) * dc.y;
    vec3 color = (1.0 - F) * pbr_diffuse_color(s) * dc.x + s.specular_mask * F * dc.z;
#ifdef ENVIRONMENT_LIGHT
    s.roughness = sc.x;  // the vertex's (a gloss map is read there)
    color += pbr_environment_terms(s, dc.w, gouraud_irradiance, gouraud_prefiltered);
#endif
    return vec4(color, s.albedo.a);
#else
    return s.albedo * dc + s.specular_mask * s.specular * sc;
#endif
}
#define STAGE_SHADE shade_gouraud
