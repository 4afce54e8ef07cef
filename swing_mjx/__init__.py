"""swing_mjx: the 3D golf downswing of MacKenzie & Sprigings (2009) as a batched MJX optimiser.

`swing_mjx.optimise(cfg, run_dir)` runs the optimise pipeline from Python (pipeline.py). Importing
the package loads nothing heavy: JAX and MuJoCo load with the first module that needs
them, MJX through `swing_mjx.physics.mjx_import` (which keeps MJX's optional-backend notices off stdout).
"""


def __getattr__(name: str):
    """`swing_mjx.optimise` (pipeline.py), loaded on first use."""
    if name == "optimise":
        from .pipeline import optimise

        return optimise
    raise AttributeError(f"module 'swing_mjx' has no attribute '{name}'")
