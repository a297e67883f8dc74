"""The renderer's GPU memory is bounded and can be given back: texture, program and mesh
budgets (least recently used out first), forget(), map sets and meshes held weakly, and
release() freeing every GL object and the context it made."""

from __future__ import annotations

import gc
import os
import weakref

import moderngl
import numpy as np
import pytest

from bumpkit.errors import InputError
from bumpkit.gl.programs import ProgramCache
from bumpkit.gl.textures import color_texture, cube_texture, layered_texture, scalar_texture, texture_bytes
from bumpkit.mesh import ggsample09_sphere, plane
from bumpkit.render import Renderer, Scene, SurfaceMaps, ggsample09_scene
from bumpkit.render.resources import TEXTURE_BUDGET_VARIABLE, default_texture_budget
from bumpkit.render.uniforms import technique_uniforms
from bumpkit.render.scene import SceneObject
from bumpkit.techniques import get_technique

MIB = 2**20
SIZE = (48, 36)
SPHERE = ggsample09_sphere()  # one mesh kept for the whole module: only maps vary


def rss() -> float:
    """Resident set size of this process in bytes (/proc/self/statm, second field)."""
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def new_maps(size: int, seed: int) -> SurfaceMaps:
    rng = np.random.default_rng(seed)
    return SurfaceMaps(color=rng.random((size, size, 4), dtype=np.float32),
                       height=rng.random((size, size), dtype=np.float32), name=f"random-{seed}")


def scene_of(maps: SurfaceMaps, **fields) -> Scene:
    return Scene(mesh=SPHERE, maps=maps, **fields)


def normal_map_set_bytes(size: int) -> int:
    """What ``normal-map`` uploads of a size x size set: the colour and the normal map,
    RGBA8, no mipmaps."""
    return 2 * size * size * 4


def held_maps(renderer: Renderer) -> set[int]:
    return {key[0] for key in renderer.resources.textures.keys()}


# --- the accounting ----------------------------------------------------------------------
def test_texture_bytes_is_texels_times_texel_size_over_the_mip_chain(ctx):
    rgba = color_texture(ctx, np.zeros((128, 256, 4), np.float32))
    heights = scalar_texture(ctx, np.zeros((5, 12), np.float32), mipmaps=True)
    cube = cube_texture(ctx, np.zeros((6, 8, 8, 3), np.float32))
    layers = layered_texture(ctx, np.zeros((2, 4, 8, 4), np.float32), mipmaps=True)
    try:
        assert texture_bytes(rgba) == 256 * 128 * 4
        # 12x5, 6x2, 3x1, 1x1 (each side halved and floored, at least 1), R32F
        assert texture_bytes(heights) == (12 * 5 + 6 * 2 + 3 * 1 + 1 * 1) * 4
        assert texture_bytes(cube) == 6 * 8 * 8 * 3 * 4
        # a 2D array: each of its 2 layers 8x4, 4x2, 2x1, 1x1, RGBA16F
        assert texture_bytes(layers) == 2 * (8 * 4 + 4 * 2 + 2 * 1 + 1 * 1) * 4 * 2
    finally:
        for tex in (rgba, heights, cube, layers):
            tex.release()


def test_the_budget_comes_from_the_environment_in_mib(monkeypatch):
    monkeypatch.setenv(TEXTURE_BUDGET_VARIABLE, "12.5")
    assert default_texture_budget() == int(12.5 * MIB)
    monkeypatch.setenv(TEXTURE_BUDGET_VARIABLE, "lots")
    with pytest.raises(InputError, match=f"^{TEXTURE_BUDGET_VARIABLE}='lots': must be a number of MiB >= 0$"):
        default_texture_budget()
    monkeypatch.delenv(TEXTURE_BUDGET_VARIABLE)
    assert default_texture_budget() == 256 * MIB


# --- textures: budget, LRU order, rebuilding, forget --------------------------------------
def test_past_the_texture_budget_the_least_recently_drawn_sets_go_and_come_back_the_same(ctx):
    size = 256
    budget = 2 * MIB  # four 256x256 sets of normal-map (512 KiB each)
    sets = {name: new_maps(size, seed) for seed, name in enumerate("ABCDEF")}
    with Renderer(ctx, size=SIZE, texture_budget=budget) as renderer:
        first = {}
        for name in "ABCD":
            first[name] = renderer.render(scene_of(sets[name]), "normal-map")
        assert held_maps(renderer) == {id(sets[n]) for n in "ABCD"}
        assert renderer.usage()["texture_bytes"] == 4 * normal_map_set_bytes(size) == budget
        renderer.render(scene_of(sets["A"]), "normal-map")  # A is now the most recent: B the oldest
        for name, gone in (("E", "B"), ("F", "C")):
            renderer.render(scene_of(sets[name]), "normal-map")
            assert id(sets[gone]) not in held_maps(renderer)
            assert renderer.usage()["texture_bytes"] <= budget
        assert held_maps(renderer) == {id(sets[n]) for n in "ADEF"}
        again = renderer.render(scene_of(sets["B"]), "normal-map")  # rebuilt: D is the oldest now
        np.testing.assert_array_equal(again, first["B"])
        assert held_maps(renderer) == {id(sets[n]) for n in "AEFB"}


def test_forget_frees_exactly_that_set(ctx):
    sizes = {"A": 64, "B": 128, "C": 256}
    sets = {name: new_maps(size, seed) for seed, (name, size) in enumerate(sizes.items())}
    with Renderer(ctx, size=SIZE) as renderer:
        before = {}
        for name in sets:
            before[name] = renderer.render(scene_of(sets[name]), "normal-map")
        renderer.render(scene_of(sets["B"], nz=4.0), "normal-map")  # a second variant of B
        total = renderer.usage()["texture_bytes"]
        assert total == sum(normal_map_set_bytes(s) for s in sizes.values()) + normal_map_set_bytes(sizes["B"])

        renderer.forget(sets["B"])  # both of its variants
        assert renderer.usage()["texture_bytes"] == total - 2 * normal_map_set_bytes(sizes["B"])
        assert held_maps(renderer) == {id(sets["A"]), id(sets["C"])}

        scene_c = scene_of(sets["C"])
        renderer.forget(scene_c)  # a scene: its maps and its mesh
        assert renderer.usage()["texture_bytes"] == normal_map_set_bytes(sizes["A"])
        assert renderer.usage()["meshes"] == 0
        renderer.forget(sets["C"])  # nothing left of it: nothing happens
        renderer.forget(new_maps(8, 9))  # never drawn: nothing happens
        assert held_maps(renderer) == {id(sets["A"])}

        for name in sets:  # rebuilt as they were
            np.testing.assert_array_equal(renderer.render(scene_of(sets[name]), "normal-map"), before[name])


def test_dropped_maps_are_freed_and_not_kept_alive(ctx):
    with Renderer(ctx, size=SIZE) as renderer:
        maps = new_maps(64, 1)
        alive = weakref.ref(maps)
        renderer.render(scene_of(maps), "parallax")
        assert renderer.usage()["texture_sets"] == 1
        del maps
        gc.collect()
        assert alive() is None  # the renderer held it weakly
        assert renderer.usage()["texture_sets"] == 0  # the renderer's next call frees the dead set
        other = new_maps(32, 2)
        renderer.render(scene_of(other), "parallax")
        assert renderer.usage()["texture_bytes"] == 2 * 32 * 32 * 4 + sum((32 >> l) ** 2 for l in range(6)) * 4


def test_a_reused_id_never_gets_the_dead_sets_textures(ctx):
    """CPython hands a freed object's address to the next object of its size: a cache keyed
    by id must not give the new map set the old one's textures."""
    with Renderer(ctx, size=SIZE) as renderer, Renderer(ctx, size=SIZE) as fresh:
        for seed in range(50):
            old = new_maps(32, seed)
            renderer.render(scene_of(old), "normal-map")
            old_id = id(old)
            del old
            new = SurfaceMaps(color=np.zeros((32, 32, 4), np.float32) + np.float32(seed % 7 / 7),
                              height=np.zeros((32, 32), np.float32))
            if id(new) == old_id:
                break
        else:
            pytest.skip("no id was reused in 50 tries")
        np.testing.assert_array_equal(renderer.render(scene_of(new), "normal-map"),
                                      fresh.render(scene_of(new), "normal-map"))


@pytest.mark.parametrize("keep", [False, True], ids=["dropped", "kept"])
def test_a_loop_over_new_map_sets_stays_within_the_budget(ctx, keep):
    """A notebook or batch loop: a new map set each iteration, rendered, then dropped (or
    kept by the caller, so that only the budget bounds the renderer)."""
    size, budget = 256, 4 * MIB
    one_set = 2 * size * size * 4 + sum((size >> l) ** 2 for l in range(9)) * 4  # colour, normal, heights (mips)
    kept = []
    with Renderer(ctx, size=SIZE, texture_budget=budget) as renderer:
        for seed in range(3):  # warm-up: programs, imports, the allocator's pools
            renderer.render(scene_of(new_maps(size, 100 + seed)), "parallax")
        gc.collect()
        start = rss()
        for i in range(30):
            maps = new_maps(size, i + 1)
            renderer.render(scene_of(maps), "parallax")
            held = renderer.usage()
            assert held["texture_bytes"] <= budget
            if keep:
                kept.append(maps)
                assert held["texture_sets"] == min(i + 1, budget // one_set)  # as many as fit
            else:
                assert held["texture_sets"] == 1 and held["texture_bytes"] == one_set  # this one alone
            del maps
        gc.collect()
        growth = rss() - start
        if not keep:
            assert renderer.usage()["texture_sets"] == 0
            # a set is 1.25 MiB of maps, 0.83 MiB of textures (and was 1 MiB of a cached normal
            # map): all kept, 30 sets grew the process by 93 MiB; freed, the allocator's pools
            # settle at a few MiB
            assert growth < 12 * MIB, f"the process grew {growth / MIB:.1f} MiB"


# --- one frame keeps what it uses -------------------------------------------------------
def frame_scene(seed: int) -> Scene:
    """The sphere between an opaque backdrop and a half-transparent pane, each with maps of
    its own: three map sets, meshes and programs in one frame (the pane drawn last)."""
    def translate(z):
        m = np.identity(4)
        m[2, 3] = z
        return tuple(m.ravel())

    pane_maps = new_maps(32, seed + 1)
    pane_maps.color[..., 3] = 0.5
    extras = (SceneObject(mesh=plane((5.0, 5.0)), maps=new_maps(32, seed + 2), technique="phong", model=translate(-2.0)),
              SceneObject(mesh=plane((0.8, 0.8)), maps=pane_maps, technique="alpha-blend", model=translate(1.5)))
    return Scene(mesh=SPHERE, maps=new_maps(64, seed), extras=extras)


def test_budgets_of_zero_still_draw_every_frame_whole(ctx):
    """Nothing a frame has bound is released during it: with every budget 0 the frame is
    the one a renderer with room draws; afterwards only the last frame's resources stay."""
    scenes = [frame_scene(0), frame_scene(10)]
    with Renderer(ctx, size=SIZE) as roomy, \
            Renderer(ctx, size=SIZE, texture_budget=0, program_budget=0, mesh_budget=0) as tight:
        for scene in scenes + scenes:
            np.testing.assert_array_equal(tight.render(scene, "normal-map"), roomy.render(scene, "normal-map"))
            usage = tight.usage()
            assert usage["texture_sets"] == 3 and usage["meshes"] == 3 and usage["programs"] == 3


# --- programs and vertex arrays ----------------------------------------------------------
def test_the_program_cache_keeps_a_count_and_releases_the_least_recently_used(ctx):
    scene = scene_of(new_maps(8, 0))
    recipes = [get_technique(name).recipe(scene, {}) for name in ("phong", "normal-map", "parallax")]
    released = []
    cache = ProgramCache(ctx, budget=2)
    cache.on_release = released.append
    try:
        a, b = cache.get(recipes[0]), cache.get(recipes[1])
        assert cache.get(recipes[0]) is a  # a is the most recent: b goes next
        c = cache.get(recipes[2])
        assert released == [b] and isinstance(b.mglo, moderngl.InvalidObject)
        assert cache.recipes() == (recipes[0], recipes[2]) and c.glo > 0 and a.glo > 0
        with cache.holding():
            cache.get(recipes[1])
            assert len(cache) == 3 and len(released) == 1
        assert released[1] is a and len(cache) == 2
    finally:
        cache.release()


def test_past_the_program_budget_programs_and_their_vertex_arrays_go_and_come_back_the_same(ctx):
    techniques = ("phong", "normal-map", "parallax", "gouraud")
    scene = scene_of(new_maps(32, 3))
    with Renderer(ctx, size=SIZE, program_budget=2) as renderer:
        first = {name: renderer.render(scene, name) for name in techniques}
        usage = renderer.usage()
        assert usage["programs"] == 2 and usage["vertex_arrays"] == 2
        for name in techniques:
            np.testing.assert_array_equal(renderer.render(scene, name), first[name])


def test_meshes_are_held_weakly_and_within_their_budget(ctx):
    maps = new_maps(16, 4)
    meshes = [ggsample09_sphere() for _ in range(4)]  # equal, but four objects
    one = meshes[0].interleaved().nbytes + meshes[0].indices.astype(np.uint32).nbytes
    with Renderer(ctx, size=SIZE, mesh_budget=2 * one) as renderer:
        pictures = [renderer.render(Scene(mesh=mesh, maps=maps), "phong") for mesh in meshes]
        assert all(np.array_equal(p, pictures[0]) for p in pictures)
        assert renderer.usage()["meshes"] == 2 and renderer.usage()["mesh_bytes"] == 2 * one
        assert renderer.usage()["vertex_arrays"] == 2  # they went with their meshes
        del meshes, pictures
        gc.collect()
        renderer.render(scene_of(maps), "phong")
        assert renderer.usage()["meshes"] == 1  # the dead ones freed, SPHERE uploaded


def test_a_replaced_program_takes_its_vertex_arrays_with_it(ctx):
    """Hot reload and homework --watch: forget(program) drops its vertex arrays."""
    from bumpkit.homework.scene import render_frame

    scene = scene_of(new_maps(16, 5))
    vertex = "#version 410\nin vec4 pv;\nuniform mat4 mc;\nvoid main() { gl_Position = mc * pv; }\n"
    fragment = "#version 410\nout vec4 fc;\nvoid main() { fc = vec4(1.0, 0.0, 0.0, 1.0); }\n"
    with Renderer(ctx, size=SIZE) as renderer:
        for _ in range(5):
            program = ctx.program(vertex_shader=vertex, fragment_shader=fragment)
            frame = render_frame(renderer, program, scene, 0.0)
            assert renderer.usage()["vertex_arrays"] == 1
            renderer.forget(program)
            assert renderer.usage()["vertex_arrays"] == 0
            program.release()
        assert (frame[SIZE[1] // 2, SIZE[0] // 2, :3] == (255, 0, 0)).all()


# --- release, the context manager, several contexts --------------------------------------
def test_renderer_is_a_context_manager_that_releases_its_own_context():
    scene = scene_of(new_maps(16, 6))
    with pytest.raises(KeyError):
        with Renderer(size=SIZE) as renderer:
            picture = renderer.render(scene, "phong")
            raise KeyError("an error inside the block releases it too")
    assert picture[SIZE[1] // 2, SIZE[0] // 2, 3] == 255
    assert isinstance(renderer.ctx.mglo, moderngl.InvalidObject)
    with pytest.raises(RuntimeError, match="released"):
        renderer.render(scene, "phong")
    renderer.release()  # again: nothing happens


def test_a_context_passed_in_stays_the_callers(ctx):
    with Renderer(ctx, size=SIZE) as renderer:
        renderer.render(scene_of(new_maps(16, 7)), "phong")
    assert not isinstance(ctx.mglo, moderngl.InvalidObject)
    tex = ctx.texture((2, 2), 4)  # still usable
    tex.release()


def test_ten_released_renderers_leave_the_process_as_it_was():
    scene = scene_of(new_maps(64, 8))

    def one() -> None:
        with Renderer(size=SIZE) as renderer:
            for technique in ("ggsample09-bump", "phong"):  # (mipmaps and float targets: 0.1 s a context)
                renderer.render(scene, technique)

    one()  # warm-up: imports, shader sources, the driver's and the allocator's first use
    one()
    gc.collect()
    start = rss()
    for _ in range(10):
        one()
    gc.collect()
    growth = rss() - start
    assert growth < 5 * MIB, f"ten renderers left {growth / MIB:.1f} MiB behind"


def test_two_renderers_draw_each_into_its_own_context():
    """GL calls go to the current context: each renderer makes its own current, so one
    made later (whose context is then current) does not receive the other's calls."""
    scene_a, scene_b = scene_of(new_maps(32, 9)), scene_of(new_maps(32, 10))
    with Renderer(size=SIZE) as a:
        first = a.render(scene_a, "normal-map")
        with Renderer(size=SIZE) as b:
            other = b.render(scene_b, "normal-map")
            np.testing.assert_array_equal(a.render(scene_a, "normal-map"), first)
            np.testing.assert_array_equal(b.render(scene_b, "normal-map"), other)
        np.testing.assert_array_equal(a.render(scene_a, "normal-map"), first)  # after b's context is gone
    assert not np.array_equal(first, other)


def test_a_program_cache_compiles_into_its_own_context():
    scene = scene_of(new_maps(16, 11))
    with Renderer(size=SIZE) as a:
        first = a.render(scene, "phong")
        with Renderer(size=SIZE) as b:  # current now
            recipe = get_technique("gouraud").recipe(scene, {})
            program = a.programs.get(recipe)  # compiled while b's context was current
            a.draw(program, scene, 0.0, uniforms=technique_uniforms(get_technique("gouraud"), scene))
            drawn = a.read()
            b.render(scene, "phong")
        with Renderer(size=SIZE) as c:
            expected = c.render(scene, "gouraud")
    assert not np.array_equal(first, expected)
    np.testing.assert_array_equal(drawn, expected)
