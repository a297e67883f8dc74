// Debug output for the accuracy checks (bumpkit.analysis): instead of the shaded colour,
// the texture coordinate the technique settled on (the parallax family's hit), fract(uv)
// in 16 bits per component over the four 8-bit channels:
//   q = min(floor(fract(uv) * 65536), 65535);  (r, g, b, a) = (q.s / 256, q.s mod 256,
//                                                              q.t / 256, q.t mod 256) / 255
// DEBUG_HIT_UV switches it on; bumpkit.analysis.hit_uv.decode_hit_uv reads it back.
#include "common/surface.glsl"
#include "common/shading_frame.glsl"

#ifdef DEBUG_HIT_UV
vec4 output_hit_uv(Surface s, ShadingFrame f, vec4 shaded)
{
    vec2 q = min(floor(fract(s.uv) * 65536.0), 65535.0);
    vec2 high = floor(q / 256.0);
    vec2 low = q - 256.0 * high;
    return vec4(high.x, low.x, high.y, low.y) / 255.0;
}
#define STAGE_OUTPUT output_hit_uv
#endif
