// Specular colour map ("highlight map", docs/lecture/02-material-mapping.md): the texel multiplies K_spec,
// usually grey; coloured for metals. Unit 2.
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/samplers.glsl"

void apply_specular_map(inout Surface s, ShadingFrame f)
{
    s.specular = texture(specular_map, s.uv);
}
#define STAGE_SPECULAR apply_specular_map
