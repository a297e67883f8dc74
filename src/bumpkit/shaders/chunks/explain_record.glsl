// Explain mode's recorder (output=explain, read by bumpkit.explain): the parallax chunks
// report here each point of their march down the view ray and of the shadow ray towards
// the light, each call under #ifdef DEBUG_EXPLAIN, so that the default programs are
// unchanged. A sample is a point on the ray and the surface under it: (uv, elevation of
// the ray, elevation of the surface at uv), in the height model of chunks/height_field.glsl.
// One sample is kept per draw, the explain_index-th; bumpkit.explain draws once per index
// for the pixel it explains (a few pixels around it). The counts, the march's set-up and
// its hit are kept for every pixel (the heat maps).
#ifdef DEBUG_EXPLAIN
// what a march sample is (bumpkit.explain.groups.sample_kinds reads these lines)
const float EXPLAIN_LAYER = 0.0;         // a step of the linear search (a layer, a relief step)
const float EXPLAIN_INTERPOLATED = 1.0;  // POM's interpolation between the last two samples
const float EXPLAIN_BINARY = 2.0;        // a halving of relief mapping's binary search
const float EXPLAIN_REFINED = 3.0;       // POM's regula-falsi refinement
const float EXPLAIN_LOOKUP = 4.0;        // parallax mapping's one lookup, at the polygon's point

uniform int explain_index = 0;  // which sample of each ray this draw keeps

vec4 explain_march_at = vec4(0.0);      // the kept march sample: uv, ray, surface
float explain_march_kind = -1.0;        // its kind (-1: the march has fewer samples)
int explain_march_samples = 0;          // samples taken
vec4 explain_march_ray = vec4(0.0);     // uv per unit of elevation (xy), elevation step, layers
vec4 explain_march_hit = vec4(0.0);     // the hit: uv, elevation, mip level of the lookups
float explain_march_fade = 0.0;         // LOD fade (1: no march)
vec4 explain_shadow_at = vec4(0.0);     // the kept shadow sample: uv, ray, surface
int explain_shadow_samples = 0;
vec4 explain_shadow_ray = vec4(0.0);    // uv per unit of distance (xy), distance per unit of rise, rise per sample
vec4 explain_shadow_light = vec4(0.0);  // light elevation theta, light radius, horizon (tan alpha), start elevation

void explain_march_sample(vec2 uv, float ray, float surface, float kind)
{
    if (explain_march_samples == explain_index) {
        explain_march_at = vec4(uv, ray, surface);
        explain_march_kind = kind;
    }
    explain_march_samples += 1;
}

void explain_shadow_sample(vec2 uv, float ray, float surface)
{
    if (explain_shadow_samples == explain_index)
        explain_shadow_at = vec4(uv, ray, surface);
    explain_shadow_samples += 1;
}
#endif
