"""What the playground's status line says of a glTF file (dropped, opened, or
``?model=URL``), of its URL's options and of the frame it draws: the line under a drawn
frame and each reason the page cannot read or draw what it is asked for, as msgids the
gettext catalogues translate.

The page's scripts (``pages/gltf_*.js``, ``pages/playground.js``, its URL's ``query.js``
and ``library.js``) say them by key
(``say(key, values)`` of ``pages/words.js``), each ``{placeholder}`` a slot the page fills;
:func:`bumpkit.web.playground_labels.playground_texts` puts them in ``site.json`` beside the
panel's words, in every language. Where the page says what bumpkit's importer says (a
primitive that is not triangles, an accessor of the wrong width, an animation's channel),
the msgid is the importer's own: one translation for both.
"""

from __future__ import annotations

from bumpkit.i18n import N_

STATUS = {
    # the page's URL (query.js) and the library's names (library.js)
    "presets_only": N_("{option}={value}: this site was written for some presets only (bumpkit web --presets)"),
    "preset_with_library": N_("preset={preset}: stage= and material= draw with preset={library}'s settings (bumpkit render "
                              "--mesh S --material M); leave preset= out"),
    "not_in_browser_option": N_("{option}={value}: not drawn in the browser: {why}"),
    "unknown_name": N_("{option}={value}: unknown; choose from: {choices}"),
    "technique_elsewhere": N_("technique={name}: drawn on preset={preset}'s scene (its frame there); on another stage or "
                              "material: stage=S&material=M&technique={name}"),
    "not_on_material": N_("{option}={technique}: not drawn on material={material}: {why}"),
    "bad_size": N_("size={size}: must be WxH, both sides 1..{limit}"),
    "bad_time": N_("time={time}: must be a finite number >= 0"),
    "bad_set": N_("set={item}: must be name:value (vectors as name:x;y;z)"),
    "one_choice": N_("set={changes}: one choice at a time in the page"),
    "choose_option": N_("set={name}:{option}: choose from {choices}"),
    "set_not_in_page": N_("set={name}:{option}: not in the page: {why}"),
    "no_program": N_("no program"),
    "no_parameter": N_("set={name}: the technique {technique} has no such parameter the page can set ({parameters})"),
    "parameter_numbers": N_("set={name}:{values}: takes {count} number(s) in {low}..{high}"),
    "zero_direction": N_("set={name}: a zero vector; a direction needs a non-zero component"),
    # the frame drawn
    "preset_frame": N_("{title} ({technique}) {size} t={phase}: frame {ms} ms"),
    "first_frame": N_("{title} ({technique}) {size} t={phase}: frame {ms} ms, first frame {after} ms after navigation"),
    "model_frame": N_("{name}: {meshes} mesh(es), {triangles} triangles, {size}, frame {ms} ms"),
    "posed": N_("posed by animation '{clip}' at {seconds} s (of {duration} s)"),
    "at_rest": N_("drawn at rest (time=S poses its animation '{clip}', {duration} s)"),
    "not_played": N_("not played (the vertex stage cannot pose it: {why})"),
    # the file and the page
    "same_origin": N_("model={url}: the page reads files of its own site only (same origin)"),
    "time_still": N_("time={time}: {name} has no animation, so every time draws the same picture"),
    "no_main_file": N_("{files}: no .gltf or .glb file among them"),
    "not_dropped": N_("{name}: it refers to {uri}, which was not dropped with it (drop its files together)"),
    # the container and the JSON
    "not_glb": N_("{name}: not a valid GLB file: {why}"),
    "glb_magic": N_("it does not start with 'glTF'"),
    "glb_version": N_("version {version}, not 2"),
    "glb_length": N_("its header says {length} bytes, the file has {size}"),
    "glb_chunk": N_("a chunk runs past the end of the file"),
    "glb_no_json": N_("no JSON chunk"),
    "not_json": N_("{name}: not valid glTF JSON ({problem})"),
    "bad_base64": N_("{name}: a data URI that is not valid base64"),
    "not_gltf2": N_("{name}: not a glTF 2.0 file (asset.version {version})"),
    "missing": N_("missing"),
    "requires": N_("{name}: requires the glTF extension(s) {extensions}, which the page does not read"),
    # buffers and accessors
    "buffer_no_bin": N_("{name}: buffer {index} has no uri and the file no BIN chunk"),
    "buffer_short": N_("{name}: buffer {index} has {size} bytes, byteLength says {length}"),
    "no_such_item": N_("{what} refers to {kind} {index}, which the file does not have"),
    "view_no_buffer": N_("bufferView {view} refers to buffer {buffer}, which the file does not have"),
    "past_view": N_("{what} runs past the end of bufferView {view}"),
    "not_gltf_type": N_("accessor {index}: componentType {component} / type {type} is not glTF's"),
    "sparse_not_unsigned": N_("accessor {index} (sparse): indices are not unsigned integers"),
    "sparse_range": N_("accessor {index} (sparse): index {at} is out of range ({count} elements)"),
    "components": N_("{what} (accessor {accessor}) has {components} components, expected {width}"),
    "elements": N_("{what} (accessor {accessor}) has {count} elements, POSITION has {positions}"),
    # compressed data (gltf_meshopt.js, gltf_draco.js, gltf_ktx2.js: the importer's words) and its decoders
    "decoder_failed": N_("{name}: the page cannot load its decoder {decoder} ({why})"),
    "fallback_view": N_("bufferView {index} lies in buffer {buffer}, a fallback buffer of EXT_meshopt_compression, "
                        "which holds no data"),
    "meshopt_corrupt": N_("{where}: cannot decode its {mode} data ({size} bytes): the stream is corrupt or not "
                          "meshoptimizer's"),
    "meshopt_mode": N_("{where}: mode {mode} is not one of {modes}"),
    "meshopt_filter": N_("{where}: filter {name} is not one of {filters}"),
    "meshopt_count": N_("{where}: count {count} and byteStride {stride} must be integers (byteStride > 0)"),
    "meshopt_view_stride": N_("{where}: byteStride {stride} differs from the bufferView's {view_stride}"),
    "meshopt_length": N_("{where}: the bufferView's byteLength {length} is not count x byteStride ({count} x "
                         "{stride})"),
    "meshopt_indices": N_("{where}: INDICES needs byteStride 2 or 4 and no filter (byteStride {stride}, filter "
                          "{name})"),
    "meshopt_attributes": N_("{where}: ATTRIBUTES needs a byteStride that is a multiple of 4, at most 256 (not "
                             "{stride})"),
    "meshopt_triangles": N_("{where}: TRIANGLES needs byteStride 2 or 4, a count divisible by 3 and no filter "
                            "(byteStride {stride}, count {count}, filter {name})"),
    "meshopt_filter_stride": N_("{where}: filter {name} needs byteStride {strides}, not {stride}"),
    "meshopt_in_fallback": N_("{where}: its compressed data lies in buffer {buffer}, a fallback buffer, which holds "
                              "none"),
    "meshopt_range": N_("{where}: byteOffset {start} and byteLength {length} must be integers (byteLength > 0)"),
    "meshopt_past": N_("{where}: its compressed bytes {start}..{end} run past the end of buffer {buffer} "
                       "({size} bytes)"),
    "draco_outside": N_("{where}: {extension} bufferView {view_index} lies outside its buffer"),
    "draco_undecodable": N_("{where}: cannot decode its Draco bitstream (bufferView {view_index}): {exc}"),
    "draco_no_attribute": N_("{where}: {semantic} is Draco attribute {attribute}, which the bitstream lacks"),
    "draco_component": N_("accessor {accessor}: unknown componentType {component}"),
    "draco_count": N_("{what}: the Draco bitstream decodes {count} x {components} values, accessor {accessor} "
                      "says {elements} x {width}"),
    "not_ktx2": N_("{label}: not a KTX2 file (no KTX 2.0 identifier)"),
    "ktx2_header": N_("{label}: a broken KTX2 header ({width} x {height}, key/value data at "
                      "{kvd_offset}..{kvd_end} of {size} bytes)"),
    "ktx2_undecodable": N_("{label}: cannot decode its KTX2 image: {exc}"),
    "ktx2_size": N_("{label}: the KTX2 image decodes to {decoded_width} x {decoded_height}, its header says "
                    "{width} x {height}"),
    # primitives, the scene, materials, textures
    "not_triangles": N_("{where} is drawn as {mode}: bumpkit draws triangles only (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN)"),
    "indices_unsigned": N_("{where}: indices must be unsigned integer scalars"),
    "index_range": N_("{where}: index {index} is out of range, the primitive has {count} vertices"),
    "not_whole_triangles": N_("{where}: {count} indices is not a whole number of triangles"),
    "no_position": N_("{where} has no POSITION attribute"),
    "no_uvs": N_("{where} has a normal map and no TEXCOORD_0 (texture coordinates), so it has no tangent frame"),
    "bad_material": N_("mesh {mesh} primitive {primitive} uses material {index}, but the file has {count}"),
    "no_triangles": N_("no triangle meshes in the scene"),
    "the_default_scene": N_("the default scene"),
    "the_scene": N_("the scene"),
    "cycle": N_("node {index} is its own ancestor (a cycle in the node hierarchy)"),
    "alpha_mode": N_("material {name}: alphaMode {mode} is not OPAQUE, MASK or BLEND"),
    "no_image_source": N_("{where}: texture {index} has no image source the page can read"),
    "bad_sampler": N_("texture {index}: sampler {sampler} has an invalid wrap or filter value"),
    "image_no_source": N_("image {index} has neither a uri nor a bufferView"),
    "image_undecodable": N_("{where}: image {index} cannot be decoded (PNG, JPEG or WebP expected)"),
    "layer_range": N_("{where}: {property} must be {span} in {low}..{high}"),
    "numbers": N_("{count} numbers"),
    "a_number": N_("a number"),
    "site_properties": N_("the site names properties this page does not read: {properties}"),
    "site_texture": N_("{name}: the site has no texture for the sampler {sampler}"),
    # animations, morph targets, skins
    "anim_path": N_("{where} channel {channel}: path {path} is none of {paths}"),
    "anim_sampler": N_("{where} channel {channel} refers to sampler {sampler}, but the animation has {count}"),
    "anim_interpolation": N_("{where}: interpolation {interpolation} is none of {choices}"),
    "anim_times": N_("{where}: key times (accessor {accessor}) must be finite and rise"),
    "anim_weights": N_("{where}: {count} weights do not divide into {keys} keys"),
    "anim_values": N_("{where}: {count} values for {keys} keys of {path} ({each} each)"),
    "the_animation": N_("the animation"),
    "node_weights": N_("node {node} weights"),
    "mesh_weights": N_("mesh {mesh} weights"),
    "morph_weights": N_("{what}: {count} weights for {targets} morph targets"),
    "morph_target": N_("{where} target {target} {semantic} (accessor {accessor}) does not match the primitive's {count} x 3"),
    "skin_no_joints": N_("skin {skin}: has no joints"),
    "skin_binds": N_("skin {skin}: {count} inverse bind matrices for {joints} joints"),
    "skin_joint": N_("skin {skin}: joint {node} is not in the scene"),
    "skin_no_attributes": N_("{where}: its node has a skin, but it has no JOINTS_0 and WEIGHTS_0"),
    "skin_attribute_width": N_("{where}: JOINTS_0 and WEIGHTS_0 must be 4 values per vertex"),
    "skin_joint_range": N_("{where}: JOINTS_0 names joint {joint}, the skin has {count}"),
    "pose_joints": N_("its skin has {joints} joints (the vertex stage takes {limit})"),
    "pose_slots": N_("its {targets} morph targets need {slots} vertex attributes (the vertex stage takes {limit})"),
    "pose_flat": N_("it is skinned and has no normals (its face normals need the other corners' joints)"),
    "pose_tangents": N_("{name}: its tangents are made after posing"),
    "pose_mirrors": N_("{name}: its node mirrors (the CPU path turns its triangles round)"),
    "pose_volume_scale": N_("{name}: an animated scale changes its volume's thickness"),
    # lights (KHR_lights_punctual)
    "light_numbers": N_("{where}: {name} must be {count} number(s)"),
    "light_finite": N_("{where}: {name} must be {count} finite number(s) >= 0"),
    "light_object": N_("{where}: must be an object"),
    "light_type": N_("{where}: type {type} is none of {types}"),
    "light_range": N_("{where}: range must be > 0"),
    "spot_angles": N_("spot cone angles"),
    "light_spot": N_("{where}: spot cone angles need 0 <= innerConeAngle < outerConeAngle <= pi/2 (got {inner}, {outer})"),
    "light_singular": N_("{where}: its node's matrix is singular, so the light points nowhere"),
    "lights_list": N_("{extension}: lights must be a list"),
    "light_missing": N_("node {node}: {extension} light {light} does not exist (the file has {count})"),
    # what the page's WebGL2 lacks for a model (gltf_behind.js, gltf_draw.js)
    "float_behind": N_("WebGL2 lacks EXT_color_buffer_float (the scene behind a transmissive surface)"),
    "frame_resized": N_("the frame changed its size"),
}
"""The status line's texts by key (what the page's scripts ask ``say()`` for)."""
