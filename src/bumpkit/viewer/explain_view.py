"""The viewer's explain mode (:mod:`bumpkit.explain` in the window): a picked pixel of the
view, and what the technique computed there, recomputed whenever what is drawn changes
(technique, parameters, camera, time, maps, mesh, frame size), so that the panel's numbers
and the "show march" overlay follow the view and the sliders live.

A pick is kept as a fraction of the view (it stays on the same spot of the window when
the window is resized) and the half of a split view it was made in. Ctrl+click picks in
any mode; in explain mode a plain left click does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bumpkit.errors import BumpkitError


@dataclass(frozen=True)
class Pick:
    side: str                      # left | right
    fraction: tuple[float, float]  # of the view: (0, 0) top left, (1, 1) bottom right


class ExplainView:
    def __init__(self, renderer):
        self.renderer = renderer
        self.mode = False        # a plain left click on the view picks (instead of orbiting)
        self.show_march = True   # the cross-section over the view
        self.pick: Pick | None = None
        self.data: dict | None = None
        self.error: str | None = None
        self.levels: dict[int, np.ndarray] = {}
        self.updates = 0         # times the explanation was recomputed
        self._key = None
        self._levels_key = None

    def picking(self, io) -> bool:
        return self.mode or bool(io.key_ctrl)

    def pick_at(self, side: str, fx: float, fy: float) -> None:
        self.pick = Pick(side, (min(max(float(fx), 0.0), 1.0), min(max(float(fy), 0.0), 1.0)))
        self._key = None

    def clear(self) -> None:
        self.pick, self.data, self.error, self._key = None, None, None, None

    def pixel(self) -> tuple[int, int] | None:
        """The picked pixel of the Renderer's frame, (x, row), row 0 = top."""
        if self.pick is None:
            return None
        width, height = self.renderer.size
        fx, fy = self.pick.fraction
        return min(int(fx * width), width - 1), min(int(fy * height), height - 1)

    def update(self, state) -> None:
        """Recompute the explanation if what is drawn at the pick changed since the last time."""
        if self.pick is None:
            return
        side_name = self.pick.side if state.split else "left"
        side = state.side(side_name)
        scene = state.scene()
        params = side.params()
        # the model matrix rather than the time: a scene standing still is not explained again
        # every frame while the clock runs
        key = (self.pick, side_name, side.technique, repr(sorted(params.items())), scene.model(state.clock.phase).tobytes(),
               repr(scene.camera), id(state.maps), state.mesh_name, self.renderer.size)
        if key == self._key:
            if self.data is not None:
                self.data["phase"] = float(state.clock.phase)  # the same values hold at this time
            return
        self._key = key
        self.updates += 1
        from bumpkit.explain import Probe, explain_pixel
        from bumpkit.explain.march import height_level, height_texture

        try:
            probe = Probe(self.renderer, scene, side.spec, params, state.clock.phase)
            self.data = explain_pixel(probe, self.pixel())
            self.error = None
        except (BumpkitError, ValueError) as err:
            self.data, self.error = None, " ".join(str(err).split())
            return
        march = self.data["march"]
        if march is not None:
            lod = max(int(march["lod"]), 0)
            levels_key = (id(height_texture(probe)), lod)
            if levels_key != self._levels_key:
                self.levels = {0: height_level(probe, 0), lod: height_level(probe, lod)}
                self._levels_key = levels_key

    def snapshot(self) -> dict:
        """JSON-ready: the mode, the pick and the explanation (``save-state``)."""
        return {"mode": self.mode, "show_march": self.show_march,
                "pick": None if self.pick is None else {"side": self.pick.side, "pixel": list(self.pixel())},
                "error": self.error, "updates": self.updates, "data": self.data}
