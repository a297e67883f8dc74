// Tangent-space basis per vertex (techniques.md §5.3, §5.7).
// The sphere formula of the lecture: t = normalize(n.z, 0, -n.x), b = n x t.
// It is undefined at the poles (n.x = n.z = 0), as the lecture says.
// The rows of the returned matrix are t, b, n, so  m * x  maps eye space to tangent space.

mat3 sphere_tangent_basis(vec3 n)
{
    vec3 t = normalize(vec3(n.z, 0.0, -n.x));
    vec3 b = cross(n, t);
    return transpose(mat3(t, b, n));
}
