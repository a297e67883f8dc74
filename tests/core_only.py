"""A Python program that runs the CLI as a core install would: the extras' packages
(numba, the viewer, video, matplotlib) cannot be imported. Run as ``python -c CORE_ONLY ARGS``."""

CORE_ONLY = """
import sys
class Blocker:
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in ('numba', 'imgui_bundle', 'glfw', 'imageio_ffmpeg', 'imageio', 'matplotlib'):
            raise ModuleNotFoundError(name)
sys.meta_path.insert(0, Blocker())
from bumpkit.cli import main
sys.exit(main(sys.argv[1:]))
"""
