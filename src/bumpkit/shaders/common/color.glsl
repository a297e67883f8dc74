// What the glTF core writes (docs/reference/lighting.md#colour, the one place this is described): its
// lighting is in linear light, and the result is tone mapped (TONE_MAP_ACES: Hill's ACES
// fit; TONE_MAP_NEUTRAL: Khronos PBR Neutral; neither: clamped) and sRGB-encoded with the
// exact transfer function. bumpkit.maps.color_space computes the same in numpy. The
// lecture's core writes its colours as it computes them (no decode, no encode).

vec3 srgb_encode(vec3 linear)
{
    vec3 c = clamp(linear, 0.0, 1.0);
    return mix(1.055 * pow(max(c, vec3(0.0031308)), vec3(1.0 / 2.4)) - 0.055, 12.92 * c, vec3(lessThanEqual(c, vec3(0.0031308))));
}

#ifdef TONE_MAP_ACES
vec3 tone_map(vec3 c)
{
    const mat3 aces_input = mat3(0.59719, 0.07600, 0.02840, 0.35458, 0.90834, 0.13383, 0.04823, 0.01566, 0.83777);
    const mat3 aces_output = mat3(1.60475, -0.10208, -0.00327, -0.53108, 1.10813, -0.07276, -0.07367, -0.00605, 1.07602);
    vec3 v = aces_input * c;
    v = (v * (v + 0.0245786) - 0.000090537) / (v * (0.983729 * v + 0.4329510) + 0.238081);
    return clamp(aces_output * v, 0.0, 1.0);
}
#endif
#ifdef TONE_MAP_NEUTRAL
vec3 tone_map(vec3 c)
{
    const float start = 0.8 - 0.04;
    const float desaturation = 0.15;
    float x = min(c.r, min(c.g, c.b));
    c -= x < 0.08 ? x - 6.25 * x * x : 0.04;
    float peak = max(c.r, max(c.g, c.b));
    if (peak < start)
        return c;
    const float d = 1.0 - start;
    float new_peak = 1.0 - d * d / (peak + d - start);
    c *= new_peak / peak;
    float g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    return mix(c, vec3(new_peak), g);
}
#endif
#if !defined(TONE_MAP_ACES) && !defined(TONE_MAP_NEUTRAL)
vec3 tone_map(vec3 c)
{
    return c;
}
#endif

vec3 display_encode(vec3 linear)
{
    return srgb_encode(tone_map(linear));
}
