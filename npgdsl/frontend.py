"""The front end's public entry points: source files -> :class:`~npgdsl.model.CheckedModel`.

The passes live one per module in :mod:`npgdsl.lang.passes` and run in the order of
:data:`npgdsl.lang.driver.PASSES`:

    parse      files, their imports and `set` files -> syntax trees      (lang/passes/parse.py)
    resolve    syntax trees -> Program: global tables, kinds resolved    (resolve.py)
    elaborate  Program -> Netlist per circuit: templates instanced, names
               resolved to dotted paths, synergies expanded, symbols made (elaborate.py)
    setfiles   a circuit's `set "FILE"` values become symbol defaults     (setfiles.py)
    signs      each synapse's channel from its weight's final sign        (signs.py)
    units      every dimension check                                      (units.py)
    bindings   motor neurons of every declared muscle (a body, if given)  (bindings.py)
    assemble   Netlist -> CheckedModel                                    (assemble.py)
    lower      CheckedModel -> Layout                                     (npgdsl.lower)
    codegen    Layout -> kernel source                                    (npgdsl.codegen)

``check_files(paths, through=PASS)`` runs them and returns every model, every
diagnostic and each pass's value (``npgc compile --dump PASS``).
"""
from __future__ import annotations

from .diagnostics import display_path
from .lang.dims import FOOT_QUANTITIES, SIGNAL_QUANTITIES
from .lang.driver import PASS_NAMES, PASSES, CheckResult, check_files, dump_stage
from .lang.passes.bindings import BodyChecker

__all__ = ["check_files", "CheckResult", "PASSES", "PASS_NAMES", "BodyChecker", "dump_stage",
           "display_path", "SIGNAL_QUANTITIES", "FOOT_QUANTITIES"]
