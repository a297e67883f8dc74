// Diffuse colour map: the texel is K_diff's (and K_amb's) colour (docs/lecture/02-material-mapping.md).
// Reads the colour map (unit 0) at s.uv; writes s.albedo, whose alpha is the coverage.
// USE_VERTEX_COLOR (a mesh with vertex colours, glTF COLOR_0): the interpolated colour
// multiplies the texel, RGB and alpha, once: glTF's base colour = factor x texture x
// COLOR_0 (the factor is already in the colour map, see scenes/model_scene.py).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/samplers.glsl"
#include "common/texture_coordinates.glsl"

// Mirrored repeat (glTF's MIRRORED_REPEAT) done on the coordinate: 0..1 as is, 1..2 backwards.
vec2 color_coordinate(vec2 uv)
{
#ifdef COLOR_MIRROR_S
    uv.x = 1.0 - abs(mod(uv.x, 2.0) - 1.0);
#endif
#ifdef COLOR_MIRROR_T
    uv.y = 1.0 - abs(mod(uv.y, 2.0) - 1.0);
#endif
    return uv;
}

void apply_albedo_map(inout Surface s, ShadingFrame f)
{
    s.albedo = texture(color, color_coordinate(COLOR_UV(s.uv)));
#ifdef USE_VERTEX_COLOR
    s.albedo *= surface_color;
#endif
}
#define STAGE_ALBEDO apply_albedo_map
