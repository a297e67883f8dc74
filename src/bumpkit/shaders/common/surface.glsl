// Surface: the one record every fragment chunk reads and writes.
// It starts with defaults that mean "no map": flat tangent-space normal (0, 0, 1),
// white albedo, full specular, highlights everywhere. Chunks overwrite fields they own.

struct Surface {
    vec2 uv;             // texture coordinate after any parallax offset
    vec3 normal;         // tangent-space shading normal, unit length
    vec4 albedo;         // multiplies K_amb and K_diff (the diffuse colour map, §2)
    vec4 specular;       // multiplies K_spec (the specular colour map, §2)
    float specular_mask; // 0 removes the highlight (ggsample09: only where height == 0)
};

Surface surface_defaults(vec2 uv)
{
    Surface s;
    s.uv = uv;
    s.normal = vec3(0.0, 0.0, 1.0);
    s.albedo = vec4(1.0);
    s.specular = vec4(1.0);
    s.specular_mask = 1.0;
    return s;
}
