"""Pass setfiles: a circuit's `set "FILE"` statements; an overrides file's values become
symbol defaults (the files were read by the parse pass)."""
from __future__ import annotations

from ... import model as M
from ... import syntax as S
from ...diagnostics import Diagnostic, did_you_mean
from .elaborate import Netlist
from .parse import set_file_key



def apply_set_files(decl: S.ModuleDecl, net: Netlist, set_files: dict,
                    run_parameter_kind=None) -> tuple[Netlist, tuple[Diagnostic, ...]]:
    """The ``set "FILE"`` statements of circuit ``decl``, in order (a later one wins): each
    entry of the overrides file must name a symbol of the circuit and carry its unit; its
    value replaces the symbol's default (symbols whose defaults refer to it follow, and
    ``--set`` still wins over it). Diagnostics point into the YAML file (E097), or at the
    statement for a missing file (E092). ``set_files``: what the parse pass read
    (:func:`npgdsl.lang.passes.parse.read_set_files`). ``run_parameter_kind(name, legs)``, given by
    the driver, says what a name that is no symbol is, if the run knows it (a scenario parameter,
    a body value): the language itself knows nothing of the run."""
    from ...errors import UserError
    from ..symbols import parse_value

    stmts = [st for st in decl.body if isinstance(st, S.MSetFile)]
    if not stmts:
        return net, ()
    diags: list[Diagnostic] = []
    table = {sym.name: sym for sym in net.symbols}
    new: dict[str, M.Symbol] = {}
    sources = list(net.extra_sources)
    for st in stmts:
        loaded = set_files[set_file_key(st)]
        if isinstance(loaded, Diagnostic):
            diags.append(loaded)
            continue
        shown, sha, entries = loaded
        sources.append(M.SourceFile(path=shown, sha256=sha))
        note = (("imported by this `set`", st.span),)
        for e in entries:
            kl, kc = e.src.key_marks.get(("set", e.name), (1, 1))
            vl, vc = e.src.marks.get(("set", e.name), (kl, kc))
            kspan = M.Span(path=shown, line=kl, col=kc, end_line=kl, end_col=kc + len(e.name))
            vspan = M.Span(path=shown, line=vl, col=vc)
            if e.name not in table:
                what = (run_parameter_kind(e.name, [leg.path.rsplit(".", 1)[-1] for leg in net.legs])
                        if run_parameter_kind is not None else None)
                if what is not None:
                    diags.append(Diagnostic(
                        "E097", f"'{e.name}' is {what}, not a symbol of circuit {decl.name}: a circuit's `set` takes "
                                f"circuit symbols only", kspan,
                        "give this file to a scenario (`set_files:` in the scenario file) or to `npgc sim --set-file`, "
                        "which apply every kind of parameter", note))
                else:
                    diags.append(Diagnostic("E097", f"'{e.name}' is not a symbol of circuit {decl.name}", kspan,
                                            did_you_mean(e.name, table) or
                                            "`npgc sim FILE --list-params` lists the symbols", note))
                continue
            try:
                v = parse_value(table[e.name], e.text(), where="")
            except UserError as x:
                diags.append(Diagnostic("E097", x.message, vspan, x.hint, note))
                continue
            sym = table[e.name]
            doc = (sym.doc + " " if sym.doc else "") + f"(set by {shown})"
            new[e.name] = sym.model_copy(update={"default": M.Num(value=v), "doc": doc})
    if not new and not sources:
        return net, tuple(diags)
    import dataclasses

    symbols = tuple(new.get(sym.name, sym) for sym in net.symbols)
    return dataclasses.replace(net, symbols=symbols, extra_sources=tuple(sources)), tuple(diags)
