// Lighting and material constants of the Blinn-Phong core (docs/lecture/01-lighting.md).
// The catalogue (techniques/lighting.py) holds K_amb, K_diff, K_spec, L_amb, L_diff and
// L_spec with their ranges (defaults are ggsample09.frag's); the shaders need only their
// products, which the renderer computes once per draw (render/renderer.py,
// lighting_products). ggsample09 declares them const and its compiler folds the
// products; as uniforms, llvmpipe would multiply them again for every pixel (measured:
// about 40 % of the ggsample09-bump frame at 1280x720).
// LIGHTING_CONSTANTS: the renderer compiled the values in (Renderer(specialise=True), the
// default for one-off renders and benchmarks): as consts they fold further, as in the
// original; the viewer keeps them uniforms so that sliders need no recompiling.
#ifdef LIGHTING_CONSTANTS
const vec4 ambient_term = AMBIENT_TERM;
const vec4 diffuse_factor = DIFFUSE_FACTOR;
const vec4 specular_factor = SPECULAR_FACTOR;
const float kshi = KSHI;
#else
uniform vec4 ambient_term = vec4(0.12, 0.12, 0.12, 1.0);    // K_amb (x) L_amb
uniform vec4 diffuse_factor = vec4(0.6, 0.6, 0.6, 0.0);     // K_diff (x) L_diff
uniform vec4 specular_factor = vec4(0.4, 0.4, 0.4, 0.0);    // K_spec (x) L_spec
uniform float kshi = 40.0;                                  // K_shi
#endif
uniform vec3 light_eye = vec3(4.0, 5.0, 6.0);               // direction towards the (directional) light, eye space

// The glTF core (common/pbr.glsl) reads these; each is the catalogue parameter of the same
// name (techniques/lighting.py). A glTF material's own factors arrive in metallic and
// roughness (chunks/gltf_material.frag.glsl multiplies in its texture).
uniform float metallic = 0.0;          // glTF metallicFactor: 0 dielectric, 1 metal
uniform float roughness = 0.5;         // glTF roughnessFactor, perceptual (alpha = roughness^2)
uniform float light_intensity = 3.14159265;  // E: the directional light's irradiance (pi: a white matte surface facing it reflects 1)
