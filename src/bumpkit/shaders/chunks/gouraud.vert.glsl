// Gouraud shading, vertex half (docs/lecture/02-material-mapping.md, docs/lecture/04-per-pixel-shading.md): the vertex stage computes the
// diffuse and specular intensities dc, sc with the geometric normal; the fragment stage
// only interpolates them. A gloss map, if used, is read here, per vertex.
#include "common/lighting.glsl"
#include "chunks/gloss_map.glsl"

out vec4 dc;  // I_amb + I_diff without the colour map
out vec4 sc;  // I_spec without the specular map

void gouraud_vertex(vec3 l_ts, vec3 h_ts, vec2 uv)
{
#ifdef GOURAUD_GLOSS_MAP
    float shininess = gloss_to_shininess(textureLod(gloss_map, uv, 0.0).r);
#else
    float shininess = kshi;
#endif
    blinn_phong_terms(vec3(0.0, 0.0, 1.0), l_ts, h_ts, shininess, dc, sc);
}
#define STAGE_VERTEX gouraud_vertex
