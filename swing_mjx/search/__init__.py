"""The search: the GA, CMA-ES and its restarts, the strategy registry, the engines, the gradient polish and the run loop with its checkpoints."""
