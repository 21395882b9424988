#!/usr/bin/python3
"""A gain study in Python (docs/python.md): the paper's Test 1 run in this process for four
kinematic adaptation gains Γk, the estimate error ‖θ̂k − θk‖ of each drawn against time, the
final RMS impedance errors printed. The figure is docs/figures/python_gain_study.png.

    PYTHONPATH=build/python /usr/bin/python3 docs/examples/gain_study.py [--duration S] [--output F]
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

import aic  # noqa: E402

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TEST1 = os.path.join(SOURCE, "configs", "paper", "test1_unconstrained.yaml")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--duration", type=float, default=20.0, help="simulated time (s)")
    parser.add_argument("--output", default="gain_study.png", help="the figure to write")
    args = parser.parse_args()

    # -- the study ---------------------------------------------------------------------------
    fig, ax = plt.subplots(figsize=(6, 3.5))
    for gain in [0.3, 1.2, 4.8, 19.2]:  # the paper's Γk = 1.2, a quarter of it, 4× and 16×
        result = aic.run(aic.load(TEST1, {"controller.adaptation.kinematic_gain": [gain, gain],
                                          "simulation.duration": args.duration}))
        theta_k = yaml.safe_load(result.scenario.to_yaml())["arm"]["kinematic_parameters"]
        error = np.linalg.norm(result.traces["/estimate/kinematic"] - theta_k, axis=1)
        ax.semilogy(result.traces["/time"], error, label=rf"$\Gamma_k$ = {gain:g}")
        print(f"Γk = {gain:5g}: {result.status}, RMS impedance error over the last quarter "
              f"{1e3 * result.summary['rms_impedance_error_last_quarter']:.3f} mm")
    ax.set(xlabel="t (s)", ylabel=r"$\|\hat\theta_k - \theta_k\|$ (m)",
           title="Test 1: the kinematic estimate's error for four gains")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.output, dpi=100)
    # ------------------------------------------------------------------------------------------
    print(f"figure: {args.output}")


if __name__ == "__main__":
    main()
