// The glTF core's table over (n.v, perceptual roughness) on unit 10, made once by the
// renderer with or without an environment (bumpkit.render.environment.brdf_table,
// docs/reference/lighting.md#image-based-lighting): R, G the split sum's (A, B) of the
// environment's light, B KHR_materials_sheen's directional albedo E(n.v, sheen roughness).
uniform sampler2D brdf_lut;  // unit 10

vec2 environment_split_sum(float nv, float perceptual_roughness)
{
    return texture(brdf_lut, vec2(nv, perceptual_roughness)).rg;
}

float sheen_directional_albedo(float nv, float sheen_roughness)
{
    return texture(brdf_lut, vec2(nv, sheen_roughness)).b;
}
