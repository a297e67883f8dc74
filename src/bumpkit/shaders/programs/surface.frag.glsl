#version 410 core
// Fragment stage of bumpkit's surface programs. A technique's recipe lists its chunks;
// they are included at the pragma below, in order. Each chunk defines a function and
// claims one stage slot (e.g. #define STAGE_NORMAL apply_normal_map); main() calls the
// filled slots in this fixed order. Two chunks claiming one slot is a compile error.
#include "common/surface.glsl"
#include "common/lighting.glsl"
#include "common/shading_frame.glsl"
#include "common/color.glsl"
#pragma bumpkit chunks
// OUTPUT_LINEAR_LIGHT: the glTF core's light unencoded (behind a transmissive surface, render/scene_behind.py)

layout (location = 0) out vec4 fc;

void main()
{
    ShadingFrame f = shading_frame();
    Surface s = surface_defaults(tc);
#ifdef STAGE_UV
    STAGE_UV(s, f);         // texture animation: scrolling, flip-book (§3)
#endif
#ifdef STAGE_PARALLAX
    STAGE_PARALLAX(s, f);   // parallax family: move s.uv along the view ray (§6-§8)
#endif
#ifdef STAGE_ALBEDO
    STAGE_ALBEDO(s, f);     // diffuse colour map (§2)
#endif
#ifdef STAGE_ALPHA
    STAGE_ALPHA(s, f);      // alpha maps: cutout, dissolve (§3)
#endif
#ifdef STAGE_SPECULAR
    STAGE_SPECULAR(s, f);   // specular colour map (§2)
#endif
#ifdef STAGE_GLOSS
    STAGE_GLOSS(s, f);      // gloss map (§2)
#endif
#ifdef STAGE_MATERIAL
    STAGE_MATERIAL(s, f);   // glTF metallic-roughness, for either lighting core
#endif
#ifdef STAGE_HIGHLIGHT
    STAGE_HIGHLIGHT(s, f);  // where highlights may appear (ggsample09's seas)
#endif
#ifdef STAGE_NORMAL
    STAGE_NORMAL(s, f);     // the bump family's shading normal (§5)
#endif
#ifdef STAGE_SHADOW
    STAGE_SHADOW(s, f);     // self-shadowing by the height field (§7, §8)
#endif
#ifdef STAGE_SHADE
    vec4 color = STAGE_SHADE(s, f);  // a technique's own shading (Gouraud, Dot3, emboss)
#else
    vec4 color = shade_surface(s, f);
#endif
#if defined(LIGHTING_PBR) && !defined(STAGE_SHADE_ENCODED) && !defined(OUTPUT_LINEAR_LIGHT)
    color.rgb = display_encode(color.rgb);  // the glTF core lights in linear light (common/color.glsl)
#endif
#ifdef STAGE_OUTPUT
    color = STAGE_OUTPUT(s, f, color);  // decal over the shaded polygon (§3)
#endif
#ifdef OUTPUT_OPAQUE
    color.a = 1.0;  // output alpha is coverage: an opaque surface covers its pixel
#endif
    fc = color;
}
