// The glTF core's table over (n.v, perceptual roughness), unit 10 (bumpkit.render.environment.brdf_table,
// docs/reference/lighting.md#image-based-lighting): R, G the split sum's (A, B), B the sheen's albedo E.
uniform sampler2D brdf_lut;  // unit 10
vec2 environment_split_sum(float nv, float roughness) { return texture(brdf_lut, vec2(nv, roughness)).rg; }
float sheen_directional_albedo(float nv, float sheen_roughness) { return texture(brdf_lut, vec2(nv, sheen_roughness)).b; }
