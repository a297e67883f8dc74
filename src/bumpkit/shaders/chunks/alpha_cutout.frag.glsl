// Cutout by the colour map's alpha (docs/lecture/03-alpha-mapping.md): if (alpha < threshold) discard.
// A discarded fragment writes neither colour nor depth, so what is behind shows through.
// ALPHA_TO_COVERAGE instead hands a sharpened alpha to 4x MSAA coverage for smooth
// edges: a' = (a - threshold) / fwidth(a) + 0.5, so the edge is one pixel wide at any
// distance (the mip chain of the colour map keeps its coverage, see maps.coverage_mips).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"

uniform float alpha_threshold = 0.5;

void apply_alpha_cutout(inout Surface s, ShadingFrame f)
{
#ifdef ALPHA_TO_COVERAGE
    float a = (s.albedo.a - alpha_threshold) / max(fwidth(s.albedo.a), 1e-4) + 0.5;
    s.albedo.a = clamp(a, 0.0, 1.0);
    if (s.albedo.a <= 0.0)
        discard;
#else
    if (s.albedo.a < alpha_threshold)
        discard;
    s.albedo.a = 1.0;
#endif
}
#define STAGE_ALPHA apply_alpha_cutout
