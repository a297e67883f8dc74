"""The halves of the viewer's comparison: a technique each, the parameter values set for
it and the light it is lit by (:class:`Side`); no OpenGL here."""

from __future__ import annotations

from dataclasses import dataclass, field

from bumpkit.errors import InputError
from bumpkit.techniques import CATALOGUE, Technique, get_technique
from bumpkit.techniques.lighting import LIGHT_EYE
from bumpkit.i18n import N_, Text

MODEL_TECHNIQUE = "model"
"""A half's technique name for a loaded model file's own materials (as ``bumpkit render
--mesh FILE`` draws them): not in the catalogue, offered while a model is loaded."""
LIGHT = "light_eye"
"""The lighting parameter the Light section edits; each half has its own (a comparison may
differ in it), and the Light section moves both unless told one."""


@dataclass
class Side:
    """One half of the comparison: a technique, the parameter values set for it (kept per
    technique, so switching away and back keeps them) and the light it is lit by."""

    technique: str
    light: tuple[float, float, float]
    values: dict[str, dict[str, object]] = field(default_factory=dict)
    look: dict[str, object] = field(default_factory=dict)  # the state's, shared by both halves
    own: Technique | None = None  # a loaded model's own material (MODEL_TECHNIQUE)
    # a loaded model: a catalogue name -> (the technique on the model's material, the
    # material's values for it) (sources.ModelStage.on_material)
    on_model: object = None

    def __post_init__(self):
        self._check(self.technique)
        self.home_light = self.light
        self._before_model = self.technique

    def _check(self, name: str) -> None:
        if name == MODEL_TECHNIQUE:
            if self.own is None:
                raise InputError(Text(N_("technique {model_technique} (a model file's own materials): no model "
                                           "file is loaded"), model_technique=repr(MODEL_TECHNIQUE)))
        else:
            get_technique(name)

    @property
    def spec(self) -> Technique:
        if self.technique == MODEL_TECHNIQUE:
            return self.own
        if self.on_model is not None:
            return self.on_model(self.technique)[0]
        return get_technique(self.technique)

    def _material_values(self) -> dict:
        """A catalogue technique on a model: the material's values (its lighting core and
        factors), under the Look section's and the half's own; else none."""
        if self.technique == MODEL_TECHNIQUE or self.on_model is None:
            return {}
        return {k: v for k, v in self.on_model(self.technique)[1].items() if k != LIGHT}

    def has(self, name: str) -> bool:
        return any(p.name == name for p in self.spec.all_parameters())

    def value(self, name: str):
        """The current value of a parameter: set for this technique, else the Look
        section's, else its default."""
        if name == LIGHT:
            return self.light
        own = self.values.get(self.technique, {})
        if name in own:
            return own[name]
        if name in self.look:
            return self.look[name]
        material = self._material_values()
        return material[name] if name in material else self.spec.parameter(name).default

    def params(self) -> dict[str, object]:
        """What the Renderer gets: the Look section's values the technique has, the values
        set for the current technique, and the light."""
        look = {name: value for name, value in self.look.items() if self.has(name)}
        return {**self._material_values(), **look, **self.values.get(self.technique, {}), LIGHT: self.light}

    def select(self, name: str) -> None:
        self._check(name)
        self.technique = name

    def adopt_model(self, technique: Technique, params: dict, on_model=None, *, select: bool = True) -> None:
        """Draw a model file's own materials, with its values and light; ``on_model``
        (a catalogue name -> (technique, material values)) is what a catalogue technique
        draws on the model. ``select=False`` keeps the half's technique (one named on the
        command line), drawn on the model's material."""
        if self.technique != MODEL_TECHNIQUE:
            self._before_model = self.technique
        self.own, self.on_model = technique, on_model
        values = {k: v for k, v in params.items() if k != LIGHT and k not in self.look}
        self.values[MODEL_TECHNIQUE] = values
        if LIGHT in params:
            self.light = self.home_light = LIGHT_EYE.check(params[LIGHT])
        if select:
            self.technique = MODEL_TECHNIQUE

    def drop_model(self) -> None:
        if self.technique == MODEL_TECHNIQUE:
            self.technique = self._before_model
        self.own = self.on_model = None
        self.values.pop(MODEL_TECHNIQUE, None)

    def set_param(self, name: str, value) -> None:
        """Set a parameter (a number, a vector or comma list, a choice's option name),
        checked against its range."""
        checked = self.spec.parameter(name).check(value)
        if name == LIGHT:
            self.set_light(checked)
        else:
            self.values.setdefault(self.technique, {})[name] = checked

    def set_light(self, direction) -> None:
        """The light's direction, checked as every ``light_eye`` is (three finite numbers in
        range, not all zero)."""
        self.light = LIGHT_EYE.check(direction)

    def reset_params(self) -> None:
        self.values.pop(self.technique, None)


def make_side(technique: str, params: dict | None, light, look: dict | None = None) -> Side:
    """A half with a technique and parameter values (a ``light_eye`` among them lights it)."""
    params = dict(params or {})
    side = Side(technique, LIGHT_EYE.check(light), look=look if look is not None else {})
    if LIGHT in params:
        side.set_param(LIGHT, params.pop(LIGHT))
        side.home_light = side.light
    for name, value in params.items():
        side.set_param(name, value)
    return side


def other_technique(name: str) -> str:
    """The first catalogue technique that is not ``name`` (the split view's first partner)."""
    return next((t for t in CATALOGUE if t != name), name)
