// Lighting and material constants of the Blinn-Phong core (techniques.md §1).
// Defaults are ggsample09.frag's; the technique catalogue (techniques/lighting.py) lists
// the same names with their ranges.
uniform vec4 lamb = vec4(0.2, 0.2, 0.2, 1.0);   // L_amb
uniform vec4 ldiff = vec4(1.0, 1.0, 1.0, 0.0);  // L_diff
uniform vec4 lspec = vec4(1.0, 1.0, 1.0, 0.0);  // L_spec
uniform vec4 kamb = vec4(0.6, 0.6, 0.6, 1.0);   // K_amb
uniform vec4 kdiff = vec4(0.6, 0.6, 0.6, 1.0);  // K_diff
uniform vec4 kspec = vec4(0.4, 0.4, 0.4, 1.0);  // K_spec
uniform float kshi = 40.0;                      // K_shi
uniform vec3 light_eye = vec3(4.0, 5.0, 6.0);   // directional light towards the light, eye space
