#version 410 core
// Tessellation evaluation of the displacement program (docs/lecture/09-displacement-mapping.md): the new vertex
// is interpolated from the patch, moved along its normal by the height map
// (chunks/displacement.glsl), and given the outputs programs/surface.vert.glsl gives
// (tangent-space l, h, v, the eye-space frame), so the usual fragment chunks shade it
// from the normal map. "precise" keeps the interpolation free of fused multiply-adds that
// could round differently in the two triangles sharing an edge.
layout (triangles, equal_spacing, ccw) in;
#include "common/surface_outputs.glsl"
#include "chunks/displacement.glsl"

in vec3 patch_position[];
in vec3 patch_normal[];
in vec2 patch_uv[];
in vec4 patch_tangent[];
#ifdef USE_VERTEX_COLOR
in vec4 patch_color[];
#endif
#ifdef USE_TEXCOORD_1
in vec2 patch_uv1[];
out vec2 tc1;
#endif

#pragma bumpkit chunks

void main()
{
    vec3 w = gl_TessCoord;
    precise vec3 p = w.x * patch_position[0] + w.y * patch_position[1] + w.z * patch_position[2];
    precise vec3 n_object = w.x * patch_normal[0] + w.y * patch_normal[1] + w.z * patch_normal[2];
    precise vec2 uv = w.x * patch_uv[0] + w.y * patch_uv[1] + w.z * patch_uv[2];
    vec4 position = vec4(displaced_position(p, n_object, uv), 1.0);

    vec3 n = normalize((mg * vec4(n_object, 0.0)).xyz);
#ifdef USE_VERTEX_TANGENT
    vec4 t = w.x * patch_tangent[0] + w.y * patch_tangent[1] + w.z * patch_tangent[2];
    write_surface_outputs(position, n, vec4(t.xyz, patch_tangent[0].w), uv);
#else
    write_surface_outputs(position, n, vec4(0.0), uv);
#endif
#ifdef USE_VERTEX_COLOR
    surface_color = w.x * patch_color[0] + w.y * patch_color[1] + w.z * patch_color[2];
#endif
#ifdef USE_TEXCOORD_1
    tc1 = w.x * patch_uv1[0] + w.y * patch_uv1[1] + w.z * patch_uv1[2];
#endif
}
