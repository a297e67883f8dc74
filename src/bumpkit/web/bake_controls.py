"""The bake page's controls, read from ``bumpkit bake normal``'s own argparse declaration.

Every option of ``bake normal`` is either a control of ``bake.html`` (made here from its
action: the choices, the default, the help text, the flag the page writes into the
command line it shows) or in :data:`LEFT_OUT` with the reason the page has no use for it;
a test fails when the command gains an option that is neither. The numbers' ranges are
those the bakers accept (:mod:`bumpkit.maps.conventions`, :mod:`bumpkit.maps.filters`).
The page (``pages/bake.js``) bakes with the same float32 steps as
:func:`bumpkit.maps.normal_from_height` (``pages/bake_math.js``).
"""

from __future__ import annotations

import argparse

LEFT_OUT = {
    "help": "a command-line switch",
    "inputs": "the page bakes the one image dropped on it or opened",
    "output": "the page offers the map as a download, named <stem>_normal.png as bake names it in a folder",
    "format": "the page writes PNG only; .exr and .npy are for files on disk",
    "half": "applies to .exr/.npy output only",
    "compression": "the pixels are the same either way; the browser's deflate packs them",
    "force": "a download never replaces a file",
    "jobs": "one image, baked in the page",
}
"""``bake normal``'s options the page does not offer, each with why."""

BAKE_PAGE_FILES = ("bake.html", "bake.js", "bake_math.js", "bake_preview.js", "png_read.js")
"""The bake page's own files in ``bumpkit/web/pages`` (it also uses the playground's
``draw.js``, ``data.js``, ``query.js``, ``matrices.js``, ``png.js`` and ``style.css``)."""

MAX_TEXELS = 2048 * 2048
"""The largest image the page bakes (it holds about 40 bytes a texel in float32 arrays);
``bumpkit bake normal`` bakes larger ones."""


def bake_normal_parser() -> argparse.ArgumentParser:
    """The ``bumpkit bake normal`` parser, as the command line builds it."""
    from bumpkit.cli import build_parser, command_parsers

    return dict(command_parsers(build_parser(["bake", "normal"])))[("bake", "normal")]


def _number_ranges() -> dict[str, dict]:
    """The range and the default of each number option, from the maps that check them."""
    from bumpkit.maps.conventions import DEFAULT_STRENGTH, GGSAMPLE09_SCALE, STRENGTH_RANGE
    from bumpkit.maps.filters import MAX_BLUR_SIGMA
    from bumpkit.validation import DEFAULT_NZ

    low, high = STRENGTH_RANGE
    return {
        "strength": {"minimum": low, "maximum": high, "default": DEFAULT_STRENGTH},
        # 510 / s in nine digits: the page shows them (510 / 0.00051 is 1e6, not 999999.9999999999)
        "nz": {"minimum": float(f"{GGSAMPLE09_SCALE / high:.9g}"), "maximum": float(f"{GGSAMPLE09_SCALE / low:.9g}"),
               "default": DEFAULT_NZ},
        "blur": {"minimum": 0.0, "maximum": MAX_BLUR_SIGMA, "default": 0.0},
    }


def _control(action: argparse.Action, parser: argparse.ArgumentParser, ranges: dict) -> dict:
    flag = max(action.option_strings, key=len)
    base = {"name": action.dest, "flag": flag, "help": action.help or ""}
    if isinstance(action, argparse._StoreTrueAction):
        return {**base, "kind": "flag", "default": False}
    if action.choices is not None:
        default = action.default if action.default is not None else parser.get_default(f"default_{action.dest}")
        return {**base, "kind": "choice", "options": [str(c) for c in action.choices], "default": str(default)}
    if action.dest in ranges:
        return {**base, "kind": "number", **ranges[action.dest]}
    raise ValueError(f"bake normal {flag}: the page does not know how to offer this option (add it to LEFT_OUT with why)")


def bake_controls() -> dict:
    """``{"controls": [...], "exclusive": [[name, ...]], "left_out": {...}, "max_texels": n}``.

    A control is ``{"name", "flag", "help", "kind", "default", ...}``: ``kind`` "choice"
    (``options``; the flag is followed by the option, except for a switch pair such as
    ``--wrap``/``--clamp``, whose ``switches`` map each option to its own flag), "flag"
    (on or off) or "number" (``minimum``, ``maximum``; empty means not given). Options in
    one ``exclusive`` list are the command's mutually exclusive ones (``--strength`` and
    ``--nz``): the page gives at most one of them.
    """
    parser = bake_normal_parser()
    ranges = _number_ranges()
    controls: dict[str, dict] = {}
    for action in parser._actions:
        if action.dest in LEFT_OUT:
            continue
        if isinstance(action, argparse._StoreConstAction) and not isinstance(action, argparse._StoreTrueAction):
            # one dest set by several switches (--wrap / --clamp): one choice
            entry = controls.setdefault(action.dest, {"name": action.dest, "kind": "choice", "options": [],
                                                      "switches": {}, "default": parser.get_default(action.dest),
                                                      "help": ""})
            entry["options"].append(action.const)
            entry["switches"][action.const] = action.option_strings[0]
            entry["help"] += ("; " if entry["help"] else "") + f"{action.option_strings[0]}: {action.help}"
            continue
        controls[action.dest] = _control(action, parser, ranges)
    exclusive = [sorted({a.dest for a in group._group_actions}) for group in parser._mutually_exclusive_groups]
    return {"controls": list(controls.values()), "exclusive": [names for names in exclusive if len(names) > 1],
            "left_out": dict(LEFT_OUT), "max_texels": MAX_TEXELS}


def bake_page_data() -> str:
    """:func:`bake_controls` and the page's words in every language
    (:func:`bumpkit.web.bake_texts.bake_texts`) as the JSON that ``bake.html`` holds (safe
    inside ``<script>``)."""
    import json

    from bumpkit.web.bake_texts import bake_texts

    return json.dumps({**bake_controls(), **bake_texts()}).replace("</", "<\\/")


__all__ = ["BAKE_PAGE_FILES", "LEFT_OUT", "MAX_TEXELS", "bake_controls", "bake_normal_parser", "bake_page_data"]
