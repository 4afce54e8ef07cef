"""What a swing gives back: the report, the run page, the trajectory files and exports, the figures, the animation and the comparison of runs."""
