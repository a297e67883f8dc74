#version 410 core
// The environment as the picture's background (docs/reference/lighting.md#image-based-lighting): one
// triangle over the whole viewport, no vertex attributes; the fragment stage looks the
// environment up in the direction each pixel sees (programs/background.frag.glsl).
out vec2 ndc;

void main()
{
    vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));  // (0,0) (2,0) (0,2)
    ndc = corner * 2.0 - 1.0;
    gl_Position = vec4(ndc, 1.0, 1.0);
}
