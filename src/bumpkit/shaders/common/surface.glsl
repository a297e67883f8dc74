// Surface: the one record every fragment chunk reads and writes.
// It starts with defaults that mean "no map": flat tangent-space normal (0, 0, 1),
// white albedo, full specular, the material's K_shi, highlights everywhere, no shadow, and
// for the glTF core (common/pbr.glsl) the catalogue's metallic and roughness.
// Chunks overwrite the fields they own; none relies on a local it did not declare.
#include "common/material.glsl"

struct Surface {
    vec2 uv;             // texture coordinate after any animation or parallax offset
    vec3 normal;         // tangent-space shading normal, unit length
    vec4 albedo;         // multiplies K_amb and K_diff (diffuse colour map, §2); .a = alpha
    vec4 specular;       // multiplies K_spec (specular colour map, §2)
    float shininess;     // K_shi (gloss map, §2)
    float specular_mask; // 0 removes the highlight (ggsample09: only where height == 0)
    float light;         // 1 lit, 0 in the self-shadow of the height field (§7, §8)
    float metallic;      // glTF core: 0 dielectric, 1 metal
    float roughness;     // glTF core: perceptual roughness (alpha = roughness^2)
    float occlusion;     // glTF occlusion: 1 open, 0 closed (ambient and environment light)
    vec3 emission;       // glTF emission, added by either core
};

Surface surface_defaults(vec2 uv)
{
    Surface s;
    s.uv = uv;
    s.normal = vec3(0.0, 0.0, 1.0);
    s.albedo = vec4(1.0);
    s.specular = vec4(1.0);
    s.shininess = kshi;
    s.specular_mask = 1.0;
    s.light = 1.0;
    s.metallic = metallic;
    s.roughness = roughness;
    s.occlusion = 1.0;
    s.emission = vec3(0.0);
    return s;
}
