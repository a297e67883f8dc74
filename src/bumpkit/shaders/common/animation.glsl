// Animation time for texture animation (techniques.md §3): seconds into the cycle,
// set by the renderer from the frame's phase (anim_time = t * cycle length).
uniform float anim_time = 0.0;
