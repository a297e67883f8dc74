"""``bumpkit info``: what the OpenGL driver gives bumpkit."""

from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser("info", help="print the OpenGL renderer, version and capabilities")
    p.set_defaults(run=run)


def run(args) -> int:
    from bumpkit import __version__
    from bumpkit.gl import create_headless_context, query_info

    ctx = create_headless_context()
    info = query_info(ctx)
    rows = [("bumpkit", __version__), ("context", "EGL, headless"), *info.rows()]
    width = max(len(k) for k, _ in rows)
    for key, value in rows:
        print(f"{key:<{width}}  {value}")
    ctx.release()
    return 0
