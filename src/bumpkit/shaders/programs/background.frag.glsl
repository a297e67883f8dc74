#version 410 core
// The environment behind the scene: the eye-space ray of the pixel (inverse projection),
// turned into the world, looked up in the prefiltered chain's sharpest level and written
// opaque (alpha 1: the environment covers the whole picture), tone mapped and encoded as
// the glTF core's surfaces are (common/color.glsl), whichever core lights them.
#include "common/environment.glsl"
#include "common/color.glsl"

uniform mat4 inverse_projection;
in vec2 ndc;
layout (location = 0) out vec4 fc;

void main()
{
    vec4 eye = inverse_projection * vec4(ndc, 1.0, 1.0);
    vec3 d = eye_to_world * normalize(eye.xyz / eye.w);
#ifdef OUTPUT_LINEAR_LIGHT
    fc = vec4(environment_radiance(normalize(d), 0.0), 1.0);  // behind a transmissive surface
#else
    fc = vec4(display_encode(environment_radiance(normalize(d), 0.0)), 1.0);
#endif
}
