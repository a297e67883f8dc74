"""bumpkit: real-time surface detail, from the lecture "Texture mapping (2)" onwards."""

__version__ = "0.1.0"
