"""`jamlab fit`: calibration and mechanism identification with Optuna over jamlab sweeps (docs/fit.md)."""
