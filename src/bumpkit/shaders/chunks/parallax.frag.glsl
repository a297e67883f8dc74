// Parallax mapping (docs/lecture/06-parallax-mapping.md; Kaneko et al. 2001, Welsh 2004), tangent space.
// One height lookup at the polygon's point, then the sample point moves along the view
// vector in proportion to the elevation e = height_scale * h + height_bias:
//   offset = e * v.xy / v.z           (default: where the ray crosses elevation e)
//   offset = e * v.xy                 (PARALLAX_OFFSET_LIMITED: never longer than e)
// mapped to texture space as (x, -y) (chunks/height_field.glsl). The lecture's limits hold
// by construction: the offset uses the height at the wrong point, so steep height
// changes give large errors, and nothing hides what a bump should occlude.
#include "common/surface.glsl"
#include "common/shading_frame.glsl"
#include "chunks/height_field.glsl"
#include "chunks/explain_record.glsl"

void apply_parallax(inout Surface s, ShadingFrame f)
{
    float e = elevation(texture(height_map, s.uv).r);
#ifdef PARALLAX_OFFSET_LIMITED
    vec2 offset = e * tangent_to_uv(f.view.xy);
#else
    vec2 offset = e * uv_per_elevation(f.view);
#endif
#ifdef DEBUG_EXPLAIN
    // the one lookup is where the ray crosses the polygon (elevation 0); the hit is where
    // the offset moves to, taken to lie at elevation e (on the ray in the v.z form only);
    // lod -1: texture() picks its own level
    explain_march_ray = vec4(uv_per_elevation(f.view), 0.0, 1.0);
    explain_march_sample(s.uv, 0.0, e, EXPLAIN_LOOKUP);
    explain_march_hit = vec4(s.uv + offset, e, -1.0);
#endif
    s.uv += offset;
}
#define STAGE_PARALLAX apply_parallax
