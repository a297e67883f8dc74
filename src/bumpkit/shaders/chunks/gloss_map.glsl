// Gloss map ("shininess map", docs/lecture/02-material-mapping.md): the texel g in [0, 1] sets K_shi.
//   linear:      K_shi = mix(gloss_min, gloss_max, g)
//   logarithmic: K_shi = gloss_min * (gloss_max / gloss_min)^g   (GLOSS_LINEAR off)
// The logarithmic mapping spends the texel's 8 bits evenly over highlight sizes.
// Shared by the per-pixel chunk and the per-vertex (Gouraud) path, which reads the map
// at the vertices only, so a gloss map's detail is lost there (the lecture's point).
#include "common/samplers.glsl"

uniform float gloss_min = 1.0;
uniform float gloss_max = 128.0;

float gloss_to_shininess(float g)
{
#ifdef GLOSS_LINEAR
    return mix(gloss_min, gloss_max, g);
#else
    return gloss_min * pow(gloss_max / gloss_min, g);
#endif
}
