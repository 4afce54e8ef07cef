"""swing_mjx: the 3D golf downswing of MacKenzie & Sprigings (2009) as a batched MJX optimiser.

Importing the package loads nothing heavy: JAX and MuJoCo load with the first module that needs
them, MJX through `swing_mjx.physics.mjx_import` (which keeps MJX's optional-backend notices off stdout).
"""
