"""Elaborate, step 2: each module instance's scope. Its module parameters bound to the
caller's arguments (numbers become symbols ``path.param``, instances stay references), its
local ``param`` declarations made symbols, its ``muscles`` and ``feet`` declared; an instance
that declares muscles or feet is a leg.

Input: the :class:`Scope` (the instance tree). Output: the legs; it fills each instance's
``values``, ``muscles`` and ``feet`` (read by every later lookup) and adds symbols and
obligations to the Tables.
"""
from __future__ import annotations

from ... import model as M
from ... import syntax as S
from ..dims import ONE, XD
from .instances import Inst
from .netlist import Obligation
from .resolve import resolve_dim
from .scope import Num, RefV, Scope, SigV


def module_scopes(env: Scope) -> tuple[M.Leg, ...]:
    """Every instance's scope, parents first (a module's arguments are evaluated in its
    caller's scope); the legs, in the order of the tree."""
    legs = []
    for inst in env.tree.walk():
        leg = module_scope(env, inst)
        if leg is not None:
            legs.append(leg)
    return tuple(legs)


def module_scope(env: Scope, inst: Inst) -> M.Leg | None:
    """Bind ``inst``'s module parameters and declarations; the leg it is, or None."""
    tables = env.tables
    _bind_module_params(env, inst)
    for st in inst.module.body:
        if isinstance(st, S.MParamDecl):
            val = env.value(inst, st.value, numeric=True)
            if isinstance(val, Num):
                name = inst.sub(st.name)
                dim = env.declared_dim(st.dim, val, f"param {st.name}")
                tables.add_symbol(name, dim, val.sexpr, "module_param", st.span, st.doc)
                if st.name in inst.values or st.name in inst.children:
                    tables.err("E020", f"'{st.name}' is defined twice in {inst.module.name}", st.span)
                inst.values[st.name] = Num(M.Ref(name=name, role="symbol"), dim, st.span)
        elif isinstance(st, S.MNames):
            if getattr(inst, st.what) is not None:
                tables.err("E020", f"{st.what} declared twice in {inst.module.name}", st.span)
            seen = set()
            for n, sp in st.names:
                if n in seen:
                    tables.err("E020", f"'{n}' is listed twice in {st.what}", sp)
                seen.add(n)
            setattr(inst, st.what, st.names)
    if inst.muscles is not None or inst.feet is not None:
        return M.Leg(path=inst.path, module=inst.module.name,
                     muscles=tuple(n for n, _ in inst.muscles or ()),
                     feet=tuple(n for n, _ in inst.feet or ()), span=inst.module.span,
                     instance_span=inst.call.span if inst.call else None,
                     name_spans={n: sp for n, sp in (inst.muscles or ()) + (inst.feet or ())})
    return None


def _bind_module_params(env: Scope, inst: Inst) -> None:
    tables = env.tables
    decl = inst.module
    names = [p.name for p in decl.params]
    bound = env.bind_args(inst.call, names, f"module {decl.name}") if inst.call else {}
    for p in decl.params:
        ptype = p.type.name if isinstance(p.type, S.DName) else None
        is_ref = ptype is not None and (ptype == "neuron" or ptype in env.prog.modules)
        arg = bound.get(p.name)
        scope = inst.call_scope
        expr = arg.value if arg is not None else p.default
        if arg is None:
            scope = inst
        if expr is None:
            tables.err("E031", f"module {decl.name} needs argument '{p.name}'",
                       inst.call.span if inst.call else decl.span,
                       notes=(("declared here", p.span),))
            continue
        val = env.value(scope, expr)
        if val is None:
            continue
        if is_ref:
            if not isinstance(val, RefV):
                tables.err("E035", f"argument '{p.name}' of {decl.name} must be "
                           f"{'a neuron' if ptype == 'neuron' else 'an instance of ' + ptype}", val.span)
                continue
            want = "neuron" if ptype == "neuron" else "module"
            if val.what not in (want,) and not (want == "neuron" and val.what == "slot"):
                tables.err("E035", f"argument '{p.name}' of {decl.name} must be "
                           f"{'a neuron' if want == 'neuron' else 'an instance of ' + ptype}; "
                           f"'{val.path}' is a {val.what}", val.span)
                continue
            if want == "module" and val.type != ptype:
                tables.err("E035", f"argument '{p.name}' of {decl.name} must be an instance of {ptype}; "
                           f"'{val.path}' is a {val.type}", val.span)
                continue
            inst.values[p.name] = val
            continue
        if isinstance(val, RefV):
            tables.err("E035", f"argument '{p.name}' of {decl.name} must be a number; '{val.path}' is a "
                       f"{val.what}", val.span, f"declare the parameter as `{p.name}: neuron` or "
                       f"`{p.name}: <module>` to pass an instance")
            continue
        if isinstance(val, SigV):
            tables.err("E062", f"argument '{p.name}' of {decl.name} is a signal; modules take numbers and "
                       f"instances", val.span)
            continue
        sym = inst.sub(p.name)
        if p.type is not None:
            dim = resolve_dim(p.type, None, tables.diags) or ONE
            tables.obligations.append(Obligation(dim, val.dim, val.span,
                                                 f"argument '{p.name}' of module {decl.name}"))
        else:
            dim = val.dim if isinstance(val.dim, XD) else ONE
        # a value passed by the caller is reported at the caller's argument, not in the module
        where = val.span if arg is not None else p.span
        tables.add_symbol(sym, dim, val.sexpr, "module_param", where)
        inst.values[p.name] = Num(M.Ref(name=sym, role="symbol"), dim, where)
