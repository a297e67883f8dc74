// Gouraud shading, fragment half (docs/lecture/02-material-mapping.md): the slide's
//   fc = texture(dmap, tc) * dc + texture(smap, tc) * sc
// with s.albedo and s.specular standing for the two maps.
#include "common/surface.glsl"
#include "common/shading_frame.glsl"

in vec4 dc;
in vec4 sc;

vec4 shade_gouraud(Surface s, ShadingFrame f)
{
    return s.albedo * dc + s.specular_mask * s.specular * sc;
}
#define STAGE_SHADE shade_gouraud
