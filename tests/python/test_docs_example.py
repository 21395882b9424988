"""The worked example of docs/python.md (docs/examples/gain_study.py) runs, prints one completed
run per gain with the RMS impedance error aic.run gives it, and draws its figure."""

import os
import re
import subprocess
import sys
import tempfile
import unittest

import aic

SOURCE = os.environ["AIC_SOURCE_DIR"]
SCRIPT = os.path.join(SOURCE, "docs", "examples", "gain_study.py")
TEST1 = os.path.join(SOURCE, "configs", "paper", "test1_unconstrained.yaml")


class GainStudyExample(unittest.TestCase):
    def test_prints_each_gain_and_writes_the_figure(self):
        base = os.environ.get("AIC_TEST_SCRATCH") or tempfile.gettempdir()
        os.makedirs(base, exist_ok=True)
        figure = os.path.join(tempfile.mkdtemp(prefix="gain-study-", dir=base), "study.png")
        done = subprocess.run([sys.executable, SCRIPT, "--duration", "1.0", "--output", figure],
                              capture_output=True, text=True, timeout=120)
        self.assertEqual(done.returncode, 0, done.stderr)
        rows = re.findall(r"Γk = +([0-9.]+): (\w+), RMS impedance error over the last quarter "
                          r"([0-9.]+) mm", done.stdout)
        self.assertEqual([(g, s) for g, s, _ in rows],
                         [("0.3", "completed"), ("1.2", "completed"), ("4.8", "completed"),
                          ("19.2", "completed")])
        # The paper's gain: the number printed is the run's.
        result = aic.run(aic.load(TEST1, {"simulation.duration": 1.0}))
        self.assertEqual(rows[1][2],
                         f"{1e3 * result.summary['rms_impedance_error_last_quarter']:.3f}")
        with open(figure, "rb") as stream:
            self.assertEqual(stream.read(8), b"\x89PNG\r\n\x1a\n")
        self.assertGreater(os.path.getsize(figure), 10000)


if __name__ == "__main__":
    unittest.main()
