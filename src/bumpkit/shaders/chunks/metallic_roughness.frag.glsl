// glTF's metallic-roughness material (glTF 2.0 §3.9.2): metallic = metallic x texel.b,
// roughness = roughness x texel.g (unit 8; a white texel without a texture). The glTF core
// (common/pbr.glsl) reads them as they are. For the lecture's Blinn-Phong core they become
// its terms by bumpkit.mesh.pbr's rule, per pixel (techniques.md §1):
//   K_diff = c (1 - m),   K_spec = 0.04 (1 - m) + c m,   K_shi = clamp(2 / r^4 - 2, 1, 1024)
// (the specular factor multiplies K_spec, so a glTF material's kspec is 1).
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "common/samplers.glsl"

void apply_metallic_roughness(inout Surface s, ShadingFrame f)
{
    vec4 texel = texture(metallic_roughness_map, s.uv);
    s.metallic = clamp(metallic * texel.b, 0.0, 1.0);
    s.roughness = clamp(roughness * texel.g, 0.0, 1.0);
#ifndef LIGHTING_PBR
    float m = s.metallic;
    float alpha = max(s.roughness * s.roughness, 1e-6);  // as mesh/pbr.py clamps it
    float alpha2 = alpha * alpha;
    s.specular = vec4(mix(vec3(0.04), s.albedo.rgb, m), 1.0);
    s.albedo.rgb *= 1.0 - m;
    s.shininess = clamp(2.0 / alpha2 - 2.0, 1.0, 1024.0);
#endif
}
#define STAGE_MATERIAL apply_metallic_roughness
