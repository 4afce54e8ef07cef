"""The model and its simulation: the geometry, the club and shaft, the muscle law, the MJCF model, the batched MJX simulation and its C-engine peer."""
