// Self-shadowing by the height field (docs/lecture/07-relief-mapping.md, docs/lecture/08-parallax-occlusion-mapping.md): from the visible point
// (s.uv, on the surface at elevation e0) the surface is sampled towards the light, and the
// highest elevation angle of the terrain seen from the point (its horizon towards the
// light) is compared with the light's elevation theta:
//   alpha = atan(max_i (e(uv_i) - e0) / d_i),   d_i = distance along the surface.
// HEIGHT_SHADOW_HARD (Policarpo et al. 2005): lit iff alpha < theta, i.e. no sample rises
// above the ray towards the light.
// HEIGHT_SHADOW_SOFT (after Tatarchuk 2006): a round light of angular radius r
// (shadow_softness, radians) is seen above that horizon in part:
//   light = clamp((theta + r - alpha) / (2 r), 0, 1),
// half lit where the hard shadow's edge is, with a penumbra on both sides that widens with
// the blocker's distance. The samples (shadow_steps, equal rises) follow the direction of
// the light's lowest edge, elevation theta - r, up to the top of the relief volume: every
// blocker that can hide part of the light is within that run. A light below the polygon's
// plane leaves the field dark. The gradients are those of the interpolated tc, taken
// before the loop; LOD_FADE fades the shadow out with the march (chunks/lod_fade.glsl).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "chunks/height_field.glsl"
#include "chunks/lod_fade.glsl"
#include "chunks/explain_record.glsl"

#ifdef HEIGHT_SHADOW_HARD
#define HEIGHT_SHADOW_MARCH 1
const float SHADOW_RADIUS = 0.0;
#endif
#ifdef HEIGHT_SHADOW_SOFT
#define HEIGHT_SHADOW_MARCH 1
#endif

#ifdef HEIGHT_SHADOW_MARCH
uniform float shadow_steps = 16.0;
uniform float shadow_softness = 0.05;

const float SHADOW_STEP_LIMIT = 256.0;  // the loop's hard bound (the parameter's maximum)
const float SHADOW_MIN_ELEVATION = 0.02;  // radians: the lowest direction a march follows

void apply_height_field_shadow(inout Surface s, ShadingFrame f)
{
    HeightLookup q = height_lookup(tc);
    float fade = lod_fade(q.lod);
#ifdef HEIGHT_SHADOW_SOFT
    float radius = max(shadow_softness, 1e-4);
#else
    float radius = SHADOW_RADIUS;
#endif
    vec3 l = f.l;
    float theta = asin(clamp(l.z, -1.0, 1.0));
#ifdef DEBUG_EXPLAIN
    explain_shadow_light = vec4(theta, radius, 0.0, elevation_at(q, s.uv));
#endif
    if (theta + radius <= 0.0) {
        s.light = mix(0.0, 1.0, fade);
        return;
    }
    float e0 = elevation_at(q, s.uv);
    float rise = height_scale + height_bias - e0;
    if (rise <= 0.0 || fade >= 1.0)
        return;  // at the top of the volume (or too far away to matter) nothing blocks
    int n = int(clamp(floor(shadow_steps + 0.5), 1.0, SHADOW_STEP_LIMIT));
    float lowest = max(theta - radius, SHADOW_MIN_ELEVATION);
    float run_per_rise = 1.0 / tan(lowest);
    vec2 across = length(l.xy) > 0.0 ? tangent_to_uv(normalize(l.xy)) : vec2(0.0);
    float step = rise / float(n);
    float horizon = 0.0;  // tan alpha; the polygon's own plane is the horizon to begin with
#ifdef DEBUG_EXPLAIN
    explain_shadow_ray = vec4(across, run_per_rise, step);
#endif
    for (int i = 1; i <= n; ++i) {
        float d = float(i) * step * run_per_rise;
        horizon = max(horizon, (elevation_at(q, s.uv + d * across) - e0) / d);
#ifdef DEBUG_EXPLAIN
        explain_shadow_sample(s.uv + d * across, e0 + float(i) * step, elevation_at(q, s.uv + d * across));
        explain_shadow_light.z = horizon;
#endif
#ifdef HEIGHT_SHADOW_HARD
        if (horizon > tan(theta))
            break;
#endif
    }
#ifdef HEIGHT_SHADOW_HARD
    float light = horizon > tan(theta) ? 0.0 : 1.0;
#else
    float light = clamp((theta + radius - atan(horizon)) / (2.0 * radius), 0.0, 1.0);
#endif
    s.light = mix(light, 1.0, fade);
}
#define STAGE_SHADOW apply_height_field_shadow
#endif
