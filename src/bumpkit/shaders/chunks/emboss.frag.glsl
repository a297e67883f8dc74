// Emboss bump mapping, multi-pass (docs/lecture/05-bump-mapping.md#52-emboss-bump-mapping). The renderer accumulates three
// passes in a float buffer:
//   pass 1 (EMBOSS_PASS 1): the height texture, h(u, v)
//   pass 2 (EMBOSS_PASS 2): the same shifted towards the light, h(u + l'x / r, v - l'y / r),
//                           subtracted (the bitangent points up the image, against t)
//   pass 3 (EMBOSS_PASS 3): the untextured surface with ordinary (diffuse) shading, added
// so the result is  emboss_scale (h(p) - h(p + shift)) + K_amb L_amb + max(n.l, 0) K_diff L_diff
// (LIGHTING_PBR: + E max(n.l, 0) / pi, the glTF core's diffuse lobe on white, and the
// environment's E_env(n) / pi in place of the ambient term, encoded for display by pass 3
// itself, since the height difference is added in display values).
// Its limits are the lesson: no relief where the light is head-on (l'xy = 0, no shift),
// diffuse only, the shift is one texel at any distance (relief fades far away), and the
// height is read from mip level 0 only.
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/samplers.glsl"
#include "common/color.glsl"
#ifdef LIGHTING_PBR
#include "common/pbr.glsl"
#endif

uniform float emboss_scale = 4.0;

vec4 shade_emboss(Surface s, ShadingFrame f)
{
#if EMBOSS_PASS == 1
    return vec4(vec3(emboss_scale * textureLod(height_map, s.uv, 0.0).r), 1.0);
#elif EMBOSS_PASS == 2
    vec2 r = vec2(textureSize(height_map, 0));
    vec2 shift = vec2(f.l.x, -f.l.y) / r;
    return vec4(vec3(emboss_scale * textureLod(height_map, s.uv + shift, 0.0).r), 0.0);
#else
    vec3 nn = vec3(0.0, 0.0, 1.0);
#ifdef LIGHTING_PBR
    vec3 color = pbr_lambert(vec3(1.0), dot(nn, f.l));  // the glTF core's diffuse lobe, white
#ifdef ENVIRONMENT_LIGHT
    color += environment_irradiance(eye_to_world * normalize(tangent_to_eye(f) * nn));
#endif
    return vec4(display_encode(color), 0.0);  // the passes add up in display values
#else
    return vec4((ambient_term + max(dot(nn, f.l), 0.0) * diffuse_factor).rgb, 0.0);
#endif
#endif
}
#define STAGE_SHADE shade_emboss
#define STAGE_SHADE_ENCODED  // the heights of passes 1 and 2 are not light: pass 3 encodes itself
