// BASELINE, not a bumpkit technique: parallax occlusion mapping as the LearnOpenGL tutorial
// ("Parallax Mapping", Joey de Vries, its parallax-occlusion shader) computes it, restated
// step for step for the benchmark and the accuracy report to measure bumpkit's POM against
// (chunks/parallax_occlusion.frag.glsl). What it reproduces:
// - the depth map d = 1 - h below the polygon, scaled by height_scale (no bias);
// - layers = mix(pom_max_layers, pom_min_layers, |v.z|), not rounded (8 to 32 by default,
//   the tutorial's constants), each layer 1 / layers of the depth;
// - the march from the polygon's own texture coordinate (layer depth 0): while the layer
//   is above the depth map, step uv by P / layers with P = v.xy / v.z * height_scale and
//   add one layer; every lookup is texture(), i.e. implicit derivatives inside the loop;
// - after the loop one more lookup at the sample before the crossing, and the two depth
//   differences a = d_after - depth, b = d_before - depth + layer interpolated:
//   uv = uv_before * w + uv_after * (1 - w), w = a / (a - b);
// - fragments whose uv leaves [0, 1] are discarded (the tutorial's single quad; on a mesh
//   whose uv repeats the map, such as the atlas's sphere, the unit square is the tile the
//   polygon's own uv lies in, which on the tutorial's quad is its [0, 1]);
// - shading outside the march in tangent space with the vertex stage's interpolated light
//   and eye vectors, h = normalize(l + v) per pixel and the normal map's normal, Blinn-Phong
//   (TANGENT_SPACE_SHADING, common/shading_frame.glsl), with bumpkit's material constants
//   in place of the tutorial's 0.1 / 1 / 0.2 / 32 so that its pictures compare with the
//   reference's; no shadows, no LOD fade, no depth write.
// Tangent space to texture space is (x, -y), as everywhere in bumpkit (the tutorial's
// bitangent points the other way along t).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/samplers.glsl"
#include "chunks/explain_record.glsl"

uniform float height_scale = 0.05;
uniform float pom_min_layers = 8.0;
uniform float pom_max_layers = 32.0;

void apply_pom_learnopengl(inout Surface s, ShadingFrame f)
{
    vec3 v = f.view;
    float layers = mix(pom_max_layers, pom_min_layers, abs(v.z));
    float layer_depth = 1.0 / layers;
    float depth = 0.0;
    vec2 shift = vec2(v.x, -v.y) / v.z * height_scale;  // P: the uv shift at depth 1
    vec2 delta = shift / layers;
    vec2 uv = s.uv;
    vec2 tile = floor(s.uv);
    float map_depth = 1.0 - texture(height_map, uv).r;
#ifdef DEBUG_EXPLAIN
    // in bumpkit's height model: elevation = -depth * height_scale (bias -height_scale)
    explain_march_ray = vec4(vec2(v.x, -v.y) / v.z, layer_depth * height_scale, layers);
    explain_march_sample(uv, -depth * height_scale, -map_depth * height_scale, EXPLAIN_LAYER);
#endif
    while (depth < map_depth) {
        uv -= delta;
        map_depth = 1.0 - texture(height_map, uv).r;
        depth += layer_depth;
#ifdef DEBUG_EXPLAIN
        explain_march_sample(uv, -depth * height_scale, -map_depth * height_scale, EXPLAIN_LAYER);
#endif
    }
    vec2 previous = uv + delta;
    float after = map_depth - depth;
    float before = (1.0 - texture(height_map, previous).r) - depth + layer_depth;
    float w = after / (after - before);
    s.uv = previous * w + uv * (1.0 - w);
#ifdef DEBUG_EXPLAIN
    float hit = -(depth - w * layer_depth) * height_scale;
    explain_march_sample(s.uv, hit, (texture(height_map, s.uv).r - 1.0) * height_scale, EXPLAIN_INTERPOLATED);
    explain_march_hit = vec4(s.uv, hit, -1.0);
#endif
    vec2 in_tile = s.uv - tile;
    if (in_tile.x > 1.0 || in_tile.y > 1.0 || in_tile.x < 0.0 || in_tile.y < 0.0)
        discard;
}
#define STAGE_PARALLAX apply_pom_learnopengl
