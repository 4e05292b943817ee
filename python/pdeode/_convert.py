"""Python values to what the native module takes: override lists, parameter texts, sparse matrices."""
import json
import math
import os


def assignment_text(value):
    """A Python value as the text of a `--set key.path=value` (the text is read as YAML).

    A str is passed as written, exactly as on the command line; everything else is written as
    JSON, which is YAML: True -> true, 1e-3 -> 0.001, [-0.5, -1] -> [-0.5, -1].
    """
    if isinstance(value, str):
        return value
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)  # not a number the scenario accepts: it says so, naming the key
    try:
        return json.dumps(value)
    except TypeError:
        # numpy scalars and arrays: as plain Python values
        if hasattr(value, "tolist"):
            return json.dumps(value.tolist())
        raise TypeError(f"override value {value!r}: expected a str, number, bool or a (nested) list of them")


def override_list(overrides):
    """{key.path: value} or an iterable of "key.path=value" strings -> ["key.path=value", ...]."""
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{key}={assignment_text(value)}" for key, value in overrides.items()]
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
        if isinstance(value, bool):
            texts[name] = "true" if value else "false"
        else:
            texts[name] = str(value)
    return texts


def is_path(value):
    return isinstance(value, (str, os.PathLike))
