"""Every sweep file in configs/sweeps/ parses, names existing scenario keys, and lists runs."""

import glob
import os
import re
import unittest

import common


class ShippedSweeps(unittest.TestCase):
    def test_each_sweep_file_dry_runs(self):
        files = sorted(glob.glob(os.path.join(common.SOURCE_DIR, "configs", "sweeps", "*.yaml")))
        self.assertTrue(files)
        for path in files:
            with self.subTest(sweep=os.path.basename(path)):
                done = common.run([common.AIC_SWEEP, "run", path, "-o",
                                   os.path.join(common.scratch("shipped"), "out"), "--dry-run"],
                                  env={"AIC_SIM": common.aic_sim()})
                self.assertEqual(done.returncode, 0, done.stderr)
                count = int(re.search(r"^(\d+) runs \(", done.stdout, re.M).group(1))
                self.assertGreater(count, 1)
                self.assertEqual(len(re.findall(r"^ +\d+  ", done.stdout, re.M)), count)


if __name__ == "__main__":
    unittest.main()
