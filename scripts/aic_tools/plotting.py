"""Matplotlib with the Agg backend (no display needed), and saving figures atomically."""

import matplotlib

from . import files

matplotlib.use("Agg")

from matplotlib import pyplot  # noqa: E402

__all__ = ["pyplot", "save"]


def save(figure, path, dpi=120):
    """Saves a figure as PNG through the temporary-file protocol (files.atomic_write), then
    closes it."""
    try:
        figure.tight_layout()
        files.atomic_write(path, lambda stream: figure.savefig(stream, format="png", dpi=dpi),
                           durable=False, mode="wb")
    finally:
        pyplot.close(figure)
