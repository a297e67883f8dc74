"""The atlas's HTML page: the contact sheet, the chart and every number, one static file
next to the images it shows (no scripts, no external resources)."""

from __future__ import annotations

from html import escape

from bumpkit.atlas.sheet import TRUTH_WORDS

_STYLE = """
body { font-family: sans-serif; margin: 2em; color: #222; max-width: 120em; }
table { border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: right; }
th:first-child, td:first-child { text-align: left; }
tr.front td { background: #fbeaea; }
img { max-width: 100%; border: 1px solid #ddd; }
.note { color: #555; max-width: 60em; }
"""


def _db(value) -> str:
    return "inf" if value is None else f"{value:.1f}"


def _cell(text) -> str:
    return f"<td>{escape(str(text))}</td>"


def _mesh_cells(row: dict) -> tuple:
    """Per mesh: RMSE (the sphere's interior) and whether on that mesh's front; the
    sphere's silhouette share apart."""
    cells = []
    for mesh, figures in row.get("by_mesh", {}).items():
        cells.append(f"{figures['rmse']:.2f}{' *' if figures['pareto'] else ''}")
        if "silhouette_share" in figures:
            cells.append(f"{100 * figures['silhouette_share']:.1f} %")
    return tuple(cells)


def _mesh_heads(report: dict) -> tuple:
    heads = []
    for mesh in dict.fromkeys(v["mesh"] for v in report["views"]):
        heads.append(f"{mesh} RMSE" + (" (interior)" if mesh == "sphere" else ""))
        if mesh == "sphere":
            heads.append("sphere silhouette")
    return tuple(heads)


def _summary_table(report: dict) -> str:
    head = ("technique", "§", "RMSE", "PSNR dB", "SSIM", "ms", "fetches/px", "Pareto", *_mesh_heads(report))
    lines = ["<p>RMSE pools every view; the per-mesh columns pool that mesh's views (* on that mesh's Pareto "
             "front); on the sphere the interior, where both pictures cover, apart from the silhouette term, "
             "the share of pixels only one covers.</p>",
             "<table>", "<tr>" + "".join(f"<th>{escape(h)}</th>" for h in head) + "</tr>"]
    for row in sorted(report["entries"], key=lambda r: r["summary"]["ms"]):
        s = row["summary"]
        cells = (f"{row['label']} ({row['technique']})", row["section"], f"{s['rmse']:.2f}", _db(s["psnr_db"]),
                 f"{s['ssim']:.3f}", f"{s['ms']:.2f}", f"{s['fetches_per_pixel']:.1f}", "yes" if s["pareto"] else "",
                 *_mesh_cells(row))
        css = ' class="front"' if s["pareto"] else ""
        lines.append(f"<tr{css}>" + "".join(_cell(c) for c in cells) + "</tr>")
    t = report["truth"]
    lines.append("<tr>" + "".join(_cell(c) for c in ("ground truth (displaced mesh)", "§9", "0", "inf", "1", f"{t['ms']:.2f}",
                                                      "", "", *([""] * len(_mesh_heads(report))))) + "</tr>")
    lines.append("</table>")
    return "\n".join(lines)


def _angle(view: dict) -> str:
    degrees = f"{view['degrees']:g} deg"
    return degrees if view["angle"].startswith(f"{view['degrees']:g}") else f"{view['angle']}, {degrees}"


def _view_table(report: dict, metric: str, fmt) -> str:
    views = report["views"]
    head = "<tr><th>technique</th>" + "".join(f"<th>{escape(v['mesh'])}<br>{escape(_angle(v))}</th>" for v in views) + "</tr>"
    lines = ["<table>", head]
    for row in report["entries"]:
        values = {f["view"]: f[metric] for f in row["views"]}
        lines.append("<tr>" + _cell(row["label"]) + "".join(_cell(fmt(values[v["key"]])) for v in views) + "</tr>")
    lines.append("</table>")
    return "\n".join(lines)


def atlas_html(report: dict) -> str:
    """The page for a report whose ``files`` name the images beside it."""
    s, t, files = report["settings"], report["truth"], report["files"]
    tracer = ", ".join(f"{c['view']} {_db(c['psnr_db'])} dB" for c in t["tracer_check"]) or "not run"
    triangles = ", ".join(f"{mesh} {n:,}" for mesh, n in t["triangles"].items())
    skipped = "".join(f"<li><code>{escape(k['technique'])}</code>: {escape(k['reason'])}</li>" for k in report["skipped"])
    machine = report["machine"]
    parts = [
        "<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">', "<title>bumpkit technique atlas</title>",
        f"<style>{_STYLE}</style>", "</head>", "<body>",
        "<h1>bumpkit technique atlas</h1>",
        f"<p class=\"note\">{escape(s['material'])} height field, {escape(s['texels'])} texels, height scale "
        f"{s['height_scale']:g} texture units (normal map nz {s['nz']:.3g}); views of {escape(s['size'])} pixels; cost in ms per "
        f"frame at {escape(s['cost_size'])} on the <b>{escape(s['clock'])}</b> clock, {escape(report['gl']['renderer'])} "
        f"({escape(report['gl']['version'])}), {escape(machine['cpu'])}, {machine['cores']} cores.</p>",
        f"<p class=\"note\">Ground truth: {escape(TRUTH_WORDS)}, {t['vertices_per_texel']} vertices per texel "
        f"({escape(triangles)} triangles). Its agreement with the numpy ray tracer of the exact height field "
        f"(plane only): {escape(tracer)}. Errors are counted over the pixels both pictures cover on the plane (its cut-off "
        "edge is no technique's doing) and over the pixels either covers on the sphere (silhouettes count). Self-shadowing "
        "is off everywhere: the truth casts no shadows.</p>",
        f'<h2>Contact sheet</h2><p><img src="{escape(files["contact_sheet"])}" alt="contact sheet"></p>',
        f'<h2>Quality against cost</h2><p><img src="{escape(files["chart"])}" alt="error against ms per frame"></p>',
        "<h2>Summary</h2>", "<p class=\"note\">RMSE in 8-bit levels pooled over all views' compared pixels (PSNR from it); "
        "SSIM and ms are means over the views; the Pareto rows are those no other row beats on both error and ms.</p>",
        _summary_table(report),
        "<h2>PSNR per view (dB)</h2>", _view_table(report, "psnr_db", _db),
        "<h2>SSIM per view</h2>", _view_table(report, "ssim", lambda v: f"{v:.3f}"),
        "<h2>ms per frame per view</h2>", _view_table(report, "ms", lambda v: f"{v:.2f}"),
        "<h2>Texture fetches per pixel per view</h2>", _view_table(report, "fetches_per_pixel", lambda v: f"{v:.1f}"),
        f"<p class=\"note\">Fetches: {escape(s['fetch_method'])}.</p>",
        f"<h2>Not in the atlas</h2><ul>{skipped}</ul>",
        f'<p class="note">Numbers: <a href="{escape(files["json"])}">{escape(files["json"])}</a> '
        f'(schema <a href="{escape(files["schema"])}">{escape(files["schema"])}</a>).</p>',
        "</body>", "</html>", "",
    ]
    return "\n".join(parts)


__all__ = ["atlas_html"]
