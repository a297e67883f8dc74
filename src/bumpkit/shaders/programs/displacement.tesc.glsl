#version 410 core
// Tessellation control of the displacement program (docs/lecture/09-displacement-mapping.md): each triangle edge
// is split so that its pieces are about tess_edge_pixels long on screen,
//   level = clamp(edge pixels / tess_edge_pixels, 1, tess_max_level),
// where an edge's size on screen is its eye-space length seen at its midpoint's depth,
//   pixels = |mw (b - a)| * focal / depth(mw (a + b) / 2),  focal = P[1][1] * height / 2,
// which does not shrink for edges pointing at the eye (displacement raises them into
// view). The level depends on the edge's two end points only, symmetrically, so the two
// triangles that share an edge give it the same level and no crack opens between them.
// The inner level is the largest outer one. A patch that lies wholly outside one side of
// the view frustum, at both ends of its vertices' displacement range (h = 0 and h = 1),
// is culled (levels 0) before it is split: it cannot reach the picture, and culling a
// whole patch opens no crack.
layout (vertices = 3) out;
#include "chunks/displacement.glsl"

uniform mat4 mw;
uniform mat4 mc;
uniform vec2 viewport_size = vec2(640.0, 480.0);  // set by the renderer
uniform float tess_edge_pixels = 8.0;
uniform float tess_max_level = 64.0;

in vec3 vertex_position[];
in vec3 vertex_normal[];
in vec2 vertex_uv[];
in vec4 vertex_tangent[];

out vec3 patch_position[];
out vec3 patch_normal[];
out vec2 patch_uv[];
out vec4 patch_tangent[];
#ifdef USE_VERTEX_COLOR
in vec4 vertex_color[];
out vec4 patch_color[];
#endif
#ifdef USE_TEXCOORD_1
in vec2 vertex_uv1[];
out vec2 patch_uv1[];
#endif
#pragma bumpkit chunks

float edge_level(vec3 a, vec3 b, float focal)
{
    vec3 mid = (mw * vec4(0.5 * (a + b), 1.0)).xyz;
    float len = length(mat3(mw) * (b - a));
    float depth = max(-mid.z, 1e-3);
    return clamp(len * focal / depth / max(tess_edge_pixels, 0.25), 1.0, tess_max_level);
}

// Bit k set: the clip-space point is outside frustum side k (-x, +x, -y, +y, near, far).
int outside(vec4 c)
{
    return int(c.x < -c.w) | (int(c.x > c.w) << 1) | (int(c.y < -c.w) << 2) | (int(c.y > c.w) << 3)
        | (int(c.z < -c.w) << 4) | (int(c.z > c.w) << 5);
}

bool patch_outside_view()
{
    int all_sides = 63;
    for (int k = 0; k < 3; ++k) {
        vec3 n = normalize(vertex_normal[k]);
        vec3 low = vertex_position[k] + n * displacement_bias;
        vec3 high = vertex_position[k] + n * (displacement_scale + displacement_bias);
        all_sides &= outside(mc * vec4(low, 1.0)) & outside(mc * vec4(high, 1.0));
    }
    return all_sides != 0;
}

void main()
{
    patch_position[gl_InvocationID] = vertex_position[gl_InvocationID];
    patch_normal[gl_InvocationID] = vertex_normal[gl_InvocationID];
    patch_uv[gl_InvocationID] = vertex_uv[gl_InvocationID];
    patch_tangent[gl_InvocationID] = vertex_tangent[gl_InvocationID];
#ifdef USE_VERTEX_COLOR
    patch_color[gl_InvocationID] = vertex_color[gl_InvocationID];
#endif
#ifdef USE_TEXCOORD_1
    patch_uv1[gl_InvocationID] = vertex_uv1[gl_InvocationID];
#endif
    if (gl_InvocationID == 0) {
        if (patch_outside_view()) {
            gl_TessLevelOuter[0] = gl_TessLevelOuter[1] = gl_TessLevelOuter[2] = 0.0;
            gl_TessLevelInner[0] = 0.0;
            return;
        }
        mat4 projection = mc * inverse(mw);
        float focal = projection[1][1] * 0.5 * viewport_size.y;
        vec3 p0 = vertex_position[0];
        vec3 p1 = vertex_position[1];
        vec3 p2 = vertex_position[2];
        // outer level k belongs to the edge opposite vertex k
        gl_TessLevelOuter[0] = edge_level(p1, p2, focal);
        gl_TessLevelOuter[1] = edge_level(p2, p0, focal);
        gl_TessLevelOuter[2] = edge_level(p0, p1, focal);
        gl_TessLevelInner[0] = max(gl_TessLevelOuter[0], max(gl_TessLevelOuter[1], gl_TessLevelOuter[2]));
    }
}
