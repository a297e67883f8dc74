// Displacement in the vertex stage (docs/lecture/09-displacement-mapping.md), for drivers without tessellation:
// each vertex of a densely subdivided mesh moves along its normal by the height map
// (chunks/displacement.glsl); detail finer than the mesh is lost, and the shading normal
// still comes from the normal map.
#include "chunks/displacement.glsl"

vec4 displace_vertex(vec4 position, vec4 normal_in, vec2 uv)
{
    return vec4(displaced_position(position.xyz / position.w, normal_in.xyz, uv), 1.0);
}
#define STAGE_POSITION displace_vertex
