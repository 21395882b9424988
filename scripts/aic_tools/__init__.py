"""Sweeps of aic-sim and figures of its traces (used by the aic-sweep and aic-plot scripts)."""
