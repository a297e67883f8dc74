// Self-shadowing by the height field (techniques.md §7, §8): from the visible point
// (s.uv, on the surface at elevation e0) march towards the light up to the top of the
// relief volume in shadow_steps equal rises, and at each sample compare the surface with
// the light ray: the blocker's height above the ray over its distance along the surface,
//   a_i = (e(uv_i) - (e0 + rise_i)) / run_i,
// is (for small angles) the angle by which it rises above the light's direction.
// HEIGHT_SHADOW_HARD (Policarpo et al. 2005): lit unless some a_i > 0.
// HEIGHT_SHADOW_SOFT (after Tatarchuk 2006): a light of angular radius r, tan r =
// shadow_softness, is seen partly: light = clamp(0.5 - max_i a_i / (2 tan r), 0, 1),
// half lit where the hard shadow's edge is, the penumbra growing with the blocker's
// distance. A light below the polygon's plane (l.z <= 0) leaves the field dark. The
// gradients are those of the interpolated tc, taken before the loop; LOD_FADE fades the
// shadow out with the march (chunks/lod_fade.glsl).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "chunks/height_field.glsl"
#include "chunks/lod_fade.glsl"

#ifdef HEIGHT_SHADOW_HARD
#define HEIGHT_SHADOW_MARCH 1
#endif
#ifdef HEIGHT_SHADOW_SOFT
#define HEIGHT_SHADOW_MARCH 1
#endif

#ifdef HEIGHT_SHADOW_MARCH
uniform float shadow_steps = 16.0;
uniform float shadow_softness = 0.05;

const float SHADOW_STEP_LIMIT = 256.0;  // the loop's hard bound (the parameter's maximum)

void apply_height_field_shadow(inout Surface s, ShadingFrame f)
{
    HeightLookup q = height_lookup(tc);
    float fade = lod_fade(q.lod);
    vec3 l = f.l;
    if (l.z <= 0.0) {
        s.light = 0.0;
        return;
    }
    float e0 = elevation_at(q, s.uv);
    float rise = height_scale + height_bias - e0;
    if (rise <= 0.0 || fade >= 1.0)
        return;  // at the top of the volume (or too far away to matter) nothing blocks
    int n = int(clamp(floor(shadow_steps + 0.5), 1.0, SHADOW_STEP_LIMIT));
    float step = rise / float(n);
    vec2 per_elevation = uv_per_elevation(l);
    float run_per_rise = max(length(per_elevation), 1e-6);
    float worst = -1e30;
    for (int i = 1; i <= n; ++i) {
        float up = float(i) * step;
        float above_ray = elevation_at(q, s.uv + up * per_elevation) - (e0 + up);
        worst = max(worst, above_ray / (up * run_per_rise));
#ifdef HEIGHT_SHADOW_HARD
        if (worst > 0.0)
            break;
#endif
    }
#ifdef HEIGHT_SHADOW_HARD
    float light = worst > 0.0 ? 0.0 : 1.0;
#else
    float light = clamp(0.5 - worst / (2.0 * max(shadow_softness, 1e-4)), 0.0, 1.0);
#endif
    s.light = mix(light, 1.0, fade);
}
#define STAGE_SHADOW apply_height_field_shadow
#endif
