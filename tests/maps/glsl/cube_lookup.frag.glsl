#version 410 core
// Sample a cube map in the direction stored at this pixel of `directions` (test helper:
// checks that bumpkit's normalisation cube map is laid out as OpenGL samples it).
uniform samplerCube cube;
uniform sampler2D directions;
out vec4 fc;
void main() {
    vec3 d = texelFetch(directions, ivec2(gl_FragCoord.xy), 0).xyz;
    fc = vec4(texture(cube, d).xyz, 1.0);
}
