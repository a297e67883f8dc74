"""``bumpkit bench --gpu-report``: one run on a GPU machine gives the README's GPU column.

Every catalogue technique at 1920 x 1080 and 3840 x 2160 against plain Phong, on the GL
timer query (the trusted clock on a real GPU) and on the wall clock (draw + glFinish),
written as the usual JSON report and as one Markdown table that names the renderer, the
driver version, the machine and how it was measured.
"""

from __future__ import annotations

GPU_SIZES = ((1920, 1080), (3840, 2160))
JSON_FILE = "bumpkit-gpu-report.json"
MARKDOWN_FILE = "bumpkit-gpu-report" + ".md"  # an output's name, not a citation of a page


def markdown_table(report: dict) -> str:
    """The render part of a bench report as Markdown: one row per technique, per size the
    GPU-query and wall medians and the ratio to the baseline on the trusted clock."""
    render, gl, machine = report["render"], report["gl"], report["machine"]
    sizes = [s["size"] for s in render["sizes"]]
    clock = render["trusted_clock"]
    by = {(row["technique"], row["size"]): row for row in render["rows"]}
    techniques = list(dict.fromkeys(row["technique"] for row in render["rows"]))
    lines = [
        f"GPU report: {gl['renderer']}, OpenGL {gl['version']}; {machine['cpu']}, {machine['cores']} cores, "
        f"{machine['system']}, Python {machine['python']}.",
        "",
        f"Median ms per frame over the timed frames after warm-up, round-robin with the baseline "
        f"(`{render['baseline']}`) in the same run; GPU = timer query, wall = draw + glFinish; the ratio is on the "
        f"{clock} clock. Made by `bumpkit bench --gpu-report`.",
        "",
    ]
    head = ["technique", "§"]
    for size in sizes:
        head += [f"{size} GPU ms", f"{size} wall ms", f"{size} vs {render['baseline']}"]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "|".join(["---", "---"] + ["---:"] * (3 * len(sizes))) + "|")
    for name in techniques:
        cells = [f"`{name}`", next(r["section"] for r in render["rows"] if r["technique"] == name)]
        for size in sizes:
            row = by.get((name, size))
            if row is None:
                cells += ["-", "-", "-"]
                continue
            c = row["clocks"]
            ratio = "1.00x" if name == render["baseline"] else f"{row['vs_baseline']:.2f}x"
            cells += [f"{c['gpu']['median_ms']:.2f}", f"{c['wall']['median_ms']:.2f}", ratio]
        lines.append("| " + " | ".join(cells) + " |")
    if not render["timer_queries_reliable"]:
        lines += ["", f"Note: {gl['renderer']} is a software rasteriser; its timer queries are not reliable, "
                      "the wall clock is the one to read."]
    return "\n".join(lines) + "\n"
