// Animation time for texture animation (docs/lecture/03-alpha-mapping.md): seconds into the cycle,
// set by the renderer from the frame's phase (anim_time = t * cycle length).
uniform float anim_time = 0.0;
