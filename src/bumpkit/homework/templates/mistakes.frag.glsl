#version 410 core
// The homework's usual mistakes, drawn by `bumpkit homework check` to recognise what a
// student's picture shows (docs/lecture/10-ggsample09.md). Same constants, interface and lighting as
// ggsample09.frag. Exactly one MISTAKE_* define picks the mistake; without one, or with
// one that would be the right answer for the normal map's format, the file does not
// compile: no way of assembling it draws the answer.
//   SIGNED_NORMAL_MAP             the normal map is a float one storing n itself (else
//                                 an 8-bit one storing 0.5 n + 0.5)
//   MISTAKE_FLAT                  nn stays vec3(0, 0, 1): the normal map is not used
//   MISTAKE_GREEN_INVERTED        the decoded normal's y has the wrong sign
//   MISTAKE_RED_INVERTED          its x has the wrong sign
//   MISTAKE_RED_GREEN_INVERTED    both
//   MISTAKE_NOT_DECODED           an 8-bit texel used as the normal (no * 2.0 - 1.0)
//   MISTAKE_DECODED_SIGNED        a float map's texel decoded as if it were 8-bit
//   MISTAKE_NOT_NORMALIZED        the decoded normal used without normalize()
//   MISTAKE_HIGHLIGHT_EVERYWHERE  no step(height, 0): highlights on land as well
//   MISTAKE_COLOR_AS_NORMAL       the colour map read as the normal (texture(color, tc))
//   MISTAKE_NORMALIZED_BEFORE_DECODE  normalize() of the 8-bit texel, then * 2.0 - 1.0

#if defined(MISTAKE_NOT_DECODED) && defined(SIGNED_NORMAL_MAP)
#error "MISTAKE_NOT_DECODED on a float normal map is the answer, not a mistake"
#endif
#if defined(MISTAKE_DECODED_SIGNED) && !defined(SIGNED_NORMAL_MAP)
#error "MISTAKE_DECODED_SIGNED on an 8-bit normal map is the answer, not a mistake"
#endif
#if defined(MISTAKE_NOT_NORMALIZED) && defined(SIGNED_NORMAL_MAP)
#error "MISTAKE_NOT_NORMALIZED on a float normal map (n is stored unit length) is the answer, not a mistake"
#endif

#if defined(MISTAKE_NORMALIZED_BEFORE_DECODE) && defined(SIGNED_NORMAL_MAP)
#error "MISTAKE_NORMALIZED_BEFORE_DECODE needs an 8-bit normal map: a float one is not decoded, not a mistake of this kind"
#endif

#ifdef SIGNED_NORMAL_MAP
#define DECODE(texel) (texel)
#else
#define DECODE(texel) ((texel) * 2.0 - 1.0)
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
  vec3 texel = texture(normal, tc).xyz;
  float shine = step(texture(normal, tc).w, 0.0);
#if defined(MISTAKE_FLAT)
  vec3 nn = vec3(0.0, 0.0, 1.0);
#elif defined(MISTAKE_GREEN_INVERTED)
  vec3 nn = normalize(DECODE(texel)) * vec3(1.0, -1.0, 1.0);
#elif defined(MISTAKE_RED_INVERTED)
  vec3 nn = normalize(DECODE(texel)) * vec3(-1.0, 1.0, 1.0);
#elif defined(MISTAKE_RED_GREEN_INVERTED)
  vec3 nn = normalize(DECODE(texel)) * vec3(-1.0, -1.0, 1.0);
#elif defined(MISTAKE_NOT_DECODED)
  vec3 nn = normalize(texel);
#elif defined(MISTAKE_DECODED_SIGNED)
  vec3 nn = normalize(texel * 2.0 - 1.0);
#elif defined(MISTAKE_NOT_NORMALIZED)
  vec3 nn = DECODE(texel);
#elif defined(MISTAKE_HIGHLIGHT_EVERYWHERE)
  vec3 nn = normalize(DECODE(texel));
  shine = 1.0;
#elif defined(MISTAKE_COLOR_AS_NORMAL)
  vec3 nn = normalize(DECODE(texture(color, tc).xyz));
#elif defined(MISTAKE_NORMALIZED_BEFORE_DECODE)
  vec3 nn = normalize(texel) * 2.0 - 1.0;
#else
#error "define one MISTAKE_*: this file draws the homework's mistakes, never its answer"
#endif
  vec3 nl = normalize(l);
  vec3 nh = normalize(h);

  vec4 iamb = kamb * lamb;
  vec4 idiff = max(dot(nn, nl), 0.0) * kdiff * ldiff;
  vec4 ispec = pow(max(dot(nn, nh), 0.0), kshi) * kspec * lspec;

  fc = texture(color, tc) * (iamb + idiff) + shine * ispec;
}
