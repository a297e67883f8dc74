// Height-field bump mapping (docs/lecture/05-bump-mapping.md#51-height-field): the slope from neighbouring height
// texels at run time, no precomputed normal map. With heights H in 0..255 units read one
// texel left/right and above/below (bilinear, so between texels too):
//   n = normalize(H(left) - H(right), H(below) - H(above), bump_nz)
// which is +Y up: the bitangent points up the image (towards t = 0), as the sphere's and
// glTF's do. HEIGHT_BUMP_Y_DOWN uses ggsample09's sign, H(above) - H(below).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/samplers.glsl"

uniform float bump_nz = 10.0;

void apply_height_bump(inout Surface s, ShadingFrame f)
{
    vec2 texel = 1.0 / vec2(textureSize(height_map, 0));
    float left = textureLod(height_map, s.uv - vec2(texel.x, 0.0), 0.0).r;
    float right = textureLod(height_map, s.uv + vec2(texel.x, 0.0), 0.0).r;
    float above = textureLod(height_map, s.uv - vec2(0.0, texel.y), 0.0).r;
    float below = textureLod(height_map, s.uv + vec2(0.0, texel.y), 0.0).r;
#ifdef HEIGHT_BUMP_Y_DOWN
    float dy = above - below;
#else
    float dy = below - above;
#endif
    s.normal = normalize(vec3(255.0 * (left - right), 255.0 * dy, bump_nz));
}
#define STAGE_NORMAL apply_height_bump
