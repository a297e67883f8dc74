// Texture animation by texture coordinates (docs/lecture/03-alpha-mapping.md, "combined with texture
// animation"): UV scrolling, and a flip-book of rows x columns frames played at
// flipbook_fps, frame 0 at the top-left of the sheet, row by row.
//   scroll:    uv' = uv + uv_velocity * time
//   flip-book: k = floor(time * fps) mod (rows * columns),
//              uv' = ((k mod columns) + fract(uv.x), floor(k / columns) + fract(uv.y)) / (columns, rows)
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/animation.glsl"

uniform vec2 uv_velocity = vec2(0.1, 0.0);
uniform float flipbook_rows = 4.0;
uniform float flipbook_columns = 4.0;
uniform float flipbook_fps = 12.0;

void apply_uv_animation(inout Surface s, ShadingFrame f)
{
#ifdef UV_SCROLL
    s.uv += uv_velocity * anim_time;
#endif
#ifdef UV_FLIPBOOK
    float frames = flipbook_rows * flipbook_columns;
    float k = mod(floor(anim_time * flipbook_fps), frames);
    vec2 cell = vec2(mod(k, flipbook_columns), floor(k / flipbook_columns));
    s.uv = (cell + fract(s.uv)) / vec2(flipbook_columns, flipbook_rows);
#endif
}
#define STAGE_UV apply_uv_animation
