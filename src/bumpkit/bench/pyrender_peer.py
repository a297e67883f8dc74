"""The peer of ``bumpkit bench --only model``: one model drawn by pyrender to a PNG, as a
pyrender user would write it (run by the peer's own python, not bumpkit's; see
:mod:`bumpkit.bench.model_peer`).

trimesh loads the file, :meth:`pyrender.Scene.from_trimesh_scene` makes its scene (glTF's
metallic-roughness materials and textures), a directional light shines along the view and
an :class:`~pyrender.OffscreenRenderer` on EGL draws it with the camera given on the
command line (the parent computes it with bumpkit's framing, so both see the same 3/4
view). pyrender has no image-based light: its ambient light stands in.

    python pyrender_peer.py MODEL OUT.png --size W H --eye=X,Y,Z --target=X,Y,Z --up=X,Y,Z
                            --yfov=RAD --znear=N --zfar=F

This file imports nothing from bumpkit: the peer's environment has pyrender's pins
(numpy < 2), not bumpkit's.
"""

import argparse
import os
import sys


def look_at(eye, target, up):
    """The 4 x 4 camera-to-world pose of a camera at ``eye`` looking at ``target`` (OpenGL:
    the camera looks down its -z)."""
    import numpy as np

    eye, target, up = (np.asarray(v, np.float64) for v in (eye, target, up))
    z = eye - target
    z /= np.linalg.norm(z)
    x = np.cross(up, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    pose = np.eye(4)
    pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = x, y, z, eye
    return pose


def _vector(text: str) -> tuple[float, float, float]:
    values = tuple(float(v) for v in text.split(","))
    if len(values) != 3:
        raise argparse.ArgumentTypeError(f"expected X,Y,Z, got {text!r}")
    return values


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="draw one model with pyrender (bumpkit bench's peer)")
    parser.add_argument("model")
    parser.add_argument("output")
    parser.add_argument("--size", type=int, nargs=2, metavar=("W", "H"), required=True)
    for name in ("eye", "target", "up"):  # X,Y,Z: a leading minus is no option
        parser.add_argument(f"--{name}", type=_vector, required=True, metavar="X,Y,Z")
    for name in ("yfov", "znear", "zfar"):
        parser.add_argument(f"--{name}", type=float, required=True)
    args = parser.parse_args(argv)
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

    import numpy as np
    import pyrender
    import trimesh
    from PIL import Image

    width, height = args.size
    scene = pyrender.Scene.from_trimesh_scene(trimesh.load(args.model), ambient_light=np.full(3, 0.3),
                                              bg_color=np.zeros(4))
    pose = look_at(args.eye, args.target, args.up)
    camera = pyrender.PerspectiveCamera(yfov=args.yfov, znear=args.znear, zfar=args.zfar,
                                        aspectRatio=width / height)
    scene.add(camera, pose=pose)
    scene.add(pyrender.DirectionalLight(color=np.ones(3), intensity=3.0), pose=pose)
    renderer = pyrender.OffscreenRenderer(width, height)
    try:
        color, _depth = renderer.render(scene, flags=pyrender.RenderFlags.RGBA)
    finally:
        renderer.delete()
    Image.fromarray(np.asarray(color, np.uint8)).save(args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
