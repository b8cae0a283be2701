"""A small TOML writer for scenario dicts and override values (Python's tomllib only reads)."""

from __future__ import annotations

import math
import re
from typing import Any

_BARE = re.compile(r"^[A-Za-z0-9_-]+$")


def key(k: str) -> str:
    """A table key, quoted when it is not a bare key."""
    return k if _BARE.match(k) else '"' + k.replace("\\", "\\\\").replace('"', '\\"') + '"'


def value(v: Any) -> str:
    """One TOML value (inline form) of a Python value."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float) or (hasattr(v, "dtype") and getattr(v.dtype, "kind", "") == "f"):
        f = float(v)
        if math.isnan(f):
            return "nan"
        if math.isinf(f):
            return "inf" if f > 0 else "-inf"
        return repr(f)
    if hasattr(v, "dtype") and getattr(v.dtype, "kind", "") in "iu":
        return str(int(v))
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{key(str(k))} = {value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, (list, tuple)) or hasattr(v, "tolist"):
        items = v.tolist() if hasattr(v, "tolist") else v
        return "[" + ", ".join(value(x) for x in items) + "]"
    raise TypeError(f"cannot write {type(v).__name__} {v!r} as TOML")


def dumps(table: dict) -> str:
    """A whole document: scalars and inline values first, then sub-tables and arrays of tables."""
    lines: list[str] = []
    _table(table, [], lines)
    return "\n".join(lines) + "\n"


def _is_table_array(v: Any) -> bool:
    return isinstance(v, list) and len(v) > 0 and all(isinstance(x, dict) for x in v)


def _table(t: dict, path: list[str], lines: list[str]) -> None:
    for k, v in t.items():
        if not isinstance(v, dict) and not _is_table_array(v):
            lines.append(f"{key(str(k))} = {value(v)}")
    for k, v in t.items():
        if isinstance(v, dict):
            sub = path + [key(str(k))]
            lines.append("")
            lines.append("[" + ".".join(sub) + "]")
            _table(v, sub, lines)
        elif _is_table_array(v):
            sub = path + [key(str(k))]
            for item in v:
                lines.append("")
                lines.append("[[" + ".".join(sub) + "]]")
                _table(item, sub, lines)
