"""The modules of aic_tools import each other without a cycle, and only at the top of a module:
an import inside a function (a way to dodge a cycle) of another aic_tools module is an error."""

import ast
import os
import unittest

import common

PACKAGE = os.path.join(common.SCRIPTS_DIR, "aic_tools")


def module_imports(path):
    """(top-level aic_tools modules imported, those imported inside a function or class) of one
    source file."""
    with open(path, encoding="utf-8") as stream:
        tree = ast.parse(stream.read(), path)
    top, nested = set(), set()

    def names(node):
        if isinstance(node, ast.ImportFrom):
            if node.level == 1 and node.module:  # from .x import y
                return {node.module.split(".")[0]}
            if node.level == 1:  # from . import x, y
                return {alias.name for alias in node.names}
            if node.module and node.module.split(".")[0] == "aic_tools":
                rest = node.module.split(".")[1:]
                return {rest[0]} if rest else {alias.name for alias in node.names}
        if isinstance(node, ast.Import):
            return {alias.name.split(".")[1] for alias in node.names
                    if alias.name.startswith("aic_tools.")}
        return set()

    for node in tree.body:
        top |= names(node)
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            for inner in ast.walk(node):
                nested |= names(inner)
    return top, nested


def import_graph(package=PACKAGE):
    """{module: set of aic_tools modules it imports, anywhere in it}, and the nested imports."""
    graph, nested = {}, {}
    for entry in sorted(os.listdir(package)):
        if entry.endswith(".py") and entry != "__init__.py":
            top, inner = module_imports(os.path.join(package, entry))
            graph[entry[:-3]] = top | inner
            nested[entry[:-3]] = inner
    return graph, nested


def find_cycle(graph):
    """A list of modules that import each other in a circle, or None."""
    state = {}

    def visit(node, stack):
        state[node] = "open"
        stack.append(node)
        for target in sorted(graph.get(node, ())):
            if state.get(target) == "open":
                return stack[stack.index(target):] + [target]
            if target not in state:
                found = visit(target, stack)
                if found:
                    return found
        stack.pop()
        state[node] = "done"
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node, [])
            if found:
                return found
    return None


class ImportLayers(unittest.TestCase):
    def test_the_checker_finds_a_cycle_and_a_nested_import(self):
        self.assertEqual(find_cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}), ["a", "b", "c", "a"])
        self.assertIsNone(find_cycle({"a": {"b"}, "b": {"c"}, "c": set()}))
        self.assertEqual(find_cycle({"a": {"a"}}), ["a", "a"])
        folder = common.scratch("import-layers")
        with open(os.path.join(folder, "one.py"), "w", encoding="utf-8") as stream:
            stream.write("from . import two\nfrom .three import x\n"
                         "def f():\n    from aic_tools import four\n")
        self.assertEqual(module_imports(os.path.join(folder, "one.py")),
                         ({"two", "three"}, {"four"}))

    def test_every_module_imports_and_the_graph_has_no_cycle(self):
        graph, nested = import_graph()
        self.assertGreater(len(graph), 5)
        for module, targets in graph.items():
            for target in targets:
                self.assertTrue(os.path.isfile(os.path.join(PACKAGE, target + ".py")),
                                f"{module} imports {target}, which is no module of aic_tools")
        self.assertIsNone(find_cycle(graph), "aic_tools modules import each other in a circle")
        self.assertEqual({m: n for m, n in nested.items() if n}, {},
                         "an aic_tools module imported inside a function, not at the top")
        import importlib
        for module in graph:
            importlib.import_module(f"aic_tools.{module}")


if __name__ == "__main__":
    unittest.main()
