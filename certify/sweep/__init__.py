"""Parameter sweeps over k1, k2, Tc and rho_L: grid config, per-point evaluation, executors, heatmaps."""
