"""One fact, one home: a formula or a constant the code uses in several
places is written once under src/bumpkit and imported everywhere else. Each test scans the
package's syntax trees for the fact spelled out and finds it in exactly one module."""

from __future__ import annotations

import ast
from functools import cache
from pathlib import Path

import bumpkit

PACKAGE = Path(bumpkit.__file__).parent


@cache
def _trees() -> dict[str, ast.Module]:
    return {path.relative_to(PACKAGE).as_posix(): ast.parse(path.read_text(encoding="utf-8"))
            for path in sorted(PACKAGE.rglob("*.py"))}


def _modules_where(found) -> set[str]:
    """The modules (relative to the package) with a node for which ``found(node)`` holds."""
    return {name for name, tree in _trees().items() if any(found(node) for node in ast.walk(tree))}


def _called(node: ast.AST, name: str) -> bool:
    func = getattr(node, "func", None) if isinstance(node, ast.Call) else None
    return (isinstance(func, ast.Name) and func.id == name) or (isinstance(func, ast.Attribute) and func.attr == name)


def _has_number(node: ast.AST, value: float) -> bool:
    return any(isinstance(n, ast.Constant) and type(n.value) in (int, float) and n.value == value for n in ast.walk(node))


def test_the_psnr_formula_is_written_once():
    """PSNR's 10 log10(255² / MSE) (or 20 log10(255 / RMSE)) stands in analysis.metrics;
    the atlas and homework mode import it."""
    assert _modules_where(lambda n: _called(n, "log10") and _has_number(n, 255)) == {"analysis/metrics.py"}
    from bumpkit.analysis import metrics
    from bumpkit.atlas import metrics as atlas_metrics
    from bumpkit.homework import compare

    assert atlas_metrics.psnr_from_mse is metrics.psnr_from_mse is compare.psnr_from_mse


def _names(node: ast.AST) -> set[str]:
    return {n.id for n in ast.walk(node) if isinstance(n, ast.Name)}


def test_the_gaussian_kernel_is_written_once():
    """exp(-k² / 2σ²) stands in maps.filters; the SSIM window of the atlas is its taps."""
    assert _modules_where(lambda n: _called(n, "exp") and _has_number(n, 2) and "sigma" in _names(n)) == {"maps/filters.py"}


def test_the_rec709_luma_weights_are_one_constant():
    """0.2126 R + 0.7152 G + 0.0722 B: maps.color_space.REC709_LUMA, imported by the height
    source reader, the image reader, the MTL bump map and the atlas's SSIM."""
    for weight in (0.2126, 0.7152, 0.0722):
        assert _modules_where(lambda n, w=weight: isinstance(n, ast.Constant) and n.value == w) == {"maps/color_space.py"}
    from bumpkit.maps.color_space import REC709_LUMA

    assert REC709_LUMA == (0.2126, 0.7152, 0.0722)


def _nz_bindings(node: ast.AST) -> list[tuple[str, ast.AST]]:
    """(name, value) pairs of ``node`` binding a value to a name: defaults of parameters,
    assignments, keyword arguments, a catalogue Parameter's default."""
    if isinstance(node, ast.arguments):
        positional = node.posonlyargs + node.args
        pairs = list(zip(positional[len(positional) - len(node.defaults):], node.defaults))
        pairs += [(a, d) for a, d in zip(node.kwonlyargs, node.kw_defaults) if d is not None]
        return [(a.arg, d) for a, d in pairs]
    if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name) and node.value is not None:
        return [(node.target.id, node.value)]
    if isinstance(node, ast.Assign):
        return [(t.id, node.value) for t in node.targets if isinstance(t, ast.Name)]
    if isinstance(node, ast.keyword) and node.arg:
        return [(node.arg, node.value)]
    if _called(node, "Parameter") and len(node.args) >= 2 and isinstance(node.args[0], ast.Constant):
        return [(str(node.args[0].value), node.args[1])]
    return []


def test_ggsample09s_nz_is_written_once():
    """The default z share, 10, is validation.DEFAULT_NZ; every ``nz`` default names it."""
    def ten_for_nz(node):
        return any("nz" in name.lower() and isinstance(value, ast.Constant) and value.value == 10
                   for name, value in _nz_bindings(node))

    assert _modules_where(ten_for_nz) == {"validation.py"}


def _listed_strings(node: ast.AST) -> set[str]:
    """The strings a tuple, list or set literal holds, or a dict literal's string keys."""
    items = node.keys if isinstance(node, ast.Dict) else getattr(node, "elts", []) if isinstance(node, (ast.Tuple, ast.List, ast.Set)) else []
    return {i.value for i in items if isinstance(i, ast.Constant) and isinstance(i.value, str)}


def test_the_tone_maps_are_listed_once():
    """validation.TONE_MAPS: the catalogue's tone_map Choice and the numpy twin take it."""
    from bumpkit import validation
    from bumpkit.maps import color_space
    from bumpkit.techniques.lighting import TONE_MAP

    assert _modules_where(lambda n: {"aces", "neutral"} <= _listed_strings(n)) == {"validation.py"}
    assert color_space.TONE_MAPS is validation.TONE_MAPS and tuple(TONE_MAP.options) == validation.TONE_MAPS


def _catches_os_errors(handler: ast.ExceptHandler) -> bool:
    kinds = handler.type.elts if isinstance(handler.type, ast.Tuple) else [handler.type]
    return any(isinstance(k, ast.Name) and k.id == "OSError" for k in kinds)


def test_an_os_error_becomes_an_input_error_in_one_place():
    """An input the OS will not read is refused through io._text.cannot_read (one wording):
    no other handler of OSError words an InputError itself."""
    def words_it_itself(node):
        return isinstance(node, ast.ExceptHandler) and _catches_os_errors(node) and any(
            isinstance(n, ast.Raise) and isinstance(n.exc, ast.Call)
            and any(_called(n.exc, name) for name in ("InputError", "input_error", "_fail"))
            for n in ast.walk(node))

    assert _modules_where(words_it_itself) == set()


def test_the_progress_bar_is_set_up_once():
    """The commands' progress bar (its columns, transient, off where the console is not a
    terminal) stands in commands.progress; bake, demo, grade, atlas and bench take it."""
    assert _modules_where(lambda n: _called(n, "Progress")) == {"commands/progress.py"}
