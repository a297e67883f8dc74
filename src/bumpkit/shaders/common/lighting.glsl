// Blinn-Phong, the lighting core every technique shares (docs/lecture/01-lighting.md):
//   I_amb  = K_amb (x) L_amb
//   I_diff = max(N.L, 0) K_diff (x) L_diff
//   I_spec = max(N.H, 0)^K_shi K_spec (x) L_spec
// written term for term as ggsample09.frag does, so its frames are reproduced exactly
// (the products K (x) L arrive precomputed, see material.glsl).
#include "common/material.glsl"
#include "common/surface.glsl"

// The intensities without the maps' colours: the per-vertex (Gouraud, §2) path uses
// these alone; the per-pixel path multiplies in the albedo and specular maps.
void blinn_phong_terms(vec3 nn, vec3 nl, vec3 nh, float shininess, out vec4 diffuse, out vec4 specular)
{
    vec4 iamb = ambient_term;
    vec4 idiff = max(dot(nn, nl), 0.0) * diffuse_factor;
    diffuse = iamb + idiff;
    specular = pow(max(dot(nn, nh), 0.0), shininess) * specular_factor;
}

// nl, nh: unit light and half vectors in the same space as s.normal.
vec4 shade_blinn_phong(Surface s, vec3 nl, vec3 nh)
{
    vec3 nn = s.normal;
    vec4 iamb = ambient_term * s.occlusion;  // glTF occlusion (1 everywhere else)
    vec4 idiff = s.light * max(dot(nn, nl), 0.0) * diffuse_factor;
    vec4 ispec = s.light * pow(max(dot(nn, nh), 0.0), s.shininess) * specular_factor * s.specular;
    return s.albedo * (iamb + idiff) + s.specular_mask * ispec;
}
