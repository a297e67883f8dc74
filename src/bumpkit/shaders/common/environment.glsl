// Image-based lighting of the glTF core (docs/reference/lighting.md#image-based-lighting): the environment's
// irradiance from nine spherical-harmonic coefficients, E(n) / pi = sum c_i Y_i(n), its
// radiance prefiltered for GGX as an equirectangular mip chain (level k: roughness
// k / (levels - 1), unit 9), and the split-sum table (A, B) over (n.v, roughness) (unit 10,
// common/brdf_lut.glsl); bumpkit.maps.environment_light computes all three. Directions are world space, +y up;
// eye_to_world turns the eye-space vectors round. Equirect: u = 1/2 + atan(x, -z) / (2 pi),
// v = acos(y) / pi (row 0 at the top).
#include "common/brdf_lut.glsl"
uniform sampler2D environment_specular;  // unit 9
uniform vec3 sh_irradiance[9];
uniform mat3 eye_to_world = mat3(1.0);
uniform float environment_levels = 6.0;
uniform float environment_intensity = 1.0;

const float ENVIRONMENT_PI = 3.14159265358979;

vec2 environment_uv(vec3 d)
{
    return vec2(0.5 + atan(d.x, -d.z) / (2.0 * ENVIRONMENT_PI), acos(clamp(d.y, -1.0, 1.0)) / ENVIRONMENT_PI);
}

// E(n) / pi, the light a white Lambertian surface facing n reflects.
vec3 environment_irradiance(vec3 n)
{
    vec3 c = sh_irradiance[0] * 0.282095
        + sh_irradiance[1] * (0.488603 * n.y) + sh_irradiance[2] * (0.488603 * n.z) + sh_irradiance[3] * (0.488603 * n.x)
        + sh_irradiance[4] * (1.092548 * n.x * n.y) + sh_irradiance[5] * (1.092548 * n.y * n.z)
        + sh_irradiance[6] * (0.315392 * (3.0 * n.z * n.z - 1.0)) + sh_irradiance[7] * (1.092548 * n.x * n.z)
        + sh_irradiance[8] * (0.546274 * (n.x * n.x - n.y * n.y));
    return environment_intensity * max(c, vec3(0.0));
}

// The radiance seen in direction d through the GGX lobe of this perceptual roughness.
vec3 environment_radiance(vec3 d, float perceptual_roughness)
{
    float lod = clamp(perceptual_roughness, 0.0, 1.0) * (environment_levels - 1.0);
    return environment_intensity * textureLod(environment_specular, environment_uv(d), lod).rgb;
}
