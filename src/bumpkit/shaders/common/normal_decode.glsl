// The one normal-map decode (docs/conventions.md#which-way-up): a texel of the normal map
// (unit 1) -> the unit tangent-space normal, for every format and convention.
//   8-bit maps store 0.5 n + 0.5: n = 2 texel - 1 (docs/lecture/05-bump-mapping.md#55-normal-maps);
//   signed float maps (RGBA16F / RGBA32F, NORMAL_MAP_SIGNED) store n itself (§5.7);
//   NORMAL_MAP_FLIP_Y negates green: a map whose +Y points down the image (DirectX)
//   read on a frame whose bitangent points up;
//   normal_scale scales x and y before renormalising (glTF's normalTexture.scale).
// Every chunk that reads the normal map calls sample_normal_map().
#include "common/samplers.glsl"
#include "common/texture_coordinates.glsl"

uniform float normal_scale = 1.0;

vec3 decode_normal_texel(vec4 texel)
{
#ifdef NORMAL_MAP_SIGNED
    vec3 n = texel.xyz;
#else
    vec3 n = texel.xyz * 2.0 - 1.0;
#endif
#ifdef NORMAL_MAP_FLIP_Y
    n.y = -n.y;
#endif
    n.xy *= normal_scale;
    return normalize(n);
}

// The texel as stored, before decoding (explain mode shows both); the normal texture's own
// texture coordinates (glTF texCoord and KHR_texture_transform, common/texture_coordinates.glsl).
vec4 normal_map_texel(vec2 uv)
{
    return texture(normal, NORMAL_UV(uv));
}

vec3 sample_normal_map(vec2 uv)
{
    return decode_normal_texel(normal_map_texel(uv));
}
