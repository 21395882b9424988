"""Shared helpers of the script tests: where things are, and running the scripts.

Environment (set by CMakeLists.txt): AIC_SOURCE_DIR (the source tree), AIC_SIM (the aic-sim
binary; tests that run it fail without it), AIC_TEST_SCRATCH (a folder for outputs).
"""

import glob
import os
import shutil
import subprocess
import sys
import tempfile

SOURCE_DIR = os.environ.get("AIC_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(
                                os.path.abspath(__file__)))))
SCRIPTS_DIR = os.path.join(SOURCE_DIR, "scripts")
AIC_SWEEP = os.path.join(SCRIPTS_DIR, "aic-sweep")
AIC_PLOT = os.path.join(SCRIPTS_DIR, "aic-plot")
TEST1 = os.path.join(SOURCE_DIR, "configs", "paper", "test1_unconstrained.yaml")
TEST2 = os.path.join(SOURCE_DIR, "configs", "paper", "test2_ring_contact.yaml")

sys.path.insert(0, SCRIPTS_DIR)


def aic_sim():
    path = os.environ.get("AIC_SIM")
    if not path or not os.access(path, os.X_OK):
        raise RuntimeError("AIC_SIM must name the aic-sim binary (CTest sets it)")
    return path


def scratch(name):
    """A fresh folder for one test's outputs, kept for inspection until the same test runs
    again (then the folders of its earlier runs are removed)."""
    base = os.environ.get("AIC_TEST_SCRATCH") or tempfile.gettempdir()
    os.makedirs(base, exist_ok=True)
    if os.environ.get("AIC_TEST_SCRATCH"):
        for old in glob.glob(os.path.join(glob.escape(base), f"{name}-*")):
            if old not in _CREATED:
                shutil.rmtree(old, ignore_errors=True)
    folder = tempfile.mkdtemp(prefix=name + "-", dir=base)
    _CREATED.add(folder)
    return folder


_CREATED = set()


def decoy_python_path(folder):
    """PATH with a `python3` first that fails: the scripts must not depend on it."""
    bin_dir = os.path.join(folder, "decoy-bin")
    os.makedirs(bin_dir, exist_ok=True)
    decoy = os.path.join(bin_dir, "python3")
    with open(decoy, "w") as stream:
        stream.write("#!/bin/sh\necho 'decoy python3 on PATH was used' >&2\nexit 97\n")
    os.chmod(decoy, 0o755)
    return bin_dir + os.pathsep + os.environ.get("PATH", "")


def run(command, env=None, timeout=300, **kwargs):
    """Runs a script (directly, through its shebang); returns CompletedProcess with text."""
    full_env = dict(os.environ)
    full_env.update(env or {})
    return subprocess.run(command, env=full_env, capture_output=True, text=True,
                          timeout=timeout, stdin=subprocess.DEVNULL, **kwargs)


def read_table(path):
    import csv
    with open(path, newline="") as stream:
        rows = list(csv.DictReader(stream))
    with open(path, newline="") as stream:
        header = next(csv.reader(stream))
    return header, rows


def write(path, text):
    with open(path, "w") as stream:
        stream.write(text)
    return path


def read_text(path):
    with open(path) as stream:
        return stream.read()
