"""A scenario given as a Python dict, written as the YAML text the loader reads.

The loader (docs/scenario-format.md) is the one judge of a scenario: a dict is turned
into YAML flow text here and read like a file, so a dict and a file with the same
content give the same scenario and the same messages. Only the types YAML has are
accepted; anything else raises InputError naming the field.
"""

import json
import math
import numbers

from ._errors import InputError

_SOURCE = "<dict>"


def _scalar(value, field):
    if value is None:
        return "null"
    if isinstance(value, bool) or type(value).__name__ == "bool_":
        return "true" if bool(value) else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        v = float(value)
        if math.isnan(v):
            return ".nan"
        if math.isinf(v):
            return ".inf" if v > 0 else "-.inf"
        return repr(v)
    if isinstance(value, str):
        # A JSON string is a YAML double-quoted scalar: escapes included.
        return json.dumps(value)
    raise InputError(_SOURCE, field, f"has a value of type {type(value).__name__}, "
                                     "which a scenario cannot hold (numbers, strings, bools, lists, dicts)")


def _emit(value, field, depth):
    if depth > 64:
        raise InputError(_SOURCE, field, "is nested more than 64 levels deep")
    if isinstance(value, dict):
        items = []
        for key, item in value.items():
            if not isinstance(key, str):
                raise InputError(_SOURCE, field, f"has a key of type {type(key).__name__}; keys must be strings")
            name = f"{field}.{key}" if field else key
            items.append(f"{_scalar(key, name)}: {_emit(item, name, depth + 1)}")
        return "{" + ", ".join(items) + "}"
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):
        value = value.tolist()  # numpy arrays and scalars
        if not isinstance(value, list):
            return _scalar(value, field)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_emit(v, f"{field}[{i}]", depth + 1) for i, v in enumerate(value)) + "]"
    return _scalar(value, field)


def scenario_yaml(scenario: dict) -> str:
    """The dict as YAML text for the loader."""
    if not isinstance(scenario, dict):
        raise InputError(_SOURCE, "", f"a scenario is a dict, got {type(scenario).__name__}")
    return _emit(scenario, "", 0) + "\n"


def emit_value(value, field: str) -> str:
    """One value as YAML flow text (an override's new value)."""
    return _emit(value, field, 0)
