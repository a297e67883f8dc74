"""``bumpkit info``: what the OpenGL driver gives bumpkit."""

from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser("info", help="print the OpenGL renderer, version and capabilities")
    p.set_defaults(run=run)


def run(args) -> int:
    from bumpkit import __version__
    from bumpkit.gl import query_info
    from bumpkit.gl.context import open_context
    from bumpkit.i18n import cell_width, pad, shown

    ctx, report = open_context()
    info = query_info(ctx)
    rows = [(shown(key), shown(value)) for key, value in [("bumpkit", __version__), *report.rows(), *info.rows()]]
    width = max(cell_width(key) for key, _ in rows)
    for key, value in rows:
        print(f"{pad(key, width)}  {value}")  # Japanese headings take two columns a character
    ctx.release()
    return 0
