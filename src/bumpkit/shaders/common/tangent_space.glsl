// Tangent-space bases (docs/lecture/05-bump-mapping.md#53-tangent-space, docs/lecture/05-bump-mapping.md#57-normal-mapping-in-shaders).
//
// The lecture's sphere formula: t = normalize(n.z, 0, -n.x), b = n x t. It is undefined at
// the poles (n.x = n.z = 0), as the lecture says; the sphere-tangent-poles preset shows it.
// Mesh tangents (MikkTSpace, glTF TANGENT): xyz the tangent, w the handedness, and
// b = w (n x t).
// The rows of the returned matrix are t, b, n, so  m * x  maps eye space to tangent space.

mat3 sphere_tangent_basis(vec3 n)
{
    vec3 t = normalize(vec3(n.z, 0.0, -n.x));
    vec3 b = cross(n, t);
    return transpose(mat3(t, b, n));
}

mat3 mesh_tangent_basis(vec3 n, vec4 tangent_eye)
{
    // Gram-Schmidt: a transformed tangent is not exactly orthogonal to the normal
    vec3 t = normalize(tangent_eye.xyz - n * dot(n, tangent_eye.xyz));
    vec3 b = tangent_eye.w * cross(n, t);
    return transpose(mat3(t, b, n));
}
