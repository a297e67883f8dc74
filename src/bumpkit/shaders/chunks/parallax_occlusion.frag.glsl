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
        float step = height_scale / layers;
        vec2 per_elevation = uv_per_elevation(f.view);
        float top = height_scale + height_bias;
        vec2 duv = step * per_elevation;
        float ray = top;
        vec2 uv = s.uv + top * per_elevation;
        float gap = ray - elevation_at(q, uv);  // > 0: above the surface
        float previous_gap = gap;
#ifdef DEBUG_EXPLAIN
        explain_march_ray = vec4(per_elevation, step, layers);
        explain_march_sample(uv, ray, ray - gap, EXPLAIN_LAYER);
#endif
        // the bottom of the volume (e = bias) is never above the surface, so the march
        // stops there at the latest; the bound only guards against heights outside [0, 1]
        float bottom = height_bias - 0.5 * step;
        while (gap > 0.0 && ray > bottom) {
            previous_gap = gap;
            ray -= step;
            uv -= duv;
            gap = ray - elevation_at(q, uv);
#ifdef DEBUG_EXPLAIN
            explain_march_sample(uv, ray, ray - gap, EXPLAIN_LAYER);
#endif
        }
        float e = ray;
#ifdef POM_INTERPOLATE
        if (previous_gap > 0.0 && gap <= 0.0) {  // else the first sample was on the surface
            float above = ray + step;
            float gap_above = previous_gap;
            float below = ray;
            float gap_below = gap;
            e = mix(above, below, gap_above / (gap_above - gap_below));
#ifdef DEBUG_EXPLAIN
            explain_march_sample(s.uv + e * per_elevation, e, elevation_at(q, s.uv + e * per_elevation), EXPLAIN_INTERPOLATED);
#endif
#ifdef POM_REFINE
            float g = e - elevation_at(q, s.uv + e * per_elevation);
            if (g > 0.0) {
                above = e;
                gap_above = g;
            } else {
                below = e;
                gap_below = g;
            }
            e = mix(above, below, gap_above / (gap_above - gap_below));
#ifdef DEBUG_EXPLAIN
            explain_march_sample(s.uv + e * per_elevation, e, elevation_at(q, s.uv + e * per_elevation), EXPLAIN_REFINED);
#endif
#endif
        }
#endif
        e_hit = mix(e, 0.0, fade);
        s.uv += e_hit * per_elevation;
#ifdef DEBUG_EXPLAIN
        explain_march_hit.xyz = vec3(s.uv, e_hit);
#endif
    }
#ifdef RELIEF_DEPTH_WRITE
    gl_FragDepth = relief_window_depth(e_hit, world_scale, f);
#endif
}
#define STAGE_PARALLAX apply_parallax_occlusion
