#version 410 core
// One triangle that covers the viewport (test helper for tests/maps).
in vec2 position;
void main() { gl_Position = vec4(position, 0.0, 1.0); }
