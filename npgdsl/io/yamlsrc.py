"""YAML with places: load a file into plain data plus the line and column of every key path,
and turn pydantic validation errors into ``UserError``s that name ``file:line:col``.

Used by the body files (codes B0xx) and the scenario files (codes B05x).
"""
from __future__ import annotations

import difflib
import os
from pathlib import Path
from typing import Any, Iterable

import yaml

from ..errors import UserError, read_text

Path_ = tuple  # a key path: ("legs", "LH", "offset")


class Located:
    """Data loaded from YAML plus the place of every key path."""

    def __init__(self, path: str, data: Any, marks: dict[tuple, tuple[int, int]], key_marks: dict[tuple, tuple[int, int]],
                 files: dict[tuple, str] | None = None):
        self.path = path
        self.data = data
        self.marks = marks  # value places
        self.key_marks = key_marks  # key places (mapping keys)
        self.files = files or {}  # key path -> the file it came from, when not `path` (a body's `base:`)

    def where(self, keypath: Iterable, key: bool = False) -> str:
        kp = tuple(keypath)
        table = self.key_marks if key else self.marks
        while kp:
            if kp in table:
                line, col = table[kp]
                return f"{self.files.get(kp, self.path)}:{line}:{col}"
            if not key and kp in self.key_marks:
                line, col = self.key_marks[kp]
                return f"{self.files.get(kp, self.path)}:{line}:{col}"
            kp = kp[:-1]
        line, col = table.get((), (1, 1))
        return f"{self.path}:{line}:{col}"

    def error(self, code: str, keypath: Iterable, message: str, hint: str | None = None, key: bool = False) -> UserError:
        kp = tuple(keypath)
        dotted = ".".join(str(k) for k in kp) or "(top level)"
        return UserError(code, f"{self.where(kp, key=key)}: at '{dotted}': {message}", hint)


_TAG = "tag:yaml.org,2002:"


def _scalar(node: yaml.ScalarNode) -> Any:
    tag = node.tag
    v = node.value
    if tag == _TAG + "null":
        return None
    if tag == _TAG + "bool":
        return v.lower() in ("true", "yes", "on", "y")
    if tag == _TAG + "int":
        try:
            return int(v.replace("_", ""), 0)
        except ValueError:
            return float(v)
    if tag == _TAG + "float":
        t = v.lower().replace("_", "")
        if t in (".inf", "+.inf"):
            return float("inf")
        if t == "-.inf":
            return float("-inf")
        if t == ".nan":
            return float("nan")
        return float(t)
    return v


# Limits of a YAML file (safety limits, not in the paper): nesting depth, and the number of
# nodes that aliases may repeat (a "billion laughs" file expands 9 aliases of 9 into 9**9 nodes).
MAX_DEPTH = 200
MAX_ALIAS_NODES = 100_000

_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # libyaml when PyYAML was built with it
_MEMO: dict[tuple, tuple] = {}  # (resolved path, mtime, size, code) -> (data, marks, key_marks)


def load_located(path: str | Path, code_syntax: str = "B001") -> Located:
    """The data of a YAML file with its places. Each file is read and composed once per
    process (memoised by resolved path, mtime and size); the caller gets its own copy."""
    import copy

    path = str(path)
    try:
        st = os.stat(path)
        key = (os.path.realpath(path), st.st_mtime_ns, st.st_size, st.st_ino, code_syntax)
    except OSError:
        key = None
    hit = _MEMO.get(key) if key is not None else None
    if hit is None:
        hit = _compose(path, code_syntax)
        if key is not None:
            _MEMO[key] = hit
    data, marks, key_marks = hit
    return Located(path, copy.deepcopy(data), marks, key_marks)


def _compose(path: str, code_syntax: str):
    text = read_text(path, code_syntax, "YAML file")
    try:
        root = yaml.compose(text, Loader=_LOADER)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark else path
        problem = getattr(e, "problem", None) or str(e)
        raise UserError(code_syntax, f"{where}: not valid YAML: {problem}", "check the indentation and the ':' after each key")
    except RecursionError:
        raise UserError(code_syntax, f"{path}: not valid YAML: nested too deeply",
                        f"a YAML file may nest at most {MAX_DEPTH} levels") from None
    marks: dict[tuple, tuple[int, int]] = {}
    key_marks: dict[tuple, tuple[int, int]] = {}
    seen: set[int] = set()  # nodes converted once (a second visit comes through an alias)
    active: set[int] = set()  # nodes being converted (an alias to one of them is a cycle)
    repeated = [0]

    def at(node) -> str:
        return f"{path}:{node.start_mark.line + 1}:{node.start_mark.column + 1}"

    def conv(node, kp, depth, via_alias):
        if depth > MAX_DEPTH:
            raise UserError(code_syntax, f"{at(node)}: nested more than {MAX_DEPTH} levels deep",
                            "a body, scenario, sweep or overrides file needs only a few levels")
        nid = id(node)
        if nid in active:
            raise UserError(code_syntax, f"{at(node)}: a recursive alias (this value contains itself)",
                            "an alias (*name) may only refer to a value that is complete before it")
        if nid in seen:
            via_alias = True
        seen.add(nid)
        if via_alias:
            repeated[0] += 1
            if repeated[0] > MAX_ALIAS_NODES:
                raise UserError(code_syntax, f"{at(node)}: aliases expand to more than {MAX_ALIAS_NODES:,} values",
                                "write the values out, or use fewer nested aliases")
        marks[kp] = (node.start_mark.line + 1, node.start_mark.column + 1)
        if isinstance(node, yaml.MappingNode):
            active.add(nid)
            out = {}
            for knode, vnode in node.value:
                k = _scalar(knode) if isinstance(knode, yaml.ScalarNode) else None
                if not isinstance(k, (str, int, float)) or isinstance(k, bool):
                    raise UserError(code_syntax, f"{at(knode)}: a key must be a name")
                k = str(k)
                if k in out:
                    raise UserError(code_syntax, f"{at(knode)}: key '{k}' given twice")
                key_marks[kp + (k,)] = (knode.start_mark.line + 1, knode.start_mark.column + 1)
                out[k] = conv(vnode, kp + (k,), depth + 1, via_alias)
            active.discard(nid)
            return out
        if isinstance(node, yaml.SequenceNode):
            active.add(nid)
            out_l = [conv(n, kp + (i,), depth + 1, via_alias) for i, n in enumerate(node.value)]
            active.discard(nid)
            return out_l
        return _scalar(node)

    data = conv(root, (), 0, False) if root is not None else {}
    return data, marks, key_marks


def merge_located(base: Located, child: Located, drop: tuple = ()) -> Located:
    """``child`` over ``base``: mappings merge key by key (recursively), any other value of the
    child replaces the base's. The places of the merged data say which file each value came
    from. Top-level keys in ``drop`` (e.g. ``base``) are left out."""

    def merge(b, c):
        if isinstance(b, dict) and isinstance(c, dict):
            out = dict(b)
            for k, v in c.items():
                out[k] = merge(b[k], v) if k in b else v
            return out
        return c

    cdata = {k: v for k, v in child.data.items() if k not in drop}
    data = merge(base.data, cdata)
    files = {kp: base.files.get(kp, base.path) for kp in list(base.marks) + list(base.key_marks)}
    marks, key_marks = dict(base.marks), dict(base.key_marks)

    def replaced(kp):  # a child value that is not a mapping hides everything of the base below it
        for k in [k for k in list(marks) + list(key_marks) if len(k) > len(kp) and k[:len(kp)] == kp]:
            marks.pop(k, None)
            key_marks.pop(k, None)
            files.pop(k, None)

    for kp, m in child.marks.items():
        if kp and kp[0] in drop:
            continue
        if kp and not isinstance(_at(cdata, kp), dict):
            replaced(kp)
        marks[kp] = m
        files[kp] = child.path
    for kp, m in child.key_marks.items():
        if kp and kp[0] in drop:
            continue
        key_marks[kp] = m
        files[kp] = child.path
    files = {k: v for k, v in files.items() if v != child.path}
    return Located(child.path, data, marks, key_marks, files)


def _at(data, kp):
    for k in kp:
        data = data[k]
    return data


def suggest(name: str, candidates: Iterable[str]) -> str | None:
    cands = sorted({str(c) for c in candidates})
    best = difflib.get_close_matches(str(name), cands, n=1, cutoff=0.5)
    if best:
        return f"did you mean '{best[0]}'?"
    if cands:
        return "expected one of: " + ", ".join(cands[:12]) + (" ..." if len(cands) > 12 else "")
    return None


def raise_validation(src: Located, exc, model_cls, code_unknown: str, code_bad: str, prefix: tuple = ()) -> None:
    """Raise the first pydantic error of ``exc`` as a located ``UserError``."""
    errs = exc.errors()
    # an unknown key explains a 'missing' one next to it (a misspelling): report it first
    err = next((e for e in errs if e["type"] == "extra_forbidden"), errs[0])
    loc = prefix + tuple(err["loc"])
    # pydantic puts tagged-union / function-validator names into loc: keep only data keys
    kp = _data_path(src.data, loc)
    etype = err["type"]
    if etype == "extra_forbidden":
        name = kp[-1] if kp else "?"
        allowed = _allowed_keys(model_cls, loc[len(prefix):-1])
        raise src.error(code_unknown, kp, f"unknown key '{name}'", suggest(str(name), allowed), key=True)
    if etype == "missing":
        missing = loc[-1]
        raise src.error(code_bad, kp, f"missing required key '{missing}'")
    msg = err.get("msg", "bad value")
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    ctx = err.get("ctx") or {}
    hint = None
    if etype == "literal_error" and "expected" in ctx:
        hint = f"expected {ctx['expected']}"
        got = err.get("input")
        if isinstance(got, str):
            opts = [o.strip(" '") for o in str(ctx["expected"]).replace(" or ", ",").split(",")]
            hint = suggest(got, [o for o in opts if o]) or hint
    raise src.error(code_bad, kp, msg, hint)


def _data_path(data, loc):
    out = []
    cur = data
    for part in loc:
        if isinstance(cur, dict) and str(part) in cur:
            out.append(str(part))
            cur = cur[str(part)]
        elif isinstance(cur, list) and isinstance(part, int) and 0 <= part < len(cur):
            out.append(part)
            cur = cur[part]
        elif isinstance(cur, dict) and isinstance(part, str) and part not in cur and not out_is_model_tag(part):
            out.append(part)  # a key that does not exist (extra / missing)
            cur = None
        else:
            continue
    return tuple(out)


def out_is_model_tag(part: str) -> bool:
    return part[:1].isupper() or "[" in part or part.startswith("function-")


def _allowed_keys(model_cls, loc) -> list[str]:

    cls = model_cls
    for part in loc:
        if isinstance(part, int):
            continue
        fields = getattr(cls, "model_fields", None)
        if fields is None:
            return []
        if part in fields:
            ann = fields[part].annotation
            cls = _unwrap_model(ann)
            if cls is None:
                return []
        else:
            # a dict key (user-chosen name): stay on the value type
            continue
    fields = getattr(cls, "model_fields", None)
    return list(fields) if fields else []


def _unwrap_model(ann):
    import typing
    from pydantic import BaseModel

    if isinstance(ann, type) and issubclass(ann, BaseModel):
        return ann
    for a in typing.get_args(ann):
        m = _unwrap_model(a)
        if m is not None:
            return m
    return None
