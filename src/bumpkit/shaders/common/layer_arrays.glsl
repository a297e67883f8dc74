// The layers of the texture arrays the material extensions' textures are packed into
// (layer_map on unit 14, layer_color_map on unit 15), made from the map kinds' records
// (bumpkit.map_kinds MapKind.layers, bumpkit.gl.shader_source.layer_declarations): each
// array's texels as read, <sampler>_texels, each layer's index, "#define LAYER_MAP_COAT 0",
// and each packed texture's channels in them, "#define CLEARCOAT_TEXEL layer_map_texels[0].r".
#include "common/samplers.glsl"
#pragma bumpkit layers
