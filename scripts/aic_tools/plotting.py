"""Matplotlib with the Agg backend (no display needed), and saving figures atomically into an
output folder made as needed."""

import os

import matplotlib

from . import files

matplotlib.use("Agg")

from matplotlib import pyplot  # noqa: E402

__all__ = ["OutputError", "make_folder", "pyplot", "save"]


class OutputError(Exception):
    """An output folder or figure file that cannot be made; the message names it and why."""


def make_folder(folder):
    """Creates the output folder `folder` and its parents if they do not exist ("" is the
    working folder)."""
    if not folder:
        return
    if os.path.exists(folder) and not os.path.isdir(folder):
        raise OutputError(f"{folder}: cannot create the output folder: a file of that name "
                          f"exists")
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as error:
        raise OutputError(f"{folder}: cannot create the output folder: "
                          f"{error.strerror or error}") from None


def save(figure, path, dpi=120):
    """Saves a figure as PNG through the temporary-file protocol (files.atomic_write) into its
    folder, made if missing (make_folder), then closes it."""
    try:
        make_folder(os.path.dirname(path))
        figure.tight_layout()
        files.atomic_write(path, lambda stream: figure.savefig(stream, format="png", dpi=dpi),
                           durable=False, mode="wb")
    except OSError as error:
        raise OutputError(f"{path}: cannot write the figure: {error.strerror or error}") \
            from None
    finally:
        pyplot.close(figure)
