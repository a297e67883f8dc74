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
// mip level lod_fade_start over lod_fade_range levels, and beyond it the march takes no
// step (its first gap is 0; chunks/lod_fade.glsl). Nothing else branches: a software
// rasteriser runs both sides of a branch whose pixels disagree.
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
const float POM_NO_GAP = 1e30;        // the gap above the first sample, which has none

void apply_parallax_occlusion(inout Surface s, ShadingFrame f)
{
    HeightLookup q = height_lookup(s.uv);
#ifdef RELIEF_DEPTH_WRITE
    float world_scale = texture_world_scale();  // derivatives: before the loop
#endif
    float fade = lod_fade(q.lod);
#ifdef DEBUG_EXPLAIN
    explain_march_hit = vec4(s.uv, 0.0, q.lod);
    explain_march_fade = fade;
#endif
    float layers = clamp(floor(mix(pom_max_layers, pom_min_layers, clamp(f.view.z, 0.0, 1.0)) + 0.5), 1.0, POM_LAYER_LIMIT);
    // the march counts in layers: the ray's k = layers (e - bias) / scale is `layers` at
    // the top of the volume and 0 at its bottom (whole numbers: no rounding drift), and
    // the ray is above the surface where k > layers h(uv)
    vec2 per_elevation = uv_per_elevation(f.view);
    vec2 duv = (height_scale / layers) * per_elevation;  // uv per layer
    vec2 bottom_uv = s.uv + height_bias * per_elevation;  // where the ray meets k = 0
    float k = layers;
    vec2 uv = bottom_uv + layers * duv;
    // > 0: above the surface. Where the fade is complete the gap is 0 (the top is the
    // hit, no march): the far-field skip without a branch around the march, which a
    // software rasteriser pays for on every pixel
    float gap = fade < 1.0 ? k - layers * height_at(q, uv) : 0.0;
    // heights are in [0, 1] (clamped on upload, render/scene_textures.py): the gap at the
    // top is >= 0, and k = 0, the bottom, is never above the surface, so the march stops
    // there at the latest
    float previous_gap = POM_NO_GAP;  // no sample above yet: the interpolation keeps k
#ifdef DEBUG_EXPLAIN
    if (fade < 1.0) {  // the record is the march's: none where it is skipped
        explain_march_ray = vec4(per_elevation, height_scale / layers, layers);
        explain_march_sample(uv, elevation(k / layers), elevation((k - gap) / layers), EXPLAIN_LAYER);
    }
#endif
    while (gap > 0.0) {
        previous_gap = gap;
        k -= 1.0;
        uv -= duv;
        gap = k - layers * height_at(q, uv);
#ifdef DEBUG_EXPLAIN
        explain_march_sample(uv, elevation(k / layers), elevation((k - gap) / layers), EXPLAIN_LAYER);
#endif
    }
    float hit = k;  // in layers above the bottom
#ifdef POM_INTERPOLATE
    // the gap is linear between k + 1 (previous_gap > 0) and k (gap <= 0) and vanishes at
    //   hit = mix(k + 1, k, previous_gap / (previous_gap - gap)) = k - gap / (previous_gap - gap);
    // where the first sample was on the surface (gap = 0, previous_gap = POM_NO_GAP) that
    // is k, without a branch
    hit = k - gap / (previous_gap - gap);
#ifdef DEBUG_EXPLAIN
    if (previous_gap < POM_NO_GAP)
        explain_march_sample(bottom_uv + hit * duv, elevation(hit / layers), elevation_at(q, bottom_uv + hit * duv), EXPLAIN_INTERPOLATED);
#endif
#ifdef POM_REFINE
    {
        float above = k + 1.0;
        float gap_above = previous_gap;
        float below = k;
        float gap_below = gap;
        float g = hit - layers * height_at(q, bottom_uv + hit * duv);
        if (g > 0.0) {
            above = hit;
            gap_above = g;
        } else {
            below = hit;
            gap_below = g;
        }
        hit = below - gap_below * (above - below) / (gap_above - gap_below);
#ifdef DEBUG_EXPLAIN
        if (previous_gap < POM_NO_GAP)
            explain_march_sample(bottom_uv + hit * duv, elevation(hit / layers), elevation_at(q, bottom_uv + hit * duv), EXPLAIN_REFINED);
#endif
    }
#endif
#endif
    // uv(e_hit) = s.uv + e_hit per_elevation with e_hit = elevation(hit / layers) is
    // bottom_uv + hit duv; the fade blends it back to the polygon's own uv
    s.uv = mix(bottom_uv + hit * duv, s.uv, fade);
    // the shadow's start: the ray's height at the hit, exact where fade = 0 (the shadow
    // fades out with the same weight where the uv moves towards the polygon's own)
    march_hit_h = hit / layers;
#if defined(RELIEF_DEPTH_WRITE) || defined(DEBUG_EXPLAIN)
    float e_hit = mix(elevation(hit / layers), 0.0, fade);
#endif
#ifdef DEBUG_EXPLAIN
    if (fade < 1.0)
        explain_march_hit.xyz = vec3(s.uv, e_hit);
#endif
#ifdef RELIEF_DEPTH_WRITE
    gl_FragDepth = relief_window_depth(e_hit, world_scale, f);
#endif
}
#define STAGE_PARALLAX apply_parallax_occlusion
