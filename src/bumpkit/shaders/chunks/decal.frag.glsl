// Decal (docs/lecture/03-alpha-mapping.md): the decal texture over the shaded polygon by the decal's
// alpha. Default: GL_DECAL's meaning, C = Cf (1 - At) + Ct At (alpha 1 shows the decal).
// DECAL_SLIDE_ORDER: the slide's mix(vec4(color.rgb, 1), dc, color.a), operands swapped
// (alpha 1 shows the polygon), for maps authored that way.
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/samplers.glsl"

vec4 apply_decal(Surface s, ShadingFrame f, vec4 shaded)
{
    vec4 decal = texture(decal_map, s.uv);
#ifdef DECAL_SLIDE_ORDER
    return vec4(mix(decal.rgb, shaded.rgb, decal.a), shaded.a);
#else
    return vec4(mix(shaded.rgb, decal.rgb, decal.a), shaded.a);
#endif
}
#define STAGE_OUTPUT apply_decal
