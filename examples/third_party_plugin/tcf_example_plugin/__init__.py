"""Example third-party tcf plugin: ``sensor=ideal_depth``, a noise-free pinhole depth camera."""
