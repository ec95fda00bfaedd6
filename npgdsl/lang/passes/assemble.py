"""Pass assemble: Netlist -> the checked model (pydantic; JSON schema: npgc schema)."""
from __future__ import annotations

import hashlib

from ... import model as M
from .elaborate import Netlist
from .resolve import Program

def assemble(prog: Program, net: Netlist) -> M.CheckedModel:
    used_kinds = sorted({n.kind for n in net.neurons})
    srcs = tuple(M.SourceFile(path=f.path, sha256=hashlib.sha256(f.text.encode()).hexdigest()) for f in prog.files)
    srcs += tuple(net.extra_sources)
    return M.CheckedModel(
        name=net.circuit, sources=srcs, kinds={k: prog.kinds[k] for k in used_kinds},
        neurons=net.neurons, synapses=net.synapses, symbols=net.symbols, signals=net.signals,
        legs=net.legs, actuators=net.actuators, span=net.span, record=net.record, record_dt=net.record_dt,
        record_inputs=net.record_inputs,
    )
