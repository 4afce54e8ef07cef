"""The ball: its launch from the clubhead at impact (impact.py) and its flight to the ground
(flight.py), in JAX, so that a population's carries batch and differentiate with its swings."""
