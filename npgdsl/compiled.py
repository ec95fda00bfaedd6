"""Reading what ``npgc compile`` wrote (``manifest.json`` and ``model.json`` in a folder),
with a located error (E091) for a file that is not what it should be."""
from __future__ import annotations

import json
from pathlib import Path

from .errors import UserError, read_text


def _json_error(path: Path, e: json.JSONDecodeError) -> UserError:
    return UserError("E091", f"{path}:{e.lineno}:{e.colno}: not valid JSON: {e.msg}",
                     "recreate the folder with `npgc compile FILE -o DIR`")


def load_compiled(folder: str | Path):
    """(CheckedModel, manifest dict) of a compiled output folder."""
    from pydantic import ValidationError

    from .model import CheckedModel

    folder = Path(folder)
    man = folder / "manifest.json"
    try:
        manifest = json.loads(read_text(man, "E091", "manifest"))
    except json.JSONDecodeError as e:
        raise _json_error(man, e) from None
    if not isinstance(manifest, dict):
        raise UserError("E091", f"{man}:1:1: a manifest is a JSON object", "recreate it with `npgc compile`")
    name = manifest.get("model", "model.json")
    if not isinstance(name, str) or Path(name).name != name:
        raise UserError("E091", f"{man}: 'model' must name a file in {folder}", "recreate it with `npgc compile`")
    mpath = folder / name
    text = read_text(mpath, "E091", "compiled model")
    try:
        json.loads(text)
    except json.JSONDecodeError as e:
        raise _json_error(mpath, e) from None
    try:
        model = CheckedModel.model_validate_json(text)
    except ValidationError as e:
        err = e.errors()[0]
        where = ".".join(str(x) for x in err.get("loc", ())) or "(top level)"
        raise UserError("E091", f"{mpath}: at '{where}': {err.get('msg', 'bad value')} (not a model of this npgdsl)",
                        "recreate the folder with `npgc compile FILE -o DIR`") from None
    return model, manifest


def is_npz(path: str | Path) -> bool:
    """A zip archive (what numpy.savez writes); anything else is not a trace."""
    import zipfile

    try:
        return zipfile.is_zipfile(path)
    except OSError:
        return False
