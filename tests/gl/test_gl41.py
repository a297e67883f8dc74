"""bumpkit stays within OpenGL 4.1 core, macOS's most (CGL offers no later version, hence
no compute shaders, no image load/store, no storage buffers, no ``layout(binding)``).

Two checks of the same property: every shader bumpkit ships declares ``#version 410 core``
(or older) and asks for no extension, no Python module makes a compute program or binds
images or storage buffers; and every preset draws on Mesa capped at OpenGL 4.1 core, as it
does at the driver's own 4.5.
"""

from __future__ import annotations

import pathlib
import re

import numpy as np
import pytest

import bumpkit
from tests.gl.every_preset import render_elsewhere

SOURCE = pathlib.Path(bumpkit.__file__).parent
SHADER_SUFFIXES = {".glsl", ".vert", ".frag", ".tesc", ".tese", ".geom", ".comp"}
SHADERS = sorted(p for p in SOURCE.rglob("*") if p.suffix in SHADER_SUFFIXES)

# GLSL that needs a version after 4.1 (or its extension): compute stages, image load/store
# (4.2), storage buffers (4.3), binding/offset layouts (4.2), shader queries (4.3, 4.5);
# barrier() is not among them: tessellation control shaders have it since 4.0
AFTER_GLSL_410 = re.compile(
    r"\b(local_size_[xyz]|gl_(GlobalInvocationID|LocalInvocationID|WorkGroupID|NumWorkGroups|HelperInvocation"
    r"|CullDistance)|image[123]D\w*|imageLoad|imageStore|imageAtomic\w*|imageSize|memoryBarrier\w*"
    r"|atomicCounter\w*|textureQueryLevels|textureSamples|dFd[xy](Fine|Coarse)|fwidth(Fine|Coarse)"
    r"|early_fragment_tests|std430|coherent|readonly|writeonly)\b"
    r"|\blayout\s*\([^)]*\b(binding|offset)\s*="
    r"|^\s*buffer\b|\bbuffer\s+\w+\s*\{", re.M)
# moderngl calls that need OpenGL 4.2 or 4.3
AFTER_GL_41 = re.compile(r"\.(compute_shader|bind_to_image|bind_to_storage_buffer|memory_barrier)\s*\(")


def _code(text: str) -> str:
    """GLSL without its comments."""
    return re.sub(r"//[^\n]*|/\*.*?\*/", "", text, flags=re.S)


def test_the_shaders_are_found():
    assert len(SHADERS) >= 50 and any(p.suffix == ".frag" for p in SHADERS)


@pytest.mark.parametrize("path", SHADERS, ids=lambda p: str(p.relative_to(SOURCE)))
def test_every_shader_is_glsl_410_core_at_most(path):
    text = path.read_text()
    versions = re.findall(r"^\s*#\s*version\s+(\d+)\s*(\w*)", text, re.M)
    for number, profile in versions:
        assert int(number) <= 410 and profile in ("core", ""), f"#version {number} {profile}"
    assert not re.search(r"^\s*#\s*extension\b", text, re.M), "asks for an extension"
    assert path.suffix != ".comp", "a compute shader"
    found = AFTER_GLSL_410.search(_code(text))
    assert found is None, f"uses {found.group(0)!r}, which needs GLSL after 4.10"


def test_no_python_module_needs_opengl_after_41():
    hits = [f"{p.relative_to(SOURCE)}: {m.group(0)}" for p in sorted(SOURCE.rglob("*.py"))
            for m in AFTER_GL_41.finditer(p.read_text())]
    assert not hits, hits


def test_the_patterns_catch_what_they_are_for():
    """The checks above must be able to fail."""
    for snippet in ("layout(local_size_x = 8) in;", "imageStore(img, p, v);", "layout(std430, binding = 0) buffer B { float x[]; };",
                    "layout(binding = 1) uniform sampler2D t;", "float d = dFdxFine(v);", "buffer Data { vec4 v; };"):
        assert AFTER_GLSL_410.search(snippet), snippet
    assert AFTER_GL_41.search("prog = ctx.compute_shader(src)")
    assert not AFTER_GLSL_410.search(_code("// imageStore in a comment\nuniform sampler2D color;"))


# a preset at 4.1 against 4.5: the same shaders compiled for another context version by the
# same driver; Mesa rounds a few samples differently (1/255), and a dissolve threshold
# (alpha-animation) flips the pixels whose noise lies within that rounding of it
ANY_DIFFERENCE_SHARE = 0.01
LARGE_DIFFERENCE_SHARE = 0.005


def test_every_preset_draws_at_opengl_41_core(every_preset_here, ctx, tmp_path):
    if "mesa" not in str(ctx.info.get("GL_VERSION", "")).lower():
        pytest.skip("MESA_GL_VERSION_OVERRIDE is Mesa's; this driver is another")
    capped = render_elsewhere(tmp_path / "gl41.npz", MESA_GL_VERSION_OVERRIDE="4.1", MESA_GLSL_VERSION_OVERRIDE="410")
    assert int(capped["version_code"]) == 410
    for name, own in every_preset_here.items():
        difference = np.abs(capped[name].astype(int) - own).max(axis=-1)
        assert (difference > 0).mean() <= ANY_DIFFERENCE_SHARE, (name, (difference > 0).mean())
        assert (difference > 1).mean() <= LARGE_DIFFERENCE_SHARE, (name, (difference > 1).mean())
