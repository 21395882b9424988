"""aic-sim --print-schema --format json: the JSON parses, has the agreed shape, and holds every
key of the Markdown reference (aic-sim --print-schema) with the same symbol and unit, and no
other; plot_sweep reads its labels from it."""

import json
import re
import subprocess
import unittest

from common import aic_sim


def run(*arguments):
    return subprocess.run([aic_sim(), *arguments], capture_output=True, text=True, timeout=30,
                          stdin=subprocess.DEVNULL)


def markdown_rows():
    """[(key, unit, symbol)] of every row of the Markdown reference, in order, repeats kept."""
    done = run("--print-schema")
    if done.returncode != 0:
        raise AssertionError(done.stderr)
    rows = []
    for line in done.stdout.splitlines():
        if not line.startswith("| `"):
            continue
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
        rows.append((re.fullmatch(r"`([^`]+)`", cells[0]).group(1), cells[3], cells[4]))
    return rows


class SchemaJson(unittest.TestCase):
    def setUp(self):
        done = run("--print-schema", "--format", "json")
        self.assertEqual(done.returncode, 0, done.stderr)
        self.schema = json.loads(done.stdout)
        self.rows = markdown_rows()

    def test_shape(self):
        self.assertEqual(list(self.schema), ["schema_version", "keys"])
        self.assertEqual(self.schema["schema_version"], 1)
        self.assertGreater(len(self.schema["keys"]), 50)
        for key, entry in self.schema["keys"].items():
            with self.subTest(key=key):
                fields = ["type", "symbol", "unit", "presence", "default", "doc"]
                if entry["type"] == "choice":
                    fields.append("choices")
                    self.assertTrue(entry["choices"])
                    self.assertTrue(all(isinstance(c, str) for c in entry["choices"]))
                self.assertEqual(list(entry), fields)
                self.assertIn(entry["presence"], ("required", "optional", "conditional"))
                self.assertTrue(entry["default"] is None or isinstance(entry["default"], str))
                if entry["presence"] == "optional":
                    self.assertIsInstance(entry["default"], str)
                self.assertTrue(entry["doc"])

    def test_every_markdown_key_with_its_symbol_and_unit_and_no_other(self):
        keys = self.schema["keys"]
        for key, unit, symbol in self.rows:
            with self.subTest(key=key):
                self.assertIn(key, keys)
                # A key of several alternatives (environment.stiffness of ring and wall) is one
                # JSON entry: every row of it must give the same symbol and unit.
                self.assertEqual((keys[key]["unit"], keys[key]["symbol"]), (unit, symbol))
        self.assertEqual(set(keys), {key for key, _, _ in self.rows})
        # Schema order: the order of declaration, a section's keys where the section is declared
        # (arm.physical's between arm.dynamic_parameters and arm.torque_limits).
        self.assertLess(list(keys).index("arm.model"), list(keys).index("arm.physical.gravity"))
        self.assertLess(list(keys).index("arm.physical.gravity"),
                        list(keys).index("arm.torque_limits"))

    def test_a_few_keys_as_declared(self):
        keys = self.schema["keys"]
        self.assertEqual(keys["controller.proportional_gain"]["symbol"], "K_P")
        self.assertEqual(keys["controller.proportional_gain"]["unit"], "N/m")
        self.assertEqual(keys["controller.proportional_gain"]["presence"], "required")
        self.assertIsNone(keys["controller.proportional_gain"]["default"])
        self.assertEqual(keys["controller.potential"]["choices"], ["pd", "tanh_pd"])
        self.assertEqual(keys["environment.type"]["choices"], ["free", "ring", "wall", "sphere", "plane"])
        self.assertEqual(keys["output.decimation"]["default"], "10")
        self.assertEqual(keys["arm.friction.viscous"]["presence"], "conditional")

    def test_plot_labels_read_the_json_by_key(self):
        from aic_tools import plot_sweep
        rows = plot_sweep._schema_rows(aic_sim())
        self.assertEqual(list(rows), list(self.schema["keys"]))
        expected = {}
        for key, unit, symbol in self.rows:
            expected.setdefault(key, (unit, symbol))
        self.assertEqual(rows, expected)

    def test_format_is_a_usage_error_without_print_schema_or_with_another_name(self):
        without = run("--format", "json")
        self.assertEqual(without.returncode, 2)
        self.assertIn("--format", without.stderr)
        self.assertEqual(without.stdout, "")
        other = run("--print-schema", "--format", "yaml")
        self.assertEqual(other.returncode, 2)
        self.assertIn("markdown or json", other.stderr)
        self.assertEqual(other.stdout, "")
        markdown = run("--print-schema", "--format", "markdown")
        self.assertEqual(markdown.returncode, 0)
        self.assertEqual(markdown.stdout, run("--print-schema").stdout)


if __name__ == "__main__":
    unittest.main()
