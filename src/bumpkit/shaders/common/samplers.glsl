// Texture units follow ggsample09: colour map on unit 0, normal map (alpha = height) on unit 1.
uniform sampler2D color;
uniform sampler2D normal;
