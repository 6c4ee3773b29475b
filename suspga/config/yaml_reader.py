"""Safe YAML reading and typed access to its mappings, with one-line errors.

Every problem raises :class:`~suspga.errors.InputError` naming the file, the dotted
key and what is wrong.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Iterable
from typing import Any

import yaml

from suspga.errors import InputError

MAX_ALIASES = 100  # YAML aliases per file: no "billion laughs"


class _YamlRefused(yaml.YAMLError):
    """Well-formed YAML that suspga refuses (an expansion bomb, a duplicate key)."""

    def __init__(self, problem: str, mark: Any = None):
        super().__init__(problem)
        self.problem = problem
        self.problem_mark = mark


class _StrictLoader(yaml.SafeLoader):
    """The safe loader, refusing duplicate keys (PyYAML keeps the last one silently)."""

    def construct_mapping(self, node: Any, deep: bool = False) -> dict:
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if isinstance(key, str) and key in seen:
                raise _YamlRefused(f"duplicate key {key!r}", key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


# YAML 1.2's floats: PyYAML (YAML 1.1) reads 1e4 and 1.0e-6 as strings, wanting 1.0e+4
YAML12_FLOAT = re.compile(
    r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
    |[-+]?\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""",
    re.X,
)
_StrictLoader.add_implicit_resolver("tag:yaml.org,2002:float", YAML12_FLOAT, list("-+0123456789."))


def safe_load(text: str) -> Any:
    """Safe YAML with a cap on aliases and no duplicate keys; no tag can construct
    Python objects."""
    loader = _StrictLoader(text)
    aliases = 0
    compose = loader.compose_node

    def counting(parent: Any, index: Any) -> Any:
        nonlocal aliases
        if loader.check_event(yaml.AliasEvent):
            aliases += 1
            if aliases > MAX_ALIASES:
                raise _YamlRefused(f"more than {MAX_ALIASES} aliases (an expansion bomb?)")
        return compose(parent, index)

    loader.compose_node = counting
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """``did you mean 'ks'? `` for a near miss among ``choices``, else ``""``."""
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.75)
    return f"did you mean {close[0]!r}? " if close else ""


class Reader:
    """Typed access to one YAML mapping with file and dotted-key error messages."""

    def __init__(self, data: Any, file: str, key: str, allowed: set[str]):
        if not isinstance(data, dict):
            raise InputError(f"must be a mapping, got {describe(data)}", file=file, key=key or None)
        self.data, self.file, self.key = data, file, key
        for k in data:
            if not isinstance(k, str) or k not in allowed:
                raise InputError(
                    f"unknown key ({did_you_mean(str(k), allowed)}"
                    f"allowed: {', '.join(sorted(allowed))})",
                    file=file,
                    key=self.sub(str(k)),
                )

    def sub(self, key: str) -> str:
        return f"{self.key}.{key}" if self.key else key

    def error(self, key: str, problem: str) -> InputError:
        return InputError(problem, file=self.file, key=self.sub(key))

    def has(self, key: str) -> bool:
        return key in self.data

    def raw(self, key: str, default: Any = None) -> Any:
        return self.data.get(key, default)

    def number(
        self,
        key: str,
        default: float | None = None,
        *,
        positive: bool = False,
        minimum: float | None = None,
    ) -> float:
        if key not in self.data:
            if default is None:
                raise self.error(key, "missing")
            return default
        return number(self.data[key], self, key, positive=positive, minimum=minimum)

    def choice(
        self, key: str, options: tuple[str, ...] | list[str], default: str | None = None
    ) -> str:
        if key not in self.data:
            if default is None:
                raise self.error(key, "missing")
            return default
        value = self.data[key]
        if not isinstance(value, str) or value not in options:
            raise self.error(key, f"must be one of {', '.join(options)}, got {value!r}")
        return value

    def flag(self, key: str, default: bool) -> bool:
        if key not in self.data:
            return default
        value = self.data[key]
        if not isinstance(value, bool):
            raise self.error(key, f"must be true or false, got {value!r}")
        return value

    def string(self, key: str, default: str | None = None) -> str:
        if key not in self.data:
            if default is None:
                raise self.error(key, "missing")
            return default
        value = self.data[key]
        if not isinstance(value, str) or not value.strip():
            raise self.error(key, f"must be a non-empty string, got {describe(value)}")
        if "\0" in value:
            raise self.error(key, "contains a NUL byte")
        return value


def describe(value: Any) -> str:
    return {dict: "a mapping", list: "a list", str: "a string", type(None): "nothing"}.get(
        type(value), type(value).__name__
    )


def number(
    value: Any, reader: Reader, key: str, *, positive: bool = False, minimum: float | None = None
) -> float:
    if isinstance(value, str) and YAML12_FLOAT.match(value):
        value = float(value.replace("_", ""))  # 1.0e4 from a YAML 1.1 reader (a mapping)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise reader.error(key, f"must be a number, got {describe(value)} {value!r}"[:120])
    value = float(value)
    if not math.isfinite(value):
        raise reader.error(key, f"must be finite, got {value}")
    if positive and value <= 0:
        raise reader.error(key, f"must be positive, got {value:g}")
    if minimum is not None and value < minimum:
        raise reader.error(key, f"must be at least {minimum:g}, got {value:g}")
    return value
