#version 410 core
//
// ggsample09.frag: fragment shader of the lecture's homework program ggsample09
// (written by `bumpkit homework init` from the program's facts, docs/lecture/10-ggsample09.md).
//
// Homework: add bump mapping. The normal map on texture unit 1 holds the tangent-space
// normal n of the surface as 0.5 n + 0.5 in its RGB and the height in its alpha.
// Use it instead of the flat normal nn below, then run `bumpkit homework check`.
//

// Light
const vec4 lamb = vec4(0.2, 0.2, 0.2, 1.0);   // ambient intensity
const vec4 ldiff = vec4(1.0, 1.0, 1.0, 0.0);  // diffuse intensity
const vec4 lspec = vec4(1.0, 1.0, 1.0, 0.0);  // specular intensity

// Material
const vec4 kamb = vec4(0.6, 0.6, 0.6, 1.0);   // ambient reflectance
const vec4 kdiff = vec4(0.6, 0.6, 0.6, 1.0);  // diffuse reflectance
const vec4 kspec = vec4(0.4, 0.4, 0.4, 1.0);  // specular reflectance
const float kshi = 40.0;                      // shininess

// Interpolated from the vertex shader (tangent space)
in vec3 l;                      // light vector
in vec3 h;                      // half vector
in vec2 tc;                     // texture coordinate

// Texture units: colour map on 0, normal map (alpha = height) on 1
uniform sampler2D color;
uniform sampler2D normal;

// The fragment's colour
out vec4 fc;

void main(void)
{
  vec3 nn = vec3(0.0, 0.0, 1.0);  // the surface normal in tangent space: still flat
  vec3 nl = normalize(l);
  vec3 nh = normalize(h);

  vec4 iamb = kamb * lamb;
  vec4 idiff = max(dot(nn, nl), 0.0) * kdiff * ldiff;
  vec4 ispec = pow(max(dot(nn, nh), 0.0), kshi) * kspec * lspec;

  // highlights only where the height is 0 (the seas)
  fc = texture(color, tc) * (iamb + idiff) + step(texture(normal, tc).w, 0.0) * ispec;
}
