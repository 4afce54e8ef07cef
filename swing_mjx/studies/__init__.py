"""Studies over many swings: sweeps of config keys, and the benchmarks."""
