"""Python values to what the native module takes: override lists, scenario text, parameter
texts, paths, counts."""
import json
import math
import numbers
import os


def plain(value, where):
    """`value` as plain JSON-able Python: numpy scalars and arrays become numbers and lists,
    tuples lists, complex numbers [re, im] pairs (how a scenario writes a complex pole)."""
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        value = value.tolist()  # numpy arrays and scalars
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        return float(value)
    if isinstance(value, numbers.Complex):
        return [float(value.real), float(value.imag)]
    if isinstance(value, dict):
        return {str(key): plain(item, f"{where}.{key}") for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(item, where) for item in value]
    raise TypeError(f"{where}: {type(value).__name__} {value!r}: expected a str, number, bool, or a list or dict of them")


def scenario_text(spec):
    """A dict scenario as indented JSON (JSON is YAML; indented, so an error's line names one key).
    NaN and infinity are written as YAML reads them (.nan, .inf), for the reader to refuse by key."""
    return json.dumps(plain(spec, "scenario"), indent=2, allow_nan=True) \
        .replace("NaN", ".nan").replace("-Infinity", "-.inf").replace("Infinity", ".inf")


def assignment_text(value, key):
    """A Python value as the text of a `--set key.path=value` (the text is read as YAML).

    A str is passed as written, exactly as on the command line (so it is YAML: "x: y" is a map;
    quote it, "'x: y'", to mean the string); everything else is written as JSON, which is YAML:
    True -> true, 1e-3 -> 0.001, [-0.5, -1] -> [-0.5, -1], numpy arrays as lists, complex poles
    as [re, im]. A Replace(dict) replaces the whole subtree at `key`, as on the command line.
    """
    if isinstance(value, Replace):
        value = value.value
    if isinstance(value, str):
        return value
    value = plain(value, key)
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)  # not a number the scenario accepts: it says so, naming the key
    return json.dumps(value)


class Replace:
    """pdeode.replace(value): in overrides, `value` (a dict) replaces the subtree at its key whole,
    as `--set key={...}` does, instead of being merged into it key by key."""

    def __init__(self, value):
        self.value = value

    def __repr__(self):
        return f"pdeode.replace({self.value!r})"


def leaf_overrides(overrides, prefix=""):
    """{"pde": {"resolution": 400}} -> [("pde.resolution", 400)]: nested dicts merge key by key;
    a dotted key is a path already; pdeode.replace(...) and non-dict values are leaves."""
    leaves = []
    for key, value in overrides.items():
        if not isinstance(key, str):
            raise TypeError(f"override key {key!r}: expected a string (a key or a dotted key.path)")
        path = prefix + key
        if isinstance(value, dict) and value:
            leaves += leaf_overrides(value, path + ".")
        else:
            leaves.append((path, value))
    return leaves


def override_list(overrides):
    """{key.path: value}, nested {key: {path: value}}, or an iterable of "key.path=value" strings
    -> ["key.path=value", ...]."""
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{key}={assignment_text(value, key)}" for key, value in leaf_overrides(overrides)]
    if isinstance(overrides, str):
        return [overrides]
    result = []
    for item in overrides:
        if not isinstance(item, str):
            raise TypeError(f"override {item!r}: expected a 'key.path=value' string (or pass a dict)")
        result.append(item)
    return result


def parameter_texts(parameters):
    """Plugin parameters {name: value} as the texts a scenario would have."""
    texts = {}
    for name, value in (parameters or {}).items():
        value = plain(value, f"parameters.{name}")
        if isinstance(value, bool):
            texts[str(name)] = "true" if value else "false"
        else:
            texts[str(name)] = str(value)
    return texts


def is_path(value):
    return isinstance(value, (str, bytes, os.PathLike))


def path_text(value, what):
    """A path argument (str, bytes or os.PathLike) as str; anything else is a TypeError."""
    if not is_path(value):
        raise TypeError(f"{what}: expected a path (str, bytes or os.PathLike), not {type(value).__name__}")
    return os.fsdecode(value)


def whole_number(value, what, low, high):
    """An integer argument in [low, high] (an integral float such as 200.0 is accepted)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value) \
            or int(value) != value or not low <= int(value) <= high:
        return None
    return int(value)
