// Texture units. ggsample09's two come first (colour map on unit 0, normal map with the
// height in alpha on unit 1); the rest are bumpkit's. gl/textures.py holds the same table.
uniform sampler2D color;          // unit 0: diffuse colour map (K_diff), alpha = coverage
uniform sampler2D normal;         // unit 1: normal map, alpha = height
uniform sampler2D specular_map;   // unit 2: specular colour map (K_spec)
uniform sampler2D gloss_map;      // unit 3: gloss map (K_shi)
uniform sampler2D decal_map;      // unit 4: decal with alpha
uniform sampler2D height_map;     // unit 5: height field, red channel, mipmapped
uniform sampler2D offset_map;     // unit 6: Blinn's (b_u, b_v), signed
uniform samplerCube normalize_cube; // unit 7: normalisation cube map (Dot3)
uniform sampler2D metallic_roughness_map; // unit 8: glTF metallic-roughness, G roughness, B metallic
uniform sampler2D occlusion_map;  // unit 11: glTF occlusion (R); its strength is a uniform
uniform sampler2D emissive_map;   // unit 12: glTF emission, factor and strength applied
