#version 410 core
// The viewer's compositor, vertex stage: one triangle that covers the viewport, made from
// gl_VertexID alone (no vertex buffer): (0, 0), (2, 0), (0, 2) in viewport units.

void main()
{
    vec2 corner = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
