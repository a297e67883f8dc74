#version 410 core
// The homework's usual mistakes, drawn by `bumpkit homework check` to recognise what a
// student's picture shows (ggsample09-answer.frag is the right answer; docs/lecture/10-ggsample09.md).
// Same constants, interface and lighting as ggsample09.frag; the defines pick the mistake:
//   MISTAKE_FLAT               nn stays vec3(0, 0, 1): the normal map is not used
//   DECODE_SCALE, DECODE_BIAS  nn = texel * scale + bias (2, -1 decodes an 8-bit map;
//                              1, 0 reads a float map, which stores n itself)
//   NORMAL_SIGN                a vec3 the decoded normal is multiplied by (flipped axes)
//   MISTAKE_NOT_NORMALIZED     the decoded normal used without normalize()
//   MISTAKE_HIGHLIGHT_EVERYWHERE  no step(height, 0): highlights on land as well

#ifndef DECODE_SCALE
#define DECODE_SCALE 2.0
#endif
#ifndef DECODE_BIAS
#define DECODE_BIAS -1.0
#endif
#ifndef NORMAL_SIGN
#define NORMAL_SIGN vec3(1.0)
#endif

const vec4 lamb = vec4(0.2, 0.2, 0.2, 1.0);
const vec4 ldiff = vec4(1.0, 1.0, 1.0, 0.0);
const vec4 lspec = vec4(1.0, 1.0, 1.0, 0.0);
const vec4 kamb = vec4(0.6, 0.6, 0.6, 1.0);
const vec4 kdiff = vec4(0.6, 0.6, 0.6, 1.0);
const vec4 kspec = vec4(0.4, 0.4, 0.4, 1.0);
const float kshi = 40.0;

in vec3 l;
in vec3 h;
in vec2 tc;

uniform sampler2D color;
uniform sampler2D normal;

out vec4 fc;

void main(void)
{
#ifdef MISTAKE_FLAT
  vec3 nn = vec3(0.0, 0.0, 1.0);
#elif defined(MISTAKE_NOT_NORMALIZED)
  vec3 nn = (texture(normal, tc).xyz * DECODE_SCALE + DECODE_BIAS) * NORMAL_SIGN;
#else
  vec3 nn = normalize(texture(normal, tc).xyz * DECODE_SCALE + DECODE_BIAS) * NORMAL_SIGN;
#endif
  vec3 nl = normalize(l);
  vec3 nh = normalize(h);

  vec4 iamb = kamb * lamb;
  vec4 idiff = max(dot(nn, nl), 0.0) * kdiff * ldiff;
  vec4 ispec = pow(max(dot(nn, nh), 0.0), kshi) * kspec * lspec;

#ifdef MISTAKE_HIGHLIGHT_EVERYWHERE
  float shine = 1.0;
#else
  float shine = step(texture(normal, tc).w, 0.0);
#endif
  fc = texture(color, tc) * (iamb + idiff) + shine * ispec;
}
