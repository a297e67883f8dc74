"""The parts of the benchmark suite, by name (light to import: the CLI's parser lists them)."""

PARTS = ("render", "parallax", "bake", "tangents", "startup")
GPU_PARTS = ("render", "parallax")
