// Animated alpha threshold (docs/lecture/03-alpha-mapping.md, the lecture's applications: burning,
// dissolving, growing). A noise texture (the height map) is compared with a threshold
// that sweeps 0 -> 1 over the animation cycle; texels below it are discarded and a band
// of width edge_width above it glows in edge_color (the burning rim).
//   threshold = dissolve_bias + dissolve_span * t,  t = the cycle phase
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/samplers.glsl"

uniform float anim_phase = 0.0;
uniform float dissolve_bias = -0.1;
uniform float dissolve_span = 1.2;
uniform float edge_width = 0.06;
uniform vec4 edge_color = vec4(1.0, 0.45, 0.05, 1.0);

void apply_dissolve(inout Surface s, ShadingFrame f)
{
    float threshold = dissolve_bias + dissolve_span * anim_phase;
    float noise = texture(height_map, s.uv).r;
    if (noise < threshold)
        discard;
    float rim = 1.0 - smoothstep(0.0, edge_width, noise - threshold);
    s.albedo.rgb = mix(s.albedo.rgb, edge_color.rgb * 4.0, rim * edge_color.a);
}
#define STAGE_ALPHA apply_dissolve
