// The height field that parallax, POM and relief mapping march through (docs/lecture/index.md#beyond-bump-mapping,
// §6-§8). One geometric model for all of them and for the numpy ground truth
// (bumpkit.analysis):
//
//   the surface point of texture coordinate uv lies at the elevation
//       e(uv) = height_scale * h(uv) + height_bias
//   above the polygon, along its normal, in texture units (1 = the texture's width on
//   the surface). bias = -scale puts h = 1 flush with the polygon and carves the rest,
//   (1 - h) * scale, into it (LearnOpenGL's depth-map convention); bias = -scale / 2
//   centres the relief on the polygon (Welsh's parallax).
//
// Tangent space to texture space: x is +s and the bitangent y points UP the image, i.e.
// towards t = 0, so a tangent-space step (x, y) moves uv by (x, -y). The view ray that
// crosses the polygon at uv0 (v = unit vector from the surface to the eye) is at
// elevation e above the point
//       uv(e) = uv0 + e * (v.x, -v.y) / v.z.
#include "common/samplers.glsl"

uniform float height_scale = 0.05;
uniform float height_bias = -0.05;

// Below this v.z (about 89 degrees from the normal) offsets stop growing: the ray would
// otherwise travel across the whole texture for a fragment seen exactly edge-on.
const float HEIGHT_MIN_COS = 0.02;

vec2 tangent_to_uv(vec2 xy)
{
    return vec2(xy.x, -xy.y);
}

float elevation(float h)
{
    return height_scale * h + height_bias;
}

// The uv displacement per unit of elevation along the direction d (tangent space,
// pointing away from the surface): uv(e) = uv0 + e * uv_per_elevation(d).
vec2 uv_per_elevation(vec3 d)
{
    return tangent_to_uv(d.xy) / max(d.z, HEIGHT_MIN_COS);
}

// Height lookups inside a loop must not take implicit derivatives (they are undefined in
// non-uniform control flow and jump where neighbouring pixels stop at different layers,
// which picks a wrong mip level: stray pixels). The gradients are taken once, before any
// loop, at the polygon's own texture coordinate, and every lookup of the march uses the
// mip level they give:
//   lod = max(floor(log2(min(|dx|, |dy|) * size)), 0)
// - the SHORTER gradient, not the longer one trilinear filtering would pick (OpenGL 4.1
//   §3.8.11): at grazing angles a pixel's footprint is long along the view direction,
//   and the march already samples densely along it, so blurring the heights over the long
//   axis would only move the hit (the surface found would be the blurred one);
// - rounded down to a whole level: one bilinear lookup instead of trilinear's two, and
//   never blurrier than the pixel's footprint.
// MARCH_TEXTURE_LOD samples with textureLod at that level (the fastest on llvmpipe);
// otherwise textureGrad gets both gradients rescaled to 2^lod texels, which selects the
// same level.
struct HeightLookup {
    vec2 dx;
    vec2 dy;
    float lod;
};

HeightLookup height_lookup(vec2 uv)
{
    vec2 size = vec2(textureSize(height_map, 0));
    HeightLookup q;
    q.dx = dFdx(uv);
    q.dy = dFdy(uv);
    vec2 a = q.dx * size;
    vec2 b = q.dy * size;
    float xx = max(dot(a, a), 1e-20);
    float yy = max(dot(b, b), 1e-20);
    // floor(log2(|shorter|)) = floor(log2(m) / 2) with m = min(xx, yy), read exactly from m's
    // exponent bits (m >= 1e-20 is a normal float: log2(m) = e - 127 + log2(mantissa),
    // mantissa in [1, 2)); the arithmetic shift floors the halving for negative e too.
    // A software rasteriser evaluates log2 as a polynomial per pixel; this is two integer
    // operations and never off by one at a power of two
    int exponent = ((floatBitsToInt(min(xx, yy)) >> 23) & 255) - 127;
    q.lod = float(max(exponent >> 1, 0));
#ifndef MARCH_TEXTURE_LOD
    float texels = exp2(q.lod);
    q.dx *= texels * inversesqrt(xx);
    q.dy *= texels * inversesqrt(yy);
#endif
    return q;
}

float height_at(HeightLookup q, vec2 uv)
{
#ifdef MARCH_TEXTURE_LOD
    return textureLod(height_map, uv, q.lod).r;
#else
    return textureGrad(height_map, uv, q.dx, q.dy).r;
#endif
}

float elevation_at(HeightLookup q, vec2 uv)
{
    return elevation(height_at(q, uv));
}

// The height h of the point a view-ray march ended on, for the self-shadow march to start
// from (chunks/height_field_shadow.frag.glsl). A march whose hit lies on the surface to
// within its own accuracy (POM's interpolated hit, relief's bisection) sets it and
// defines MARCH_HIT_HEIGHT; the shadow then takes h0 from it instead of looking the height
// map up again at the hit (one lookup fewer per pixel). Without it (steep parallax: the hit
// is the first layer below the surface, up to a layer too deep, which would shadow the
// point by its own surface) the shadow looks h0 up.
float march_hit_h = 1.0;

