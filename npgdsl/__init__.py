"""npgdsl: a declarative language and compiler for locomotor neural circuits."""

__version__ = "0.1.0"

_API = ("check", "compile", "Circuit", "CircuitError")  # npgdsl.compile(path) etc.: docs/api.md


def __getattr__(name: str):
    """``npgdsl.compile`` and friends, imported on first use (``import npgdsl`` stays light)."""
    if name in _API:
        import importlib  # by name: the package itself depends on nothing (the layering contracts)

        return getattr(importlib.import_module("npgdsl.api"), name)
    raise AttributeError(f"module 'npgdsl' has no attribute {name!r}")
