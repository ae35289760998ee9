"""The benchmarks the command line runs: the optimisation ladder."""
