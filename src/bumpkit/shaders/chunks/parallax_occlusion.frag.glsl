// Steep parallax mapping (McGuire and McGuire 2005) and parallax occlusion mapping
// (Brawley and Tatarchuk 2004; Tatarchuk 2006, the ATI Toy Shop demo), docs/lecture/08-parallax-occlusion-mapping.md,
// in tangent space. A linear search down the view ray through the relief volume
// (chunks/height_field.glsl) in layers of equal elevation; the layer count adapts to the
// view angle,
//   layers = round(mix(pom_max_layers, pom_min_layers, v.z))
// (few head-on, many at grazing angles, where each layer covers more texels). The first
// sample below the surface is the hit (steep parallax). POM_INTERPOLATE takes the gap
// g = ray - surface as linear between the last sample above (g_a > 0) and that one
// (g_b <= 0) and puts the hit where it vanishes,
//   e = mix(e_a, e_b, g_a / (g_a - g_b)),
// and POM_REFINE repeats this once on the half-bracket that still holds the crossing
// (regula falsi: one more lookup; a compile-time switch, because software rasterisers
// pay for a lookup under a branch or in a loop even where no pixel takes it). The
// gradients are taken once, before the loop (HeightLookup), so the mip level cannot jump
// between neighbouring pixels. LOD_FADE blends to plain normal mapping (no offset) from
// mip level lod_fade_start over lod_fade_range levels, and skips the march beyond
// (chunks/lod_fade.glsl).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "chunks/height_field.glsl"
#include "chunks/lod_fade.glsl"
#include "chunks/explain_record.glsl"
#ifdef RELIEF_DEPTH_WRITE
#include "chunks/relief_depth.glsl"
#endif

#ifdef POM_INTERPOLATE
#define MARCH_HIT_HEIGHT 1  // the interpolated hit is on the surface: the shadow starts from its height
#endif

uniform float pom_min_layers = 8.0;
uniform float pom_max_layers = 32.0;

const float POM_LAYER_LIMIT = 256.0;  // the loops' hard bound (the parameters' maximum)

void apply_parallax_occlusion(inout Surface s, ShadingFrame f)
{
    HeightLookup q = height_lookup(s.uv);
#ifdef RELIEF_DEPTH_WRITE
    float world_scale = texture_world_scale();
#endif
    float fade = lod_fade(q.lod);
    float e_hit = 0.0;
#ifdef DEBUG_EXPLAIN
    explain_march_hit = vec4(s.uv, 0.0, q.lod);
    explain_march_fade = fade;
#endif
    if (fade < 1.0) {
        float layers = clamp(floor(mix(pom_max_layers, pom_min_layers, clamp(f.view.z, 0.0, 1.0)) + 0.5), 1.0, POM_LAYER_LIMIT);
        // the march counts in layers: the ray's k = layers (e - bias) / scale is `layers` at
        // the top of the volume and 0 at its bottom (whole numbers: no rounding drift), and
        // the ray is above the surface where k > layers h(uv)
        vec2 per_elevation = uv_per_elevation(f.view);
        vec2 duv = (height_scale / layers) * per_elevation;  // uv per layer
        vec2 bottom_uv = s.uv + height_bias * per_elevation;  // where the ray meets k = 0
        float k = layers;
        vec2 uv = bottom_uv + layers * duv;
        float gap = k - layers * height_at(q, uv);  // > 0: above the surface
        float previous_gap = gap;
#ifdef DEBUG_EXPLAIN
        explain_march_ray = vec4(per_elevation, height_scale / layers, layers);
        explain_march_sample(uv, elevation(k / layers), elevation((k - gap) / layers), EXPLAIN_LAYER);
#endif
        // k = 0 is the bottom of the volume, never above a height >= 0, so the march stops
        // there at the latest (max: also for heights below 0)
        while (gap > 0.0) {
            previous_gap = gap;
            k -= 1.0;
            uv -= duv;
            gap = k - layers * max(height_at(q, uv), 0.0);
#ifdef DEBUG_EXPLAIN
            explain_march_sample(uv, elevation(k / layers), elevation((k - gap) / layers), EXPLAIN_LAYER);
#endif
        }
        float hit = k;  // in layers above the bottom
#ifdef POM_INTERPOLATE
        if (previous_gap > 0.0) {  // else the first sample was on the surface
            float above = k + 1.0;
            float gap_above = previous_gap;
            float below = k;
            float gap_below = gap;
            hit = mix(above, below, gap_above / (gap_above - gap_below));
#ifdef DEBUG_EXPLAIN
            explain_march_sample(bottom_uv + hit * duv, elevation(hit / layers), elevation_at(q, bottom_uv + hit * duv), EXPLAIN_INTERPOLATED);
#endif
#ifdef POM_REFINE
            float g = hit - layers * height_at(q, bottom_uv + hit * duv);
            if (g > 0.0) {
                above = hit;
                gap_above = g;
            } else {
                below = hit;
                gap_below = g;
            }
            hit = mix(above, below, gap_above / (gap_above - gap_below));
#ifdef DEBUG_EXPLAIN
            explain_march_sample(bottom_uv + hit * duv, elevation(hit / layers), elevation_at(q, bottom_uv + hit * duv), EXPLAIN_REFINED);
#endif
#endif
        }
#endif
        e_hit = mix(elevation(hit / layers), 0.0, fade);
        s.uv += e_hit * per_elevation;
        // the shadow's start: the ray's height at the hit, exact where fade = 0 (the shadow
        // fades out with the same weight where the uv moves towards the polygon's own)
        march_hit_h = hit / layers;
#ifdef DEBUG_EXPLAIN
        explain_march_hit.xyz = vec3(s.uv, e_hit);
#endif
    }
#ifdef RELIEF_DEPTH_WRITE
    gl_FragDepth = relief_window_depth(e_hit, world_scale, f);
#endif
}
#define STAGE_PARALLAX apply_parallax_occlusion
