// The fragment stage's view of the tangent frame: unit light, half and view vectors in
// tangent space for the chunks, and the space the final shading happens in.
//
// Lecture path (default, §5.7): l and h were transformed into tangent space per vertex
// and are renormalised here.
// MikkTSpace path (USE_VERTEX_TANGENT): the frame is rebuilt per pixel from the
// interpolated, unnormalised normal and tangent, b = w (n x t), and the perturbed normal
// n' = normalize(x t + y b + z n) is lit in eye space, as bakers that use MikkTSpace expect.
// Vertex tangent space (USE_VERTEX_TANGENT with TANGENT_SPACE_SHADING, the parallax
// family's default): the vertex stage's tangent-space light and eye vectors, taken in the
// mesh's own frame, are interpolated and the shading stays in tangent space, as in the
// lecture path (and the LearnOpenGL tutorial). The eye vector arrives unnormalised (the
// vector to the eye, linear across a flat triangle) and h = normalize(l + v) is formed per
// pixel, so on a flat face every vector is the per-pixel frame's; on a curved mesh the
// frame is interpolated instead of rebuilt. It saves the per-pixel frame: three
// interpolated vectors, a cross product and a matrix product per pixel (about a fifth of
// normal mapping's frame on llvmpipe, bumpkit bench --only parallax).
#include "common/material.glsl"
#include "common/surface.glsl"
#include "common/lighting.glsl"
#ifdef LIGHTING_PBR
#include "common/pbr.glsl"
#endif
#include "common/tangent_space.glsl"
#ifdef PUNCTUAL_LIGHTS
#include "common/punctual_lights.glsl"
#endif

in vec3 l;
in vec3 h;
in vec3 view_ts;
in vec3 light_ts_raw;
in vec2 tc;
in vec3 position_eye;
in vec3 normal_eye;
in vec4 tangent_eye;
#ifdef USE_VERTEX_COLOR
in vec4 surface_color;
#endif
#ifdef USE_TEXCOORD_1
in vec2 tc1;  // the second texture coordinate set (glTF TEXCOORD_1), common/texture_coordinates.glsl
#endif

struct ShadingFrame {
    vec3 l;          // tangent space, unit
    vec3 h;          // tangent space, unit
    vec3 view;       // tangent space, unit, surface to eye
    vec3 light_raw;  // tangent space, interpolated and NOT normalised (Dot3, §5.6)
    mat3 tbn;        // tangent space -> eye space (identity in the lecture path)
};

ShadingFrame shading_frame()
{
    ShadingFrame f;
    f.light_raw = light_ts_raw;
#if defined(USE_VERTEX_TANGENT) && !defined(TANGENT_SPACE_SHADING)
    vec3 n = normal_eye;
    vec3 t = tangent_eye.xyz;
    vec3 b = tangent_eye.w * cross(n, t);
    f.tbn = mat3(t, b, n);
    mat3 to_tangent = transpose(mat3(normalize(t), normalize(b), normalize(n)));
    vec3 v = normalize(-position_eye);
    f.l = normalize(to_tangent * light_eye);
    f.view = normalize(to_tangent * v);
    f.h = normalize(f.l + f.view);
#elif defined(USE_VERTEX_TANGENT)
    // TANGENT_SPACE_SHADING: the frame is built only where the glTF core needs it (eye space)
    f.tbn = mat3(tangent_eye.xyz, tangent_eye.w * cross(normal_eye, tangent_eye.xyz), normal_eye);
    f.l = normalize(l);
    f.view = normalize(view_ts);
    f.h = normalize(f.l + f.view);
#else
    f.tbn = mat3(1.0);
    f.l = normalize(l);
    f.h = normalize(h);
    f.view = normalize(view_ts);
#endif
    return f;
}

// Tangent space -> eye space at this pixel: the interpolated mesh frame (MikkTSpace), or
// the lecture's sphere frame rebuilt from the interpolated normal (what the vertex stage
// built per vertex, common/tangent_space.glsl).
mat3 tangent_to_eye(ShadingFrame f)
{
#ifdef USE_VERTEX_TANGENT
    return f.tbn;
#else
    return transpose(sphere_tangent_basis(normalize(normal_eye)));
#endif
}

// Shade a finished surface with the lighting core the technique was built with:
// LIGHTING_PBR glTF's BRDF (common/pbr.glsl) in eye space, otherwise the lecture's
// Blinn-Phong in the frame's lighting space. A double-sided surface seen from behind is
// lit as its back: the normal turns round (glTF doubleSided).
vec4 shade_lit(Surface s, ShadingFrame f)
{
#ifdef DOUBLE_SIDED
    if (!gl_FrontFacing)
        s.normal = -s.normal;
#endif
#if defined(LIGHTING_PBR) && defined(MATERIAL_CLEARCOAT)
    // the coat lies over the base's normal map: it takes the surface's own normal, or its
    // own normal texture's in the same tangent frame (KHR_materials_clearcoat)
    pbr_coat_normal = layer_clearcoat_normal();
#ifdef DOUBLE_SIDED
    if (!gl_FrontFacing)
        pbr_coat_normal = -pbr_coat_normal;
#endif
    pbr_coat_normal = normalize(tangent_to_eye(f) * pbr_coat_normal);
#endif
#if defined(LIGHTING_PBR) && defined(MATERIAL_TRANSMISSION)
    pbr_fragment_xy = gl_FragCoord.xy, pbr_surface_eye = position_eye;  // where the scene behind is read
#endif
#ifdef PUNCTUAL_LIGHTS
    // the file's lights, with the default light unless DEFAULT_LIGHT_OFF, in eye space
    s.normal = normalize(tangent_to_eye(f) * s.normal);
    return shade_punctual(s, normalize(-position_eye), position_eye, normalize(light_eye));
#elif defined(LIGHTING_PBR)
    vec3 n = normalize(tangent_to_eye(f) * s.normal);
    return shade_pbr(s, n, normalize(light_eye), normalize(-position_eye));
#elif defined(USE_VERTEX_TANGENT) && !defined(TANGENT_SPACE_SHADING)
    vec3 nl = normalize(light_eye);
    vec3 nh = normalize(nl + normalize(-position_eye));
    s.normal = normalize(f.tbn * s.normal);
    return shade_blinn_phong(s, nl, nh);
#else
    return shade_blinn_phong(s, f.l, f.h);
#endif
}

// The lit surface plus its emission (glTF; under a coat, the coat lies over it), or, for an unlit material
// (KHR_materials_unlit, MATERIAL_UNLIT), its base colour as it is.
vec4 shade_surface(Surface s, ShadingFrame f)
{
#ifdef MATERIAL_UNLIT
    return s.albedo;
#else
    vec4 color = shade_lit(s, f);
#if !(defined(LIGHTING_PBR) && defined(MATERIAL_CLEARCOAT))
    color.rgb += s.emission;  // under a coat, pbr_layered adds it below the coat
#endif
    return color;
#endif
}
