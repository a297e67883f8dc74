#version 410 core
//
// ggsample09.vert: vertex shader of the lecture's homework program ggsample09
// (written by `bumpkit homework init` from the program's facts, docs/lecture/10-ggsample09.md).
//
// It builds the tangent-space basis of the sphere at each vertex and hands the light
// and half vectors to the fragment shader in that space, so the fragment shader can
// light the surface with a normal read from a normal map.
//

// Inputs: position, normal and texture coordinate of the vertex (object space)
in vec4 pv;
in vec4 nv;
in vec2 tv;

// Transformations set by the program every frame
uniform mat4 mw;                // model-view matrix
uniform mat4 mc;                // projection * model-view
uniform mat4 mg;                // normal matrix (inverse transpose of mw)

// Outputs, interpolated for the fragment shader
out vec3 l;                     // light vector, tangent space
out vec3 h;                     // half vector, tangent space
out vec2 tc;                    // texture coordinate

void main(void)
{
  // normal, tangent and bitangent in eye space; the rows of m are t, b, n
  vec3 n = normalize((mg * nv).xyz);
  vec3 t = normalize(vec3(n.z, 0.0, -n.x));
  vec3 b = cross(n, t);
  mat3 m = transpose(mat3(t, b, n));

  // view vector (surface to eye) in tangent space
  vec4 p = mw * pv;
  vec3 v = -m * normalize(p.xyz / p.w);

  // directional light from (4, 5, 6) in eye space
  l = normalize(m * vec3(4.0, 5.0, 6.0));
  h = normalize(l + v);
  tc = tv;

  gl_Position = mc * pv;
}
