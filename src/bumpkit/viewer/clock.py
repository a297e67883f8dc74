"""The animation clock: ggsample09's phase ``t`` advanced by wall time, with play / pause,
scrubbing and a speed factor.

At speed ``k`` a frame of ``Δs`` seconds moves the phase by ``k Δs / T`` (``T`` = the
scene's cycle, 5 s in ggsample09), wrapped into [0, 1); speed 1 is the original's pace,
negative speeds run backwards.
"""

from __future__ import annotations

from dataclasses import dataclass

from bumpkit import validation

SPEED_RANGE = (-4.0, 4.0)


@dataclass
class AnimationClock:
    phase: float = 0.0
    playing: bool = True
    speed: float = 1.0
    cycle_seconds: float = 5.0

    def advance(self, seconds: float) -> float:
        """Move on by one frame's ``seconds`` when playing; returns the new phase."""
        if self.playing:
            self.phase = (self.phase + self.speed * seconds / self.cycle_seconds) % 1.0
        return self.phase

    def scrub(self, phase) -> None:
        """Jump to ``phase`` (a time >= 0, as ``--time`` takes it, wrapped into [0, 1));
        1.0 is the end of the cycle, shown as 0."""
        self.phase = validation.phase(phase) % 1.0

    def set_speed(self, speed) -> None:
        lo, hi = SPEED_RANGE
        self.speed = validation.number(speed, "animation speed", low=lo, high=hi)
