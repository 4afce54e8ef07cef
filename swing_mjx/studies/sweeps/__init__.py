"""Sweeps: any config keys, as a grid or as points, each group of traced points in one compiled
search (points.py, search.py), written as one tidy table with figures (table.py) by `study.py`."""
