// Relief mapping (docs/lecture/07-relief-mapping.md; Policarpo, Oliveira and Comba 2005), tangent space:
// ray-height-field intersection by a linear search down the view ray through the relief
// volume (chunks/height_field.glsl) in relief_linear_steps equal steps of elevation, to
// the first sample at or below the surface, then relief_binary_steps halvings of the
// last step, keeping the half that contains the crossing:
//   mid = (above + below) / 2;  mid above the surface ? above = mid : below = mid
// The hit is the midpoint of the last interval; each halving halves the error. A march
// that steps over a feature thinner than one linear step misses it (the method's limit).
// RELIEF_DEPTH_WRITE writes the hit's depth (chunks/relief_depth.glsl).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "chunks/height_field.glsl"
#include "chunks/explain_record.glsl"
#ifdef RELIEF_DEPTH_WRITE
#include "chunks/relief_depth.glsl"
#endif

#define MARCH_HIT_HEIGHT 1  // the bisected hit is on the surface: the shadow starts from its height

uniform float relief_linear_steps = 32.0;
uniform float relief_binary_steps = 6.0;

const float RELIEF_STEP_LIMIT = 256.0;  // the loops' hard bound (the parameters' maximum)

void apply_relief(inout Surface s, ShadingFrame f)
{
    HeightLookup q = height_lookup(s.uv);
#ifdef RELIEF_DEPTH_WRITE
    float world_scale = texture_world_scale();
#endif
    int linear_steps = int(clamp(floor(relief_linear_steps + 0.5), 1.0, RELIEF_STEP_LIMIT));
    int binary_steps = int(clamp(floor(relief_binary_steps + 0.5), 0.0, RELIEF_STEP_LIMIT));
    vec2 per_elevation = uv_per_elevation(f.view);
    float top = height_scale + height_bias;
    float step = height_scale / float(linear_steps);

    float ray = top;
    bool above_surface = ray > elevation_at(q, s.uv + ray * per_elevation);
#ifdef DEBUG_EXPLAIN
    explain_march_ray = vec4(per_elevation, step, float(linear_steps));
    explain_march_sample(s.uv + ray * per_elevation, ray, elevation_at(q, s.uv + ray * per_elevation), EXPLAIN_LAYER);
#endif
    for (int i = 0; i < linear_steps && above_surface; ++i) {
        ray -= step;
        above_surface = ray > elevation_at(q, s.uv + ray * per_elevation);
#ifdef DEBUG_EXPLAIN
        explain_march_sample(s.uv + ray * per_elevation, ray, elevation_at(q, s.uv + ray * per_elevation), EXPLAIN_LAYER);
#endif
    }
    float below = ray;
    float above = min(ray + step, top);
    for (int i = 0; i < binary_steps; ++i) {
        float mid = 0.5 * (above + below);
#ifdef DEBUG_EXPLAIN
        explain_march_sample(s.uv + mid * per_elevation, mid, elevation_at(q, s.uv + mid * per_elevation), EXPLAIN_BINARY);
#endif
        if (mid > elevation_at(q, s.uv + mid * per_elevation))
            above = mid;
        else
            below = mid;
    }
    float e_hit = 0.5 * (above + below);
    s.uv += e_hit * per_elevation;
    // h of the hit; a flat field (scale 0) has nothing to cast a shadow: h = 1, the top
    march_hit_h = height_scale > 0.0 ? (e_hit - height_bias) / height_scale : 1.0;
#ifdef DEBUG_EXPLAIN
    explain_march_hit = vec4(s.uv, e_hit, q.lod);
#endif
#ifdef RELIEF_DEPTH_WRITE
    gl_FragDepth = relief_window_depth(e_hit, world_scale, f);
#endif
}
#define STAGE_PARALLAX apply_relief
