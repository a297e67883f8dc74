"""One fact, one home (docs/style.md): a formula or a constant the code uses in several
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
