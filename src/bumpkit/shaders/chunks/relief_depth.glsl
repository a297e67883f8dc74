// Pixel depth offset (docs/lecture/07-relief-mapping.md; Policarpo, Oliveira and Comba 2005): write the
// depth of the point the march found instead of the polygon's, so that a relief surface
// meets other geometry where the displaced surface would (RELIEF_DEPTH_WRITE).
//
// The hit lies on this fragment's view ray at elevation e (texture units, negative below
// the polygon). One texture unit is S eye-space units on this surface, found from the
// screen-space derivatives of position and texture coordinate (J = [duv/dx duv/dy]):
//   [dP/dx dP/dy] = [dP/du dP/dv] J   =>   [dP/du dP/dv] = [dP/dx dP/dy] J^-1
//   S = sqrt(|dP/du| |dP/dv|)
// From the polygon point p (eye space, the eye at the origin) the ray goes on, away from
// the eye, by d = -e S / v.z, so the hit is p + d p / |p|; its window depth comes from
// the projection mc * inverse(mw), the vertex stage's two matrices.
#include "common/shading_frame.glsl"
#include "chunks/height_field.glsl"

uniform mat4 mw;
uniform mat4 mc;

// Eye-space length of one texture unit here. Takes derivatives: call it in uniform
// control flow, before any loop or early return.
float texture_world_scale()
{
    vec3 dpx = dFdx(position_eye);
    vec3 dpy = dFdy(position_eye);
    mat2 j = mat2(dFdx(tc), dFdy(tc));
    if (abs(determinant(j)) < 1e-20)
        return 0.0;  // the polygon is seen edge-on: no offset
    mat2 ji = inverse(j);
    vec3 dpdu = dpx * ji[0].x + dpy * ji[0].y;
    vec3 dpdv = dpx * ji[1].x + dpy * ji[1].y;
    return sqrt(length(dpdu) * length(dpdv));
}

// Window-space depth of the point at elevation e on this fragment's view ray.
float relief_window_depth(float e, float world_scale, ShadingFrame f)
{
    vec3 p = position_eye;
    float d = -e * world_scale / max(f.view.z, HEIGHT_MIN_COS);
    vec3 hit = p + d * normalize(p);
    vec4 clip = mc * (inverse(mw) * vec4(hit, 1.0));
    float ndc = clip.z / clip.w;
    return 0.5 * (gl_DepthRange.diff * ndc + gl_DepthRange.near + gl_DepthRange.far);
}
