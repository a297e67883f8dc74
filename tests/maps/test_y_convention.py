"""Guessing a normal map's Y convention from the map alone: a true normal map is the
gradient of a height field, so its slopes have no curl when read with the right sign of
green; read with the wrong one, the curl is twice the cross derivative."""

from __future__ import annotations

import numpy as np
import pytest

from bumpkit.maps import encode_unorm8, decode_unorm8, guess_y_convention, normal_from_height
from bumpkit.scenes.library import material


@pytest.mark.parametrize("name", ["bricks", "cobblestones", "planet"])
@pytest.mark.parametrize("y", ["up", "down"])
def test_baked_maps_are_recognised(name, y):
    normal = normal_from_height(material(name).height, y=y)
    assert guess_y_convention(normal).convention == y
    # through 8 bits, as a file would hold it
    assert guess_y_convention(decode_unorm8(encode_unorm8(normal))).convention == y


def test_maps_without_evidence_are_not_guessed():
    flat = normal_from_height(np.zeros((32, 32), np.float32))
    assert guess_y_convention(flat).convention is None
    # slopes along one axis only: both readings are gradients
    ramp = np.tile(np.linspace(0, 1, 64, dtype=np.float32), (32, 1))
    assert guess_y_convention(normal_from_height(ramp, border="clamp")).convention is None
    rows = np.tile(np.sin(np.linspace(0, 6, 48, dtype=np.float32))[:, None] * 0.5 + 0.5, (1, 40))
    assert guess_y_convention(normal_from_height(rows)).convention is None


def test_the_evidence_is_reported():
    evidence = guess_y_convention(normal_from_height(material("bricks").height, y="down"))
    assert evidence.ratio > 4.0 and "down" in evidence.describe()
