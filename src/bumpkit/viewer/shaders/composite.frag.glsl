#version 410 core
// The viewer's compositor, fragment stage: the Renderer's frame(s) placed at the view's
// place in the window picture, texel for texel (texelFetch: no filtering, so the view
// shows exactly the pixels `bumpkit render` writes). In split view pixels left of the
// divider come from the left frame, the rest from the right frame, with a line drawn over
// the divider (pixels d - w .. d + w - 1 for a line half-width w).

uniform sampler2D left_frame;
uniform sampler2D right_frame;
uniform vec2 view_origin;          // lower-left corner of the view, window pixels
uniform float divider = -1.0;      // divider position, view pixels; negative: no split
uniform float divider_half_width = 1.0;
uniform vec4 divider_color = vec4(1.0, 0.8, 0.2, 1.0);

layout (location = 0) out vec4 fc;

void main()
{
    vec2 p = gl_FragCoord.xy - view_origin;   // pixel centres: i + 0.5
    ivec2 texel = ivec2(p);
    bool split = divider >= 0.0;
    fc = (split && p.x >= divider) ? texelFetch(right_frame, texel, 0) : texelFetch(left_frame, texel, 0);
    if (split && abs(p.x - divider) < divider_half_width)
        fc = divider_color;
}
