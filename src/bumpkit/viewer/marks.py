"""Where the panel's widgets are on screen, by stable keys (``split``,
``technique:left:ggsample09``, ``param:right:normal_scale``): ``click`` and ``drag`` in
``--script`` files press the real widgets through these, and can ask for a widget that is
scrolled away to be scrolled into view."""

from __future__ import annotations

from dataclasses import dataclass

from imgui_bundle import imgui


@dataclass(frozen=True)
class Box:
    """A widget's rectangle in window units (y down, ImGui's convention)."""

    x0: float
    y0: float
    x1: float
    y1: float

    @property
    def empty(self) -> bool:
        return self.x1 <= self.x0 or self.y1 <= self.y0

    def point(self, fx: float = 0.5, fy: float = 0.5) -> tuple[float, float]:
        return self.x0 + fx * (self.x1 - self.x0), self.y0 + fy * (self.y1 - self.y0)


class Marks:
    def __init__(self):
        self.boxes: dict[str, Box] = {}
        self.hidden: set[str] = set()
        self.settling: set[str] = set()  # scrolled to this frame: where it lands shows next frame
        self._reveal: set[str] = set()

    def new_frame(self) -> None:
        self.boxes = {}
        self.hidden = set()
        self.settling = set()

    def mark(self, key: str, *, framed: bool = False) -> None:
        """Record where the last widget is, if it is on screen (a scrolled-away one goes in
        ``hidden``). ``framed``: a slider or combo, whose rectangle is its frame without the
        label beside it."""
        if key in self._reveal:
            self._reveal.discard(key)
            imgui.set_scroll_here_y(0.5)
            self.settling.add(key)  # ImGui scrolls at the next frame: this rectangle is the old one
            return
        if imgui.is_item_visible():
            lo, hi = imgui.get_item_rect_min(), imgui.get_item_rect_max()
            right = min(hi.x, lo.x + imgui.calc_item_width()) if framed else hi.x
            self.boxes[key] = Box(lo.x, lo.y, right, hi.y)
        else:
            self.hidden.add(key)

    def reveal(self, key: str) -> None:
        """Scroll the widget ``key`` into view in the next frame."""
        self._reveal.add(key)

    def revealing(self, prefix: str) -> bool:
        """Whether a widget whose key starts with ``prefix`` is to be scrolled into view."""
        return any(key.startswith(prefix) for key in self._reveal)
