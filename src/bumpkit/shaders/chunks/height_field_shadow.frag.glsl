// Self-shadowing by the height field (docs/lecture/07-relief-mapping.md, docs/lecture/08-parallax-occlusion-mapping.md): from the visible point
// (s.uv, on the surface at elevation e0 = elevation(h0): h0 the view-ray march's own hit
// height where it defines MARCH_HIT_HEIGHT, else looked up) the surface is sampled towards the light, and the
// highest elevation angle of the terrain seen from the point (its horizon towards the
// light) is compared with the light's elevation theta:
//   alpha = atan(max_i (e(uv_i) - e0) / d_i),   d_i = distance along the surface.
// HEIGHT_SHADOW_HARD (Policarpo et al. 2005): lit iff alpha < theta, i.e. no sample rises
// above the ray towards the light.
// HEIGHT_SHADOW_SOFT (after Tatarchuk 2006): a round light of angular radius r
// (shadow_softness, radians) is seen above that horizon in part:
//   light = clamp((theta + r - alpha) / (2 r), 0, 1),
// half lit where the hard shadow's edge is, with a penumbra on both sides that widens with
// the blocker's distance. The samples follow the direction of the light's lowest edge,
// elevation theta - r, up to the top of the relief volume: every blocker that can hide
// part of the light is within that run. They are spaced at equal rises of
// height_scale / shadow_steps (shadow_steps samples from the bottom of the volume, fewer
// from higher up: n = ceil(shadow_steps (1 - h0)) for the point's height h0), and the
// march stops as soon as its answer is known:
// - fully dark: alpha >= theta + r (hard: alpha > theta);
// - nothing further can count: a sample i rises at most (1 - h0) above the point at the
//   distance d_i, so once (1 - h0) / d_(i+1) <= tan alpha no later sample raises the horizon.
// Both are exact: the result is the one of marching all n samples. A light below the
// polygon's plane leaves the field dark. The gradients are those of the interpolated tc,
// taken before the loop; LOD_FADE fades the shadow out with the march (chunks/lod_fade.glsl).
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
const float SHADOW_MIN_TAN = 0.0200027;  // tan 0.02: the lowest direction a march follows (0.02 radians)

// tan r for the light's angular radius r <= 0.5: the series to r^7 (error below 5e-5)
float tan_radius(float r)
{
    float r2 = r * r;
    return r * (1.0 + r2 * (1.0 / 3.0 + r2 * (2.0 / 15.0 + r2 * (17.0 / 315.0))));
}

// atan x for |x| <= tan 0.5 = 0.547: the series to x^7 (error below 6e-4 radians there,
// 1e-12 for the default radius); the soft light clamps its argument to that range
float atan_small(float x)
{
    float x2 = x * x;
    return x * (1.0 + x2 * (-1.0 / 3.0 + x2 * (1.0 / 5.0 + x2 * (-1.0 / 7.0))));
}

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
    // angles as tangents, without inverse trigonometry per pixel (a software rasteriser
    // evaluates each for every pixel): tan theta = l.z / |l.xy|, and the sum and
    // difference formulas tan(a +- b) = (tan a +- tan b) / (1 -+ tan a tan b)
    float per_flat = inversesqrt(max(dot(l.xy, l.xy), 1e-12));
    float tan_theta = l.z * per_flat;
    float tan_r = tan_radius(radius);
#ifdef MARCH_HIT_HEIGHT
    float h0 = march_hit_h;  // the view-ray march's hit (chunks/height_field.glsl)
#else
    float h0 = height_at(q, s.uv);
#endif
#ifdef DEBUG_EXPLAIN
    explain_shadow_light = vec4(asin(clamp(l.z, -1.0, 1.0)), radius, 0.0, elevation(h0));
#endif
    if (tan_theta + tan_r <= 0.0) {  // theta + r <= 0: the whole light is below the plane
        s.light = mix(0.0, 1.0, fade);
        return;
    }
    float rise = 1.0 - h0;  // to the top of the volume, in units of h (height_scale)
    if (rise <= 0.0 || fade >= 1.0)
        return;  // at the top of the volume (or too far away to matter) nothing blocks
    float n = clamp(ceil(shadow_steps * rise - 1e-4), 1.0, SHADOW_STEP_LIMIT);
    // 1 / tan(theta - r), the lowest direction at least SHADOW_MIN_TAN
    float up = tan_theta - tan_r;
    float ahead = 1.0 + tan_theta * tan_r;
    float run_per_rise = up > SHADOW_MIN_TAN * ahead ? ahead / up : 1.0 / SHADOW_MIN_TAN;
    vec2 across = tangent_to_uv(l.xy * per_flat);
    float step = rise / n;  // h per sample
    float per_horizon = step * run_per_rise;  // tan alpha = horizon / per_horizon
    vec2 duv = (per_horizon * height_scale) * across;  // uv per sample
#ifdef HEIGHT_SHADOW_HARD
    float dark = tan_theta * per_horizon;  // blocked above this horizon
#else
    float below_zenith = 1.0 - tan_theta * tan_r;  // > 0 while theta + r < 90 degrees
    float dark = below_zenith > 0.0 ? (tan_theta + tan_r) * per_horizon / below_zenith : 1e30;  // fully dark above
#endif
#ifdef DEBUG_EXPLAIN
    explain_shadow_ray = vec4(across, run_per_rise, step * height_scale);
#endif
    // the horizon in units of h per sample; the polygon's own plane is the horizon to begin with
    float horizon = 0.0;
    vec2 uv = s.uv;
    for (float i = 1.0; i <= n; i += 1.0) {
        uv += duv;
        horizon = max(horizon, (height_at(q, uv) - h0) / i);
#ifdef DEBUG_EXPLAIN
        explain_shadow_sample(uv, elevation(h0 + i * step), elevation_at(q, uv));
        explain_shadow_light.z = horizon / per_horizon;
#endif
        if (horizon > dark || rise <= horizon * (i + 1.0))
            break;
    }
#ifdef HEIGHT_SHADOW_HARD
    float light = horizon > dark ? 0.0 : 1.0;
#else
    // tan(theta - alpha) with tan alpha = horizon / per_horizon; where its denominator is
    // <= 0 the difference is below -90 degrees: dark
    float denominator = per_horizon + tan_theta * horizon;
    float x = denominator > 0.0 ? clamp((tan_theta * per_horizon - horizon) / denominator, -tan_r, tan_r) : -tan_r;
    float light = clamp(0.5 + atan_small(x) / (2.0 * radius), 0.0, 1.0);
#endif
    s.light = mix(light, 1.0, fade);
}
#define STAGE_SHADOW apply_height_field_shadow
#endif
