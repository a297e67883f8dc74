"""``bumpkit web``: write the static site (the browser playground), or serve it.

``-o DIR`` writes plain files any static host serves (:func:`bumpkit.web.site_writer.write_site`);
``--serve`` serves the site on 127.0.0.1 (``-o``'s folder, else a temporary one that goes
when the server stops) until Ctrl-C; ``--open`` also opens it in the default browser.
"""

from __future__ import annotations

from bumpkit.commands.option_rules import needs
from bumpkit.io.output_names import add_output_option
from bumpkit.i18n import N_, shown, Text, tr

DEFAULT_PORT = 8000


def register(sub) -> None:
    p = sub.add_parser("web", help="write the browser playground as a static site, or serve it on 127.0.0.1")
    add_output_option(p, "-o", "--output", kinds=("folder",), default=None, metavar="DIR",
                      help="folder to write the site into (static files: any web host serves them)")
    p.add_argument("--serve", action="store_true", default=False,
                   help="serve the site on 127.0.0.1 until Ctrl-C (-o's folder, else a temporary one)")
    p.add_argument("--port", type=_port, default=None, help=Text(N_("--serve's port (default {default_port}; 0: any free one)"), default_port=DEFAULT_PORT))
    p.add_argument("--open", action="store_true", default=False, help="--serve: open the playground in the default browser")
    p.add_argument("--presets", type=_names, default=None, metavar="A,B,...",
                   help="only these presets (default: every one the browser can draw)")
    needs(p, "--port", "--serve", "the port of the server")
    p.set_defaults(run=run)


def _port(text: str) -> int:
    from bumpkit.cli import option_type
    from bumpkit.validation import whole_number

    return option_type(lambda t: whole_number(t, "port", low=0, high=65535), "port")(text)


def _names(text: str) -> list[str]:
    import argparse

    from bumpkit.errors import InputError
    from bumpkit.i18n import said
    from bumpkit.techniques import get_preset

    names = [part.strip() for part in text.split(",") if part.strip()]
    if not names:
        raise argparse.ArgumentTypeError(shown(Text(N_("{text} names no preset"), text=repr(text))))
    try:
        return [get_preset(name).name for name in names]
    except InputError as err:
        raise argparse.ArgumentTypeError(said(err)) from None


def run(args) -> int:
    import shutil
    import tempfile
    from pathlib import Path

    from bumpkit.errors import UsageError
    from bumpkit.web.site_writer import write_site

    if args.output is None and not args.serve:
        raise UsageError(Text(N_("give -o DIR (write the site) or --serve (serve it), or both")))
    if args.open and not args.serve:  # a flag: option_rules' needs() words valued options
        raise UsageError(Text(N_("--open: applies to --serve (it opens the served site)")))
    folder = Path(args.output) if args.output is not None else Path(tempfile.mkdtemp(prefix="bumpkit-web-"))
    try:
        report = write_site(folder, args.presets)
        size = f"{report.total_bytes / 2**20:.1f}"
        print(tr("{folder}: {drawn} presets drawn in the browser, {not_drawn} not ({size} MiB); open playground.html",
                 folder=folder, drawn=len(report.drawn), not_drawn=len(report.not_drawn), size=size)
              if args.output is not None else tr("site written ({drawn} presets, {size} MiB)", drawn=len(report.drawn),
                                                 size=size))
        for name, why in report.not_drawn.items():
            print(tr("  not drawn: {name}: {why}", name=name, why=why))
        if args.serve:
            serve(folder, DEFAULT_PORT if args.port is None else args.port, open_browser=args.open)
    finally:
        if args.output is None:
            shutil.rmtree(folder, ignore_errors=True)
    return 0


def serve(folder, port: int, *, open_browser: bool = False) -> None:
    """Serve ``folder`` on ``http://127.0.0.1:port/`` until interrupted (only this machine
    can reach it); a port that cannot be had (in use, privileged) is a one-line
    :class:`~bumpkit.errors.EnvironmentProblem` naming ``--port`` (exit status 3)."""
    from functools import partial
    from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer

    from bumpkit.errors import EnvironmentProblem
    from bumpkit.io._text import os_reason

    class Handler(SimpleHTTPRequestHandler):
        extensions_map = {**SimpleHTTPRequestHandler.extensions_map, ".js": "text/javascript",
                          ".json": "application/json", ".bin": "application/octet-stream"}

        def log_message(self, format, *args):  # noqa: A002 - the base class's name
            pass

    try:
        httpd = ThreadingHTTPServer(("127.0.0.1", port), partial(Handler, directory=str(folder)))
    except OSError as err:
        raise EnvironmentProblem(Text(N_("--port {port}: cannot serve there: {os_reason}"), port=port, os_reason=os_reason(err))) from None
    url = f"http://127.0.0.1:{httpd.server_address[1]}/playground.html"
    print(tr("serving {url} (Ctrl-C stops)", url=url), flush=True)
    if open_browser:
        import webbrowser

        webbrowser.open(url)
    with httpd:
        httpd.serve_forever()
