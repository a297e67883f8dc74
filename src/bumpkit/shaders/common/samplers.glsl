// Texture units. ggsample09's two come first (colour map on unit 0, normal map with the
// height in alpha on unit 1); the rest are bumpkit's. The declarations are made from the
// map kinds (bumpkit.map_kinds.MAP_KINDS) as a program is assembled: one line per kind,
// "uniform sampler2D color;  // unit 0: diffuse colour map (K_diff), alpha = coverage".
#pragma bumpkit samplers
