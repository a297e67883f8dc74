"""The interactive viewer: a GLFW window with a Dear ImGui panel over the one Renderer.

``bumpkit view`` opens it; ``bumpkit demo`` opens it when a display is there. Importing
this package is cheap (no OpenGL, GLFW or ImGui until a viewer starts).
"""

from bumpkit.viewer.launch import display_available, demo_opens_viewer, run_demo_viewer, run_viewer

__all__ = ["demo_opens_viewer", "display_available", "run_demo_viewer", "run_viewer"]
