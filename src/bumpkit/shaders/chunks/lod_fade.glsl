// Level-of-detail fade of the ray-marched techniques (docs/lecture/08-parallax-occlusion-mapping.md, Tatarchuk 2006):
// where the height map's mip level is high the relief is smaller than a pixel, so the
// march and the shadow are faded out towards plain normal mapping:
//   fade = clamp((lod - lod_fade_start) / lod_fade_range, 0, 1)   (0: full effect)
// Without LOD_FADE the fade is always 0.
uniform float lod_fade_start = 4.0;
uniform float lod_fade_range = 1.0;

float lod_fade(float lod)
{
#ifdef LOD_FADE
    return clamp((lod - lod_fade_start) / max(lod_fade_range, 1e-3), 0.0, 1.0);
#else
    return 0.0;
#endif
}
