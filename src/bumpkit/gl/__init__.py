"""OpenGL plumbing: headless contexts, shader assembly, program cache, textures."""

from bumpkit.gl.context import GLInfo, check_gl_error, create_headless_context, query_info

__all__ = ["GLInfo", "check_gl_error", "create_headless_context", "query_info"]
