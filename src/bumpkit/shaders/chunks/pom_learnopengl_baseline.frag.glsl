// BASELINE, not a bumpkit technique: parallax occlusion mapping written the way the
// LearnOpenGL tutorial ("Parallax Mapping", Joey de Vries) teaches it, restated from its
// description for the benchmark and the accuracy report to measure bumpkit's POM against
// (chunks/parallax_occlusion.frag.glsl). Its choices, kept on purpose:
// - depth d = 1 - h below the polygon, scaled by height_scale (no bias);
// - layers = mix(pom_max_layers, pom_min_layers, max(v.z, 0)), not rounded;
// - the march steps with texture(), i.e. implicit derivatives inside the loop;
// - the last two layers are interpolated; no shadows, no LOD fade, no depth write.
// Tangent space to texture space is (x, -y), as everywhere in bumpkit.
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
    float layers = mix(pom_max_layers, pom_min_layers, max(v.z, 0.0));
    float layer_depth = 1.0 / layers;
    vec2 shift = vec2(v.x, -v.y) / v.z * height_scale;  // uv shift at depth 1
    vec2 delta = shift / layers;
    vec2 uv = s.uv;
    float depth = 0.0;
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
}
#define STAGE_PARALLAX apply_pom_learnopengl
