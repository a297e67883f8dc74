"""Options that apply only beside another (bumpkit.commands.option_rules): every declared
rule, broken, is a usage error (status 2) in one line naming the option, before the command
starts; kept, the command runs. Plus the picture commands' animation options, by hand."""

from __future__ import annotations

import pytest

from bumpkit.cli import build_parser, command_parsers, main
from bumpkit.commands.option_rules import rules_of

VALUES = {"--fps": "10", "--duration": "2", "--time": "0.3", "--seconds": "1.5", "-o": "x.png",
          "--animate": "x.gif", "--port": "9"}
"""A value for each option a rule names."""


def declared():
    """(command words, rule) for every rule a parser of the command tree declares."""
    return [(prog, rule) for prog, parser in command_parsers() for rule in rules_of(parser)]


def test_the_picture_commands_declare_their_animation_options():
    rules = {(prog, kind, option, other) for prog, (kind, option, other, _, _) in declared()}
    assert (("render",), "needs", "--fps", "--animate") in rules
    assert (("render",), "excludes", "-o", "--animate") in rules
    assert {(("homework", "run"), "needs", o, "--animate") for o in ("--fps", "--duration")} <= rules
    assert {(("homework", "run"), "excludes", o, "--animate") for o in ("--time", "--seconds")} <= rules


@pytest.mark.parametrize("prog, rule", [pytest.param(p, r, id=" ".join([*p, r[1], r[0], r[2]])) for p, r in declared()])
def test_every_rule_broken_is_one_line_naming_the_option(tmp_path, monkeypatch, capsys, prog, rule):
    kind, option, other, why, unless = rule
    monkeypatch.chdir(tmp_path)
    argv = [*prog, option, VALUES[option]] + ([other, VALUES[other]] if kind == "excludes" else [])
    started = []
    monkeypatch.setattr("bumpkit.io.output_names.check_output_names", lambda args: started.append("names"))
    args = build_parser(argv).parse_args(argv)
    monkeypatch.setattr(args, "run", lambda a: started.append("run") or 0)
    monkeypatch.setattr("bumpkit.cli.build_parser", lambda argv=None: type("P", (), {"parse_args": lambda s, a: args})())
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"bumpkit: {option} {VALUES[option]}: ") and other in err
    assert why in err and "run" not in started
    assert list(tmp_path.iterdir()) == []
    if unless is not None:  # with the third option the rule holds and the command starts
        started.clear()
        capsys.readouterr()
        argv += [unless, VALUES[unless]]
        args = build_parser(argv).parse_args(argv)
        monkeypatch.setattr(args, "run", lambda a: started.append("run") or 0)
        assert main(argv) == 0 and "run" in started


@pytest.mark.gl
@pytest.mark.parametrize("option", ["--fps", "--seconds"])
def test_demo_refuses_a_turntable_rate_or_length_on_a_stage_where_nothing_moves(gl_context, tmp_path, capsys, option):
    code = main(["demo", "--no-view", "--mesh", "plane", "--size", "32x24", option, "2",
                 "--output-dir", str(tmp_path / "d")])
    gl_context.__enter__()
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and err.startswith(f"bumpkit: {option} 2: nothing on this stage moves")
    assert not (tmp_path / "d").exists()
