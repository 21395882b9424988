"""YAML reading and writing shared by the sweep and figure scripts.

PyYAML follows YAML 1.1, where `1e12` is a string and `yes` is a boolean; aic-sim's reader
(yaml-cpp) reads `1e12` as a number. The loader here reads numbers the YAML 1.2 way, rejects
duplicate keys, and remembers the line of every mapping key so that errors can say where.
"""

import difflib
import math
import re

import yaml


class LineDict(dict):
    """A mapping read from YAML; `lines[key]` is the 1-based line of each key."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.lines = {}
        self.line = None


class YamlError(Exception):
    pass


_FLOAT_RE = re.compile(
    r"""^(?:[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?(?:[eE][-+]?[0-9]+)?
        |[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
    re.X,
)


class StrictLoader(yaml.SafeLoader):
    """SafeLoader with YAML 1.2 numbers and booleans, no duplicate keys, key lines kept."""


# Replace the YAML 1.1 resolvers for bool, int and float with YAML 1.2 core-schema ones (an
# integer is a float without fraction or exponent; the constructor keeps it an int).
StrictLoader.yaml_implicit_resolvers = {
    first: [(tag, regexp) for tag, regexp in resolvers
            if tag not in ("tag:yaml.org,2002:bool", "tag:yaml.org,2002:float",
                           "tag:yaml.org,2002:int")]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
StrictLoader.add_implicit_resolver(
    "tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"),
    list("tTfF"))
StrictLoader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_RE,
                                   list("-+0123456789."))


def _construct_float(loader, node):
    text = loader.construct_scalar(node).replace("_", "")
    lowered = text.lower()
    if lowered in (".inf", "+.inf"):
        return math.inf
    if lowered == "-.inf":
        return -math.inf
    if lowered == ".nan":
        return math.nan
    if re.fullmatch(r"[-+]?[0-9]+", text):
        return int(text)
    return float(text)


def _construct_bool(loader, node):
    return loader.construct_scalar(node).lower() == "true"


def _construct_mapping(loader, node, deep=False):
    loader.flatten_mapping(node)
    result = LineDict()
    result.line = node.start_mark.line + 1
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        line = key_node.start_mark.line + 1
        if not isinstance(key, str):
            raise YamlError(f"line {line}: mapping key {key!r} is not a string")
        if key in result:
            raise YamlError(f"line {line}: duplicate key '{key}' (first at line "
                            f"{result.lines[key]})")
        result[key] = loader.construct_object(value_node, deep=True)
        result.lines[key] = line
    return result


StrictLoader.add_constructor("tag:yaml.org,2002:float", _construct_float)
StrictLoader.add_constructor("tag:yaml.org,2002:bool", _construct_bool)
StrictLoader.add_constructor("tag:yaml.org,2002:map", _construct_mapping)


def loads(text, source="<text>"):
    """Parses YAML text; errors name `source` and the line."""
    try:
        return yaml.load(text, Loader=StrictLoader)
    except YamlError as error:
        raise YamlError(f"{source}: {error}") from None
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = f":{mark.line + 1}:{mark.column + 1}" if mark is not None else ""
        problem = getattr(error, "problem", None) or str(error)
        raise YamlError(f"{source}{where}: invalid YAML: {problem}") from None


def load_file(path):
    try:
        with open(path, encoding="utf-8") as stream:
            text = stream.read()
    except OSError as error:
        raise YamlError(f"{path}: cannot read: {error.strerror}") from None
    return loads(text, source=str(path))


def _plain(value):
    """Converts numpy scalars and tuples to plain Python values."""
    if hasattr(value, "item") and not isinstance(value, (list, dict, str)):
        return value.item()
    return value


def flow(value):
    """Writes a value as one line of YAML flow text, as `aic-sim --set key=VALUE` reads it.

    Floats keep every digit (repr), so the value aic-sim reads is exactly the one swept.
    """
    value = _plain(value)
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return ".nan"
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)
    if isinstance(value, str):
        if value and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_./-]*", value) and \
                loads(value) == value:
            return value
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(flow(item) for item in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{flow(str(k))}: {flow(v)}" for k, v in value.items()) + "}"
    if value is None:
        return "null"
    raise TypeError(f"cannot write {value!r} as YAML")


def lookup(tree, dotted):
    """Returns the value at a dotted key of nested mappings; raises KeyError naming the part."""
    node = tree
    walked = []
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            where = ".".join(walked) if walked else "the top level"
            close = difflib.get_close_matches(part, list(node), n=1) \
                if isinstance(node, dict) else []
            hint = f" (did you mean '{close[0]}'?)" if close else ""
            raise KeyError(f"'{part}' is not a key of {where}{hint}")
        node = node[part]
        walked.append(part)
    return node
