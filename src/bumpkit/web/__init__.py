"""bumpkit in the browser: the static site (``bumpkit web``), its ES 3.00 programs and scene data."""
