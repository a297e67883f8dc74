// Normal mapping (techniques.md §5.5, §5.7): the tangent-space normal from a texture.
// 8-bit maps store 0.5 n + 0.5 and are decoded with *2 - 1; signed float maps
// (RGBA16F / RGBA32F, NORMAL_MAP_SIGNED) store n itself. normal_scale scales x and y
// before renormalising (glTF's normalTexture.scale); 1 leaves the texel as it is.
#include "common/surface.glsl"
#include "common/samplers.glsl"

uniform float normal_scale = 1.0;

void apply_normal_map(inout Surface s)
{
#ifdef NORMAL_MAP_SIGNED
    vec3 n = texture(normal, s.uv).xyz;
#else
    vec3 n = texture(normal, s.uv).xyz * 2.0 - 1.0;
#endif
    n.xy *= normal_scale;
    s.normal = normalize(n);
}
