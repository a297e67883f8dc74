"""``bumpkit bake`` end to end: file values against the library, batches, refusals, bad input."""

from __future__ import annotations

import struct
import zlib

import numpy as np
import OpenEXR
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from PIL import Image

from bumpkit.cli import main
from bumpkit.io import load_image, write_png
from bumpkit.maps import (
    blinn_offsets,
    cube_face_directions,
    decode_map,
    encode_map,
    encode_unorm8,
    height_to_normal,
    normal_from_height,
)


def run(capsys, *args):
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def pixels(path):
    return load_image(path).pixels


def exr_channels(path):
    with OpenEXR.File(str(path), separate_channels=True) as exr:
        return {name: np.array(ch.pixels) for name, ch in exr.channels().items()}


@pytest.fixture
def height_png(tmp_path):
    r, x = np.mgrid[0:48, 0:64]
    height = (120 + 90 * np.sin(x / 4.0) * np.cos(r / 5.0) + 30 * (x > 40)).astype(np.uint8)
    path = tmp_path / "rock.png"
    write_png(path, height)
    return path, height


# --- values ----------------------------------------------------------------------------------


def test_ggsample09_normal_map_bit_for_bit(tmp_path, capsys, height_png):
    src, height = height_png
    out = tmp_path / "n.png"
    code, stdout, err = run(capsys, "bake", "normal", src, "-o", out, "--nz", "10", "--y", "down")
    assert code == 0, err
    assert stdout.strip().startswith("bake normal: 1 file(s) written (") and ", 0 failed" in stdout
    assert np.array_equal(pixels(out), encode_unorm8(height_to_normal(height)))
    # The default is +Y up: green mirrored, the rest the same.
    up = tmp_path / "up.png"
    assert run(capsys, "bake", "normal", src, "-o", up, "--nz", "10")[0] == 0
    a, b = pixels(up).astype(int), pixels(out).astype(int)
    assert np.array_equal(a[..., [0, 2, 3]], b[..., [0, 2, 3]])
    assert np.abs(a[..., 1] + b[..., 1] - 255).max() <= 1  # 0.5 (-g) + 0.5 after rounding


@pytest.mark.parametrize("extra", [(), ("--method", "sobel", "--clamp"), ("--blur", "1.5", "--invert-height", "--y", "down")])
@pytest.mark.parametrize("command", ["normal", "blinn"])
def test_strength_and_nz_write_the_same_file(tmp_path, capsys, command, extra):
    # Two spellings of one setting (strength = 510 / nz): the same bytes, not just close.
    rng = np.random.default_rng(24)
    src = tmp_path / "noise.png"
    write_png(src, rng.integers(0, 256, (96, 128), dtype=np.uint8))
    files = []
    for spelling in (("--strength", "51"), ("--nz", "10"), (), ("--strength", "7.3"), ("--nz", str(510 / 7.3))):
        files.append(tmp_path / f"{command}{len(files)}.npy")
        code, _, err = run(capsys, "bake", command, src, "-o", files[-1], *spelling, *extra)
        assert code == 0, err
    first, by_nz, default, other, other_nz = (np.load(path) for path in files)
    assert first.tobytes() == by_nz.tobytes() == default.tobytes()
    assert other.tobytes() == other_nz.tobytes() and other.tobytes() != first.tobytes()


def test_float_outputs_are_signed_and_exact(tmp_path, capsys, height_png):
    src, height = height_png
    want = normal_from_height(height, method="scharr", strength=20.0)
    exr, npy, half = tmp_path / "n.exr", tmp_path / "n.npy", tmp_path / "h.exr"
    for path, extra in ((exr, ()), (npy, ()), (half, ("--half",))):
        code, _, err = run(capsys, "bake", "normal", src, "-o", path, "--method", "scharr", "--strength", "20", *extra)
        assert code == 0, err
    channels = exr_channels(exr)
    assert sorted(channels) == ["A", "B", "G", "R"] and channels["R"].dtype == np.float32
    got = np.stack([channels[c] for c in "RGBA"], axis=2)
    assert np.array_equal(got, want) and got[..., :2].min() < -0.1  # signed, no 0.5 n + 0.5
    assert np.array_equal(np.load(npy), want)
    halves = exr_channels(half)
    assert halves["R"].dtype == np.float16
    np.testing.assert_allclose(halves["G"], want[..., 1], atol=1e-3)


def test_sixteen_bit_png_in_and_out(tmp_path, capsys):
    fine = np.tile(np.arange(30000, 30064, dtype=np.uint16), (32, 1))  # steps below 1/255
    src, out, out16 = tmp_path / "fine.png", tmp_path / "n.npy", tmp_path / "n16.png"
    write_png(src, fine, bits=16)
    assert run(capsys, "bake", "normal", src, "-o", out, "--strength", "65535", "--clamp")[0] == 0
    normal = np.load(out)
    np.testing.assert_allclose(normal[5, 5, :3], [-(2**-0.5), 0, 2**-0.5], atol=1e-6)
    assert run(capsys, "bake", "normal", src, "-o", out16, "--bits", "16", "--strength", "65535", "--clamp")[0] == 0
    stored = pixels(out16)
    assert stored.dtype == np.uint16
    assert np.array_equal(stored, encode_map(normal_from_height(fine, strength=65535, border="clamp"), bits=16))


BAKES_TO_PNG = {
    "normal": ("normal", "{src}", "-o", "{out}"),
    "normal 16-bit": ("normal", "{src}", "-o", "{out}", "--bits", "16"),
    "blinn": ("blinn", "{src}", "-o", "{out}"),
    "cubemap cross": ("cubemap", "--size", "8", "--layout", "cross", "-o", "{out}"),
}


@pytest.mark.parametrize("bake", list(BAKES_TO_PNG))
def test_compression_fast_and_small_make_the_same_pixels_small_not_larger(tmp_path, capsys, height_png, bake):
    src, _ = height_png
    made = {}
    for setting in ("fast", "small", None):
        out = tmp_path / f"{setting}.png"
        args = [a.format(src=src, out=out) for a in BAKES_TO_PNG[bake]]
        code, _, err = run(capsys, "bake", *args, *(("--compression", setting) if setting else ()))
        assert code == 0, err
        assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        with Image.open(out) as image:
            image.verify()  # Pillow's own check of the chunks and CRCs
        made[setting] = out
    np.testing.assert_array_equal(pixels(made["fast"]), pixels(made["small"]))
    assert made["small"].stat().st_size <= made["fast"].stat().st_size
    assert made[None].read_bytes() == made["fast"].read_bytes()  # fast is the default


def test_every_option_changes_the_file(tmp_path, capsys):
    r, x = np.mgrid[0:32, 0:32]
    rgba = np.zeros((32, 32, 4), np.uint8)
    rgba[..., 0] = (128 + 100 * np.sin(x / 3.0)).astype(np.uint8)
    rgba[..., 1] = (128 + 100 * np.cos(r / 2.0)).astype(np.uint8)
    rgba[..., 2] = ((x * 7 + r * 3) % 256).astype(np.uint8)
    rgba[..., 3] = (x * 8).astype(np.uint8)
    src = tmp_path / "c.png"
    write_png(src, rgba)

    def bake(*options):
        out = tmp_path / f"o{len(list(tmp_path.iterdir()))}.npy"
        code, _, err = run(capsys, "bake", "normal", src, "-o", out, *options)
        assert code == 0, err
        return np.load(out)

    base = bake()
    for options in (("--method", "sobel"), ("--method", "scharr"), ("--method", "sobel5"), ("--strength", "9"),
                    ("--nz", "3"), ("--invert-height",), ("--clamp",), ("--y", "down"), ("--blur", "1.2"),
                    ("--channel", "r"), ("--channel", "g"), ("--channel", "b"), ("--channel", "a"), ("--alpha", "keep")):
        assert not np.array_equal(bake(*options), base), options
    assert bake("--alpha", "none").shape == (32, 32, 3)
    kept = bake("--alpha", "keep")
    np.testing.assert_allclose(kept[..., 3], rgba[..., 3] / 255.0, atol=1e-7)
    by_red = bake("--channel", "r", "--alpha", "none")
    assert np.array_equal(by_red, normal_from_height(rgba[..., 0], alpha="none"))
    assert not np.array_equal(bake("--wrap"), bake("--clamp"))


def test_blinn_offsets_files(tmp_path, capsys, height_png):
    src, height = height_png
    exr, png = tmp_path / "b.exr", tmp_path / "b.png"
    assert run(capsys, "bake", "blinn", src, "-o", exr, "--method", "sobel")[0] == 0
    channels = exr_channels(exr)
    want = blinn_offsets(height, method="sobel")
    assert sorted(channels) == ["G", "R"]
    assert np.array_equal(np.stack([channels["R"], channels["G"]], axis=2), want)
    code, out, _ = run(capsys, "bake", "blinn", src, "-o", png, "--method", "sobel")
    assert code == 0
    scale = float(out.split("* ")[1].split()[0])
    assert scale == 2.0 ** np.ceil(np.log2(np.abs(want).max()))
    stored = pixels(png)
    assert stored.shape[2] == 3 and not stored[..., 2].any()
    decoded = decode_map(stored[..., :2], signed=2) * scale
    assert np.abs(decoded - want).max() <= scale / 255 * (1 + 1e-4)  # half a step of 2 / 255
    code, _, err = run(capsys, "bake", "blinn", src, "-o", tmp_path / "c.png", "--offset-range", "0.5")
    assert code == 0 and "were clipped" in err


def test_height_round_trip_through_files(tmp_path, capsys, height_png):
    src, height = height_png
    normals, back, back_png = tmp_path / "n.exr", tmp_path / "h.npy", tmp_path / "h.png"
    assert run(capsys, "bake", "normal", src, "-o", normals, "--clamp")[0] == 0
    code, _, err = run(capsys, "bake", "height", normals, "-o", back, "--clamp", "--no-rescale")
    assert code == 0 and err == ""
    recovered = np.load(back)
    h = height / 255.0
    np.testing.assert_allclose(recovered - recovered.mean(), h - h.mean(), atol=1e-5)
    assert run(capsys, "bake", "height", normals, "-o", back_png, "--clamp")[0] == 0
    stored = pixels(back_png)
    assert stored.dtype == np.uint16 and stored.min() == 0 and stored.max() == 65535
    want = (h - h.min()) / (h.max() - h.min())
    assert np.abs(stored[..., 0] / 65535.0 - want).max() < 1e-4


def test_mips_and_cubemap_files(tmp_path, capsys, height_png):
    src, height = height_png
    normals = tmp_path / "n.png"
    assert run(capsys, "bake", "normal", src, "-o", normals, "--method", "sobel")[0] == 0
    code, out, err = run(capsys, "bake", "mips", normals, "-o", tmp_path / "mips", "--toksvig")
    assert code == 0, err
    files = sorted((tmp_path / "mips").iterdir())
    assert [f.name for f in files] == [f"n_mip{k}.png" for k in range(7)]  # 48x64 .. 1x1
    assert [pixels(f).shape for f in files] == [(48, 64, 4), (24, 32, 4), (12, 16, 4), (6, 8, 4), (3, 4, 4), (1, 2, 4), (1, 1, 4)]
    for f in files:
        level = decode_map(pixels(f))
        np.testing.assert_allclose(np.linalg.norm(level[..., :3], axis=-1), 1.0, atol=0.01)
        assert (level[..., 3] > 0).all() and (level[..., 3] <= 1).all()
    assert (pixels(files[0])[..., 3] == 255).all() and pixels(files[-1])[0, 0, 3] < 255

    assert run(capsys, "bake", "cubemap", "--size", "8", "-o", tmp_path / "cube")[0] == 0
    names = ["posx", "negx", "posy", "negy", "posz", "negz"]
    directions = cube_face_directions(8)
    for face, name in enumerate(names):
        stored = pixels(tmp_path / "cube" / f"{name}.png")
        assert stored.shape == (8, 8, 3)
        assert np.abs(decode_map(stored) - directions[face]).max() <= 1 / 255 + 1e-6
    assert run(capsys, "bake", "cubemap", "--size", "8", "--layout", "cross", "-o", tmp_path / "x.exr")[0] == 0
    cross = exr_channels(tmp_path / "x.exr")
    assert cross["R"].shape == (24, 32)
    assert np.array_equal(cross["B"][8:16, 8:16], directions[4][..., 2])  # +Z in the centre


# --- batches ---------------------------------------------------------------------------------


def test_folder_batch_with_jobs_and_force(tmp_path, capsys):
    folder = tmp_path / "in"
    folder.mkdir()
    rng = np.random.default_rng(0)
    maps = {}
    for name in ("a", "b", "c"):
        maps[name] = rng.integers(0, 256, (16, 24), dtype=np.uint8)
        write_png(folder / f"{name}.png", maps[name])
    (folder / "notes.txt").write_text("not an image")
    out = tmp_path / "out"
    code, stdout, err = run(capsys, "bake", "normal", folder, "-o", out, "--jobs", "2", "--method", "sobel")
    assert code == 0, err
    assert sorted(p.name for p in out.iterdir()) == ["a_normal.png", "b_normal.png", "c_normal.png"]
    assert "bake normal: 3 file(s) written in" in stdout and ", 0 failed" in stdout
    for name, height in maps.items():
        assert np.array_equal(pixels(out / f"{name}_normal.png"), encode_map(normal_from_height(height, method="sobel")))

    before = (out / "a_normal.png").read_bytes()
    code, _, err = run(capsys, "bake", "normal", folder, "-o", out)
    assert code == 1 and err.count("\n") == 1
    assert "already exists (and 2 more); pass --force to replace it" in err
    assert (out / "a_normal.png").read_bytes() == before
    code, _, err = run(capsys, "bake", "normal", folder, "-o", out, "--force")
    assert code == 0, err
    assert (out / "a_normal.png").read_bytes() != before  # central now, sobel before


# --- --jobs: processes and threads chosen together --------------------------------------------

MPX2 = 2048 * 2048
MPX4 = 4096 * 4096


@pytest.mark.parametrize(
    "jobs, cores, pixels, want",
    [
        ("auto", 2, [MPX2] * 6, (1, 2)),  # the batch: start-up outweighs what 2 processes save
        ("auto", 2, [MPX2], (1, 2)),  # one file
        ("auto", 16, [64 * 64] * 6, (1, 16)),  # small files
        ("auto", 16, [MPX2] * 2, (1, 16)),  # a small batch of large files
        ("auto", 2, [MPX4] * 200, (2, 1)),  # many large files: one thread per process
        ("auto", 16, [MPX4] * 64, (16, 1)),
        ("auto", 2, [], (1, 2)),
        (1, 16, [MPX4] * 64, (1, 16)),  # --jobs 1: this process, every core
        (2, 2, [MPX2] * 6, (2, 1)),  # --jobs N: cores // N threads each
        (3, 16, [MPX2] * 6, (3, 5)),
        (16, 2, [MPX2] * 6, (6, 1)),  # no more processes than files, at least one thread
        (4, 2, [MPX2], (1, 2)),  # one file runs here, with every core
    ],
)
def test_job_plan(jobs, cores, pixels, want):
    from bumpkit.commands._bake_batch import plan_jobs

    plan = plan_jobs(jobs, cores=cores, pixels=pixels)
    assert (plan.processes, plan.threads) == want
    assert (plan.estimate_s is not None) == (jobs == "auto")


@settings(max_examples=200, deadline=None)
@given(cores=st.integers(1, 64), pixels=st.lists(st.integers(0, 1 << 26), max_size=40))
def test_auto_never_oversubscribes_and_beats_one_process(cores, pixels):
    from bumpkit.commands._bake_batch import COST_MODEL, plan_jobs

    plan = plan_jobs("auto", cores=cores, pixels=pixels)
    assert 1 <= plan.processes <= max(1, len(pixels)) and plan.processes * plan.threads <= cores
    assert plan.estimate_s <= COST_MODEL.batch_cost(pixels, 1, cores)


def test_cost_model_values():
    from bumpkit.commands._bake_batch import CostModel

    model = CostModel(start_s=1.0, file_s=0.5, serial_s_per_mpx=1.0, parallel_s_per_mpx=2.0)
    assert model.file_cost(2_000_000, 4) == 0.5 + 2 * (1 + 2 / 4)
    # largest first to the least loaded: 3 | 2 + 1 -> 3 Mpx of work each (+ file_s each)
    assert model.batch_cost([1_000_000, 3_000_000, 2_000_000], 2, 1) == pytest.approx(1.0 + max(0.5 + 9, 1.0 + 9))


@pytest.mark.parametrize("text, message", [("0", "'0' must be 'auto' or at least 1"), ("two", "neither 'auto' nor")])
def test_jobs_option_values(tmp_path, capsys, height_png, text, message):
    from bumpkit.commands._bake_batch import parse_jobs

    assert parse_jobs("auto") == parse_jobs("AUTO") == "auto" and parse_jobs("3") == 3
    with pytest.raises(SystemExit) as exit_info:
        run(capsys, "bake", "normal", height_png[0], "-o", tmp_path / "n.png", "--jobs", text)
    assert exit_info.value.code == 2 and message in capsys.readouterr().err
    assert not (tmp_path / "n.png").exists()


def test_pixels_of_reads_headers(tmp_path):
    from bumpkit.commands._bake_batch import pixels_of

    write_png(tmp_path / "a.png", np.zeros((30, 70), np.uint8))
    np.save(tmp_path / "b.npy", np.zeros((12, 5, 3), np.float32))
    (tmp_path / "c.exr").write_bytes(b"x" * 400)  # not read here: estimated from its size
    assert [pixels_of(tmp_path / n) for n in ("a.png", "b.npy", "c.exr")] == [2100, 60, 100]
    assert pixels_of(None) == 0 and pixels_of(tmp_path / "missing.png") == 0


def report_threads(task):
    """A bake task's stand-in, run in a worker: the thread caps it finds."""
    from bumpkit.commands._bake_batch import Outcome, thread_counts

    counts = thread_counts()
    return Outcome(task, notes=(f"{counts['numba']} {counts['png']} {counts['encode']}",))


@pytest.mark.parametrize("jobs, cores", [(2, 2), (2, 4), (3, 7)])
def test_workers_get_the_plans_threads(monkeypatch, tmp_path, jobs, cores):
    from bumpkit.commands import _bake_batch
    from bumpkit.commands._bake_batch import Task, run_tasks

    monkeypatch.setattr(_bake_batch, "_cores", lambda: cores)
    tasks = [Task("probe", tmp_path / f"{i}.png", ()) for i in range(jobs)]
    outcomes = run_tasks(tasks, report_threads, jobs=jobs, label="probe")
    want = max(1, cores // jobs)
    numba_max = __import__("numba").config.NUMBA_NUM_THREADS
    assert [o.notes for o in outcomes] == [(f"{min(want, numba_max)} {want} {want}",)] * jobs


def test_a_bad_file_in_a_batch_fails_alone(tmp_path, capsys, height_png):
    src, _ = height_png
    bad = tmp_path / "bad.png"
    bad.write_bytes(src.read_bytes()[:60])
    out = tmp_path / "out"
    code, stdout, err = run(capsys, "bake", "normal", src, bad, "-o", out)
    assert code == 1
    assert "1 file(s) written" in stdout and "1 failed" in stdout
    assert err.startswith(f"bumpkit: {bad}: ") and err.count("\n") == 1
    assert sorted(p.name for p in out.iterdir()) == ["rock_normal.png"]  # no partial or temporary file


# --- refusals and bad input ------------------------------------------------------------------


def png_header_only(path, width, height):
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    chunk = struct.pack(">I", len(ihdr)) + b"IHDR" + ihdr + struct.pack(">I", zlib.crc32(b"IHDR" + ihdr))
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk)


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda p: p.write_text("hello"), "not a supported image file"),
        (lambda p: p.write_bytes(b""), "empty file"),
        (lambda p: png_header_only(p, 0, 5), "zero-size image"),
        (lambda p: png_header_only(p, 40000, 40000), "exceeds the limit"),
        (lambda p: Image.fromarray(np.zeros((6, 6, 3), np.uint8)).save(p), "no alpha channel to keep"),
    ],
)
def test_bad_inputs_give_one_line_and_no_file(tmp_path, capsys, make, message):
    src = tmp_path / "in.png"
    make(src)
    out = tmp_path / "out.png"
    code, _, err = run(capsys, "bake", "normal", src, "-o", out, "--alpha", "keep" if "alpha" in message else "height")
    assert code == 1
    assert message in err and err.count("\n") == 1 and err.startswith(f"bumpkit: {src}")
    assert not out.exists() and [p.name for p in tmp_path.iterdir()] == ["in.png"]


@pytest.mark.parametrize("kind", ["normal", "blinn"])
def test_a_one_texel_height_map_bakes_flat_as_render_takes_it(tmp_path, capsys, kind):
    """bake and ``render --height`` take the same minimum, 1x1: a single texel has no
    slope, so the normal is (0, 0, 1) (PNG 128, 128, 255) and Blinn's offsets are 0."""
    src = tmp_path / "one.png"
    Image.fromarray(np.full((1, 1), 77, np.uint8)).save(src)
    out = tmp_path / f"{kind}.png"
    code, _, err = run(capsys, "bake", kind, src, "-o", out)
    assert code == 0, err
    pixels = load_image(out).pixels
    assert pixels.shape[:2] == (1, 1)
    assert list(pixels[0, 0, :3]) == ([128, 128, 255] if kind == "normal" else [128, 128, 0])  # blinn: b unused


def test_an_empty_folder_says_it_has_no_images(tmp_path, capsys):
    """Named and with the suffixes looked for, whatever -o is (a file name used to get
    "several inputs need an output folder")."""
    empty = tmp_path / "maps"
    empty.mkdir()
    (empty / "notes.txt").write_text("not an image")
    for command, out in (("normal", "n.png"), ("normal", "out"), ("blinn", "b.png"), ("height", "h.png"), ("mips", "m")):
        code, _, err = run(capsys, "bake", command, empty, "-o", tmp_path / out)
        assert code == 1 and err.count("\n") == 1, err
        assert err.startswith(f"bumpkit: {empty}: folder holds no image files (.png, .tga, .jpg"), err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["maps"]


def test_a_pipe_is_named_as_a_pipe(tmp_path, capsys):
    """``bake normal <(cat h.png)`` reads a pipe: said so (it is not a corrupt PNG), and a
    named pipe with no writer is refused without waiting for one."""
    import os

    fifo = tmp_path / "h.png"
    os.mkfifo(fifo)
    code, _, err = run(capsys, "bake", "normal", fifo, "-o", tmp_path / "n.png")
    assert code == 1 and err.count("\n") == 1
    assert f"{fifo}: is a pipe, not a file" in err and "save it to a file first" in err
    assert not (tmp_path / "n.png").exists()


def test_truncated_exr_and_npy(tmp_path, capsys, height_png):
    src, _ = height_png
    exr = tmp_path / "n.exr"
    assert run(capsys, "bake", "normal", src, "-o", exr)[0] == 0
    cut = tmp_path / "cut.exr"
    cut.write_bytes(exr.read_bytes()[: exr.stat().st_size // 2])
    code, _, err = run(capsys, "bake", "height", cut, "-o", tmp_path / "h.png")
    assert code == 1 and "truncated or corrupt OpenEXR file" in err and err.count("\n") == 1
    npy = tmp_path / "n.npy"
    np.save(npy, np.zeros((8, 8, 3), np.float32))
    cut = tmp_path / "cut.npy"
    cut.write_bytes(npy.read_bytes()[:200])
    code, _, err = run(capsys, "bake", "height", cut, "-o", tmp_path / "h2.png")
    assert code == 1 and "truncated or corrupt .npy file" in err


def test_output_equal_to_input_is_refused(tmp_path, capsys, height_png):
    src, _ = height_png
    before = src.read_bytes()
    code, _, err = run(capsys, "bake", "normal", src, "-o", src, "--force")
    assert code == 1 and "refusing to overwrite an input file" in err
    assert src.read_bytes() == before


def test_not_a_normal_map_warns_and_continues(tmp_path, capsys):
    photo = tmp_path / "photo.png"
    write_png(photo, np.random.default_rng(1).integers(0, 256, (16, 16, 3), dtype=np.uint8))
    code, stdout, err = run(capsys, "bake", "height", photo, "-o", tmp_path / "h.png")
    assert code == 0 and "1 file(s) written" in stdout
    assert err.startswith(f"bumpkit: warning: {photo}: ") and "does not look like a normal map" in err
    code, _, err = run(capsys, "bake", "mips", photo, "-o", tmp_path / "m")
    assert code == 0 and "does not look like a normal map" in err
    grey = tmp_path / "grey.png"
    write_png(grey, np.zeros((4, 4), np.uint8))
    code, _, err = run(capsys, "bake", "height", grey, "-o", tmp_path / "g.png")
    assert code == 1 and "a normal map needs 3 or 4 channels (RGB or RGBA), not 1 (L)" in err


@pytest.mark.parametrize(
    "args, message",
    [
        (("normal", "{src}", "-o", "{tmp}/o.png", "--half"), "--half applies"),
        (("normal", "{src}", "-o", "{tmp}/o.exr", "--bits", "16"), "--bits applies"),
        (("normal", "{src}", "-o", "{tmp}/o.npy", "--compression", "small"), "--compression applies to PNG output"),
        (("cubemap", "--size", "4", "-o", "{tmp}/c", "--format", "exr", "--compression", "fast"),
         "--compression applies to PNG output"),
        (("normal", "{src}", "-o", "{tmp}/o.png", "--format", "exr"), "contradicts"),
        (("normal", "{src}", "{src}", "-o", "{tmp}/o.png"), "need an output folder"),
        (("height", "{src}", "-o", "{tmp}/o.png", "--no-rescale"), "PNG cannot hold"),
        (("mips", "{src}", "-o", "{tmp}/m", "--shininess", "8"), "needs --toksvig"),
        (("blinn", "{src}", "-o", "{tmp}/o.exr", "--offset-range", "2"), "PNG output only"),
        (("normal", "{src}", "-o", "{tmp}/missing/deeper/"), "does not exist"),
    ],
)
def test_bad_option_combinations(tmp_path, capsys, height_png, args, message):
    src, _ = height_png
    filled = [a.format(src=src, tmp=tmp_path) for a in args]
    code, _, err = run(capsys, "bake", *filled)
    assert code == 1 and message in err and err.count("\n") == 1


def test_cubemap_refuses_to_overwrite(tmp_path, capsys):
    out = tmp_path / "cube"
    assert run(capsys, "bake", "cubemap", "--size", "4", "-o", out)[0] == 0
    code, _, err = run(capsys, "bake", "cubemap", "--size", "4", "-o", out)
    assert code == 1 and "pass --force" in err
    assert run(capsys, "bake", "cubemap", "--size", "4", "-o", out, "--force")[0] == 0


def test_remaining_options_change_the_files(tmp_path, capsys, height_png):
    src, _ = height_png
    normals = tmp_path / "n.exr"
    assert run(capsys, "bake", "normal", src, "-o", normals, "--method", "sobel")[0] == 0

    def mips(folder, *options):
        assert run(capsys, "bake", "mips", normals, "-o", tmp_path / folder, "--format", "npy", *options)[0] == 0
        return [np.load(p) for p in sorted((tmp_path / folder).iterdir())]

    full = mips("full", "--toksvig")
    assert len(mips("three", "--levels", "3")) == 3 and len(full) == 7
    with_factor = mips("factor", "--toksvig", "--shininess", "40")
    length, factor = full[3][..., 3], with_factor[3][..., 3]
    np.testing.assert_allclose(factor, length / (length + 40 * (1 - length)), rtol=1e-5)
    plain = mips("plain")  # no --toksvig: the normal map's height alpha is averaged along
    assert plain[3].shape[2] == 4 and not np.allclose(plain[3][..., 3], length, atol=1e-3)
    half = mips("half", "--toksvig", "--half")
    assert half[0].dtype == np.float16

    assert run(capsys, "bake", "cubemap", "--size", "4", "-o", tmp_path / "c16", "--bits", "16")[0] == 0
    assert pixels(tmp_path / "c16" / "posx.png").dtype == np.uint16
    assert run(capsys, "bake", "cubemap", "--size", "4", "-o", tmp_path / "cf", "--format", "exr", "--half")[0] == 0
    assert exr_channels(tmp_path / "cf" / "posz.exr")["B"].dtype == np.float16

    heights = {}
    for name, options in (("plain", ()), ("sobel", ("--method", "sobel")), ("down", ("--y", "down")),
                          ("inv", ("--invert-height",)), ("strong", ("--strength", "5"))):
        out = tmp_path / f"h_{name}.npy"
        assert run(capsys, "bake", "height", normals, "-o", out, "--no-rescale", *options)[0] == 0
        heights[name] = np.load(out)
    for name, values in heights.items():
        assert name == "plain" or not np.allclose(values, heights["plain"], atol=1e-4), name
