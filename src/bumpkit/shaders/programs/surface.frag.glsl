#version 410 core
// Fragment stage of bumpkit's surface programs: a fixed order of chunks, each switched
// on by a USE_* define from the technique catalogue, then the shared lighting core.
#include "common/surface.glsl"
#include "common/lighting.glsl"
#ifdef USE_ALBEDO_MAP
#include "chunks/albedo_map.frag.glsl"
#endif
#ifdef USE_NORMAL_MAP
#include "chunks/normal_map.frag.glsl"
#endif
#ifdef USE_SEA_HIGHLIGHT
#include "chunks/sea_highlight.frag.glsl"
#endif

in vec3 l;
in vec3 h;
in vec2 tc;

layout (location = 0) out vec4 fc;

void main()
{
    Surface s = surface_defaults(tc);
#ifdef USE_ALBEDO_MAP
    apply_albedo_map(s);
#endif
#ifdef USE_NORMAL_MAP
    apply_normal_map(s);
#endif
#ifdef USE_SEA_HIGHLIGHT
    apply_sea_highlight(s);
#endif
    fc = shade_blinn_phong(s, normalize(l), normalize(h));
}
