"""Texture fetches per pixel, counted by the shaders themselves.

Method. The technique's own program is built a second time from the same files, with
two changes made to the text as it is read (the files on disk are untouched):

1. every sampling call, ``texture``, ``textureLod`` and ``textureGrad``, becomes a call
   of a wrapper that adds one to a per-invocation counter and then samples exactly as
   before (same arguments, so the same mip level, the same branch taken, the same loop
   exit of a ray march);
2. the fragment stage's ``main`` is renamed, and a new ``main`` calls it and writes the
   counter, 16 bits over red and green, to the colour output instead of the shaded colour.

The picture is drawn with the technique's parameters on the benchmark's scene and read
back, so the figure is measured, per pixel, not estimated: a ray march's count depends on
where each ray stops. Multi-pass techniques (emboss) are drawn pass by pass and the counts
added. One count is one sampling instruction (bilinear or trilinear filtering reads four
or eight texels in it); ``textureSize`` is not a fetch. Fragments that ``discard`` write
nothing and are not among the pixels counted. Vertex and tessellation stages sample per
vertex, not per pixel (displacement's height lookup, the Gouraud gloss map), and are not
in this count.

Any other sampling function in a shader (``textureProj``, ``texelFetch``, ...) is refused
with a message naming the file rather than silently left uncounted.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from bumpkit.gl.programs import ProgramCache
from bumpkit.gl.shader_source import package_shader_text

COUNTED = ("texture", "textureLod", "textureGrad")
_COUNTED_CALL = re.compile(r"\b(texture|textureLod|textureGrad)\s*\(")
_SAMPLING_CALL = re.compile(r"\b(texture[A-Z]\w*|texelFetch\w*)\s*\(")
_NOT_FETCHES = {"textureSize", "textureQueryLod", "textureQueryLevels", "textureSamples"}
_VERSION_LINE = re.compile(r"^[ \t]*#[ \t]*version\b.*$", re.MULTILINE)
_MAIN = re.compile(r"\bvoid\s+main\s*\(\s*(void)?\s*\)")
_OUTPUT = re.compile(r"layout\s*\(\s*location\s*=\s*0\s*\)\s*out\s+vec4\s+(\w+)\s*;")
_PREFIX = "bumpkit_counted_"

# Wrappers for the sampler types bumpkit's shaders use; GLSL overloading picks one.
_PRELUDE = """
int bumpkit_fetches = 0;
vec4 bumpkit_counted_texture(sampler2D s, vec2 p) { bumpkit_fetches += 1; return texture(s, p); }
vec4 bumpkit_counted_texture(samplerCube s, vec3 p) { bumpkit_fetches += 1; return texture(s, p); }
vec4 bumpkit_counted_textureLod(sampler2D s, vec2 p, float lod) { bumpkit_fetches += 1; return textureLod(s, p, lod); }
vec4 bumpkit_counted_textureLod(samplerCube s, vec3 p, float lod) { bumpkit_fetches += 1; return textureLod(s, p, lod); }
vec4 bumpkit_counted_textureGrad(sampler2D s, vec2 p, vec2 dx, vec2 dy) { bumpkit_fetches += 1; return textureGrad(s, p, dx, dy); }
"""

_COUNT_MAIN = """
void main()
{{
    bumpkit_shaded_main();
    int count = clamp(bumpkit_fetches, 0, 65535);
    {output} = vec4(float(count / 256), float(count % 256), 0.0, 255.0) / 255.0;
}}
"""


def _strip_comments(text: str) -> str:
    return re.sub(r"/\*.*?\*/", "", re.sub(r"//[^\n]*", "", text), flags=re.DOTALL)


def counting_source(name: str, text: str) -> str:
    """``text`` of shader file ``name`` with every sampling call counted (module docstring)."""
    code = _strip_comments(text)
    unknown = sorted({m.group(1) for m in _SAMPLING_CALL.finditer(code)} - set(COUNTED) - _NOT_FETCHES)
    if unknown:
        raise ValueError(f"{name}: the fetch counter does not count {', '.join(unknown)}")
    text = _COUNTED_CALL.sub(lambda m: f"{_PREFIX}{m.group(1)}(", text)
    version = _VERSION_LINE.search(text)
    if version is not None:
        text = text[:version.end()] + "\n" + _PRELUDE + text[version.end():]
    if name.endswith(".frag.glsl") and _MAIN.search(code):
        output = _OUTPUT.search(code)
        if output is None:
            raise ValueError(f"{name}: no 'layout (location = 0) out vec4' colour output to write the count to")
        text = _MAIN.sub("void bumpkit_shaded_main()", text, count=1) + _COUNT_MAIN.format(output=output.group(1))
    return text


def decode_counts(image: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(counts (H, W) int, written (H, W) bool) from a picture drawn by a counting program:
    ``count = 256 r + g`` where alpha is 255; the clear colour's alpha is 0."""
    image = np.asarray(image)
    written = image[..., 3] == 255
    counts = 256 * image[..., 0].astype(np.int64) + image[..., 1].astype(np.int64)
    return np.where(written, counts, 0), written


@dataclass(frozen=True)
class FetchCount:
    """Texture fetches per pixel over the pixels a technique writes."""

    mean: float
    max: int
    pixels: int
    counts: np.ndarray  # (H, W) int, 0 where nothing was written

    def as_dict(self) -> dict:
        return {"per_pixel_mean": self.mean, "per_pixel_max": self.max, "pixels": self.pixels}


class FetchCounter:
    """Counting programs for one renderer; :meth:`count` draws one technique counted."""

    def __init__(self, renderer, read=package_shader_text):
        self.renderer = renderer
        self.programs = ProgramCache(renderer.ctx, read=lambda name: counting_source(name, read(name)))

    def count(self, scene, technique, params: dict | None = None, phase: float = 0.0) -> FetchCount:
        from bumpkit.render.uniforms import technique_uniforms
        from bumpkit.techniques import get_technique

        tech = get_technique(technique) if isinstance(technique, str) else technique
        params = dict(params or {})
        uniforms = technique_uniforms(tech, scene, params)
        options = tech.texture_options(params)
        total = None
        written = None
        for extra in [p.defines for p in tech.passes] or [{}]:
            program = self.programs.get(tech.recipe(scene, params, extra=extra))
            self.renderer.draw(program, scene, phase, uniforms, options, patches=tech.patches)
            counts, mask = decode_counts(self.renderer.read())
            total = counts if total is None else total + counts
            written = mask if written is None else written | mask
        pixels = int(written.sum())
        if pixels == 0:
            return FetchCount(mean=0.0, max=0, pixels=0, counts=total)
        return FetchCount(mean=float(total[written].mean()), max=int(total[written].max()), pixels=pixels, counts=total)

    def release(self) -> None:
        for recipe in self.programs.recipes():
            self.renderer.forget(self.programs.get(recipe))
        self.programs.release()


METHOD = ("measured: each sampling call (texture, textureLod, textureGrad) in the technique's own shaders counted by "
          "a wrapper, the count drawn instead of the colour and averaged over the pixels written; fragment stage only")

__all__ = ["COUNTED", "FetchCount", "FetchCounter", "METHOD", "counting_source", "decode_counts"]
