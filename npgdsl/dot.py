"""A checked model as a Graphviz graph (``npgc graph``).

Neurons are nodes, grouped in nested clusters by their dotted path (``LH`` >
``LH.npg`` > ``LH.npg.extensor``); synapses are edges, an arrow for a
positive weight and a bar (``tee``) for a negative one, labelled with the
weight's default value. Bound signals are boxes feeding the neurons that read
them, muscles are boxes fed by their motor neurons.
"""
from __future__ import annotations

import shutil
import subprocess
from collections import defaultdict

from .model import CheckedModel


def _q(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _fmt(v: float | None) -> str:
    if v is None:
        return "?"
    return f"{v:.3g}"


def to_dot(model: CheckedModel, weights: dict[str, float] | None = None) -> str:
    """The DOT text of ``model``; ``weights`` maps weight symbols to values (for labels)."""
    weights = weights or {}
    lines = [f"digraph {_q(model.name)} {{",
             "  graph [rankdir=LR, fontname=Helvetica, fontsize=11, compound=true];",
             "  node [shape=circle, fontname=Helvetica, fontsize=9, width=0.45, fixedsize=false];",
             "  edge [fontname=Helvetica, fontsize=7, arrowsize=0.6];"]

    # the cluster tree
    children: dict[str, set[str]] = defaultdict(set)
    members: dict[str, list] = defaultdict(list)
    for n in model.neurons:
        parts = n.path.split(".")
        members[".".join(parts[:-1])].append(n)
        for i in range(1, len(parts)):
            children[".".join(parts[: i - 1])].add(".".join(parts[:i]))

    def emit(prefix: str, depth: int) -> None:
        ind = "  " * (depth + 1)
        for n in members.get(prefix, []):
            label = n.path.split(".")[-1]
            lines.append(f"{ind}{_q(n.path)} [label={_q(label)}, tooltip={_q(n.path + ' : ' + n.kind)}];")
        for child in sorted(children.get(prefix, ())):
            if child == prefix:
                continue
            lines.append(f"{ind}subgraph {_q('cluster_' + child)} {{")
            lines.append(f"{ind}  label={_q(child.split('.')[-1])}; style=rounded; color=gray60;")
            emit(child, depth + 1)
            lines.append(f"{ind}}}")

    emit("", 0)

    for s in model.synapses:
        w = weights.get(s.weight)
        neg = w is not None and w < 0
        attrs = [f"label={_q(_fmt(w))}", f"tooltip={_q(s.weight)}"]
        if neg:
            attrs += ["arrowhead=tee", "color=firebrick"]
        else:
            attrs += ["arrowhead=normal", "color=gray25"]
        lines.append(f"  {_q(s.pre)} -> {_q(s.post)} [{', '.join(attrs)}];")

    sig_nodes = set()
    for n in model.neurons:
        for b in n.signals:
            if b.signal not in sig_nodes:
                sig_nodes.add(b.signal)
                lines.append(f"  {_q('signal:' + b.signal)} [label={_q(b.signal)}, shape=box, style=dashed, fontsize=8];")
            lines.append(f"  {_q('signal:' + b.signal)} -> {_q(n.path)} [style=dashed, color=steelblue];")
    for a in model.actuators:
        node = f"muscle:{a.leg}.{a.muscle}"
        lines.append(f"  {_q(node)} [label={_q(a.leg + '.' + a.muscle)}, shape=box, style=filled, fillcolor=mistyrose, fontsize=8];")
        lines.append(f"  {_q(a.neuron)} -> {_q(node)} [color=darkred];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def have_dot() -> bool:
    return shutil.which("dot") is not None


def dot_to_svg(dot_text: str, timeout: float = 60.0) -> bytes:
    """Run Graphviz ``dot -Tsvg``; raises RuntimeError when it fails."""
    exe = shutil.which("dot")
    if exe is None:
        raise RuntimeError("Graphviz 'dot' is not installed")
    p = subprocess.run([exe, "-Tsvg"], input=dot_text.encode(), capture_output=True, timeout=timeout)
    if p.returncode != 0:
        raise RuntimeError(f"dot failed: {p.stderr.decode(errors='replace').strip()}")
    return p.stdout
