"""The names of the built-in materials and stages (:mod:`bumpkit.scenes.library` makes
them), importable without numpy: the CLI's parser lists them in its help."""

MATERIAL_NAMES = ("planet", "bricks", "planet-specular", "planet-decal", "planet-glass", "planet-noise", "gloss-tiles",
                  "lattice", "flames", "white", "backdrop", "cobblestones")
STAGE_NAMES = ("sphere", "sphere-low", "sphere-pole", "sphere-backdrop", "plane", "plane-backdrop", "plane-grazing",
               "relief-crossing", "sphere-dense", "wall")
