"""Matplotlib with the Agg backend (no display needed), and saving figures atomically."""

import os

import matplotlib

matplotlib.use("Agg")

from matplotlib import pyplot  # noqa: E402

__all__ = ["pyplot", "save"]


def save(figure, path, dpi=120):
    """Saves a figure as PNG through a temporary file and a rename, then closes it."""
    tmp = f"{path}.tmp-{os.getpid()}"
    try:
        figure.tight_layout()
        figure.savefig(tmp, format="png", dpi=dpi)
        os.replace(tmp, path)
    finally:
        pyplot.close(figure)
        if os.path.exists(tmp):
            os.unlink(tmp)
