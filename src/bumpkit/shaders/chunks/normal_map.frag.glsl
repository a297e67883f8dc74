// Normal mapping (techniques.md §5.5, §5.7): the tangent-space normal from a texture.
// 8-bit maps store 0.5 n + 0.5 and are decoded with *2 - 1; signed float maps
// (RGBA16F / RGBA32F, NORMAL_MAP_SIGNED) store n itself, so no *2 - 1.
// NORMAL_MAP_FLIP_Y negates green: a map whose +Y points down the image (DirectX, and
// ggsample09's own map) shown on a frame whose bitangent points up. normal_scale scales
// x and y before renormalising (glTF's normalTexture.scale); 1 leaves the texel as it is.
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/samplers.glsl"

uniform float normal_scale = 1.0;

void apply_normal_map(inout Surface s, ShadingFrame f)
{
#ifdef NORMAL_MAP_SIGNED
    vec3 n = texture(normal, s.uv).xyz;
#else
    vec3 n = texture(normal, s.uv).xyz * 2.0 - 1.0;
#endif
#ifdef NORMAL_MAP_FLIP_Y
    n.y = -n.y;
#endif
    n.xy *= normal_scale;
    s.normal = normalize(n);
}
#define STAGE_NORMAL apply_normal_map
