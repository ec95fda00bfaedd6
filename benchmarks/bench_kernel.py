"""Benchmarks of the generated kernel (not tests). Ratios come from one run.

    .venv/bin/python benchmarks/bench_kernel.py [--steps N] [--circuit PATH]

The subject is the four-leg controller (circuits/cat.circuit: the hind-leg and
foreleg controllers, each instanced twice). It prints

* per-step cost of the compiled kernel (``run``, the whole run in one call),
* the same equations as a hand-written Numba loop (below, written by hand for
  the standard kinds, on the same arrays),
* the plain-Python interpreter (npgdsl.interp),
* cold check + lower + codegen time, JIT time (fresh cache), warm start
  (a second process: import + load from Numba's cache, no JIT).

Goals (issue 2): kernel within 1.5x of the hand-written loop, >= 100x faster
than the interpreter, <= 2 us/step; cold compile <= 2 s before JIT, JIT <= 2 s,
warm <= 0.2 s after import.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from numba import njit

REPO = Path(__file__).resolve().parent.parent
DT = 0.5e-3


# --------------------------------------------------------------------------
# The hand-written loop: the standard kinds' equations typed in by hand.
# Offsets come from the layout (so it works on the same arrays), the loops
# and the arithmetic are written here, independently of the code generator.
# --------------------------------------------------------------------------


@njit(cache=False, fastmath=False, error_model="numpy")
def hand_step(X, P, I, D, sig, dt, o):
    # o: see _offsets() -- block bases and counts per kind
    # channels
    for c in range(o[0], o[1]):
        X[c] = 0.0
    S = o[2]
    W = o[3]  # D offset of the effective weights (|w| onto inhibitory channels)
    for k in range(S):
        X[I[S + k]] += X[I[k]] * D[W + k]
    # Tonic: u = level
    f, n, pl = o[4], o[5], o[6]
    for i in range(n):
        X[f + i] = P[pl + i]
    # Interneuron
    f, n, pth, pg, pt, xp0, xm0, ce, ci, de, df, dm, dg = (o[7], o[8], o[9], o[10], o[11], o[12], o[13],
                                                        o[14], o[15], o[16], o[17], o[18], o[19])
    for i in range(n):
        xp = X[xp0 + i] * D[de + i] + (X[ce + i] / P[pt + i]) * D[df + i]
        xm = X[xm0 + i] * D[dm + i] + (X[ci + i] / P[pt + i]) * D[dg + i]
        if xm > 1.0:
            xm = 1.0
        if xm >= 1.0:
            xp = 0.0
        X[xp0 + i] = xp
        X[xm0 + i] = xm
        X[f + i] = max(0.0, 1.0 - math.exp((P[pth + i] - xp) * P[pg + i]) - xm)
    # MotorNeuron
    f, n, cn = o[20], o[21], o[22]
    for i in range(n):
        X[f + i] = max(0.0, X[cn + i])
    # Relay
    f, n, gs = o[23], o[24], o[25]
    for i in range(n):
        X[f + i] = sig[2 * I[gs + i]]
    # Sensory
    f, n, ps, pkp, pkv, pt, xp0, xm0, ci, gs, de, df, dm, dg = (o[26], o[27], o[28], o[29], o[30], o[31], o[32],
                                                              o[33], o[34], o[35], o[36], o[37], o[38], o[39])
    for i in range(n):
        j = 2 * I[gs + i]
        tau = P[pt + i]
        xp = X[xp0 + i] * D[de + i] + ((P[pkp + i] * (sig[j] - P[ps + i]) + P[pkv + i] * sig[j + 1]) / tau) * D[df + i]
        xm = X[xm0 + i] * D[dm + i] + (X[ci + i] / tau) * D[dg + i]
        if xm > 1.0:
            xm = 1.0
        X[xp0 + i] = xp
        X[xm0 + i] = xm
        X[f + i] = max(0.0, min(xp, 1.0) - xm)
    # SynergyWindow
    f, n, pts, pte, pso, peo, cph, cse, cee, cg, xt, xo, xd, de, df = (o[40], o[41], o[42], o[43], o[44], o[45], o[46],
                                                                   o[47], o[48], o[49], o[50], o[51], o[52], o[53],
                                                                   o[54])
    for i in range(n):
        t = X[xt + i] * D[de + i] + D[df + i]
        op = X[xo + i]
        done = X[xd + i]
        ph = X[cph + i]
        if ph < 0.5:
            t = 0.0
            op = 0.0
            done = 0.0
        if ph >= 0.5 and done < 0.5 and t >= P[pts + i] and (P[pso + i] < 0.5 or X[cse + i] >= 0.5):
            op = 1.0
        if op >= 0.5 and (t >= P[pte + i] or (P[peo + i] >= 0.5 and X[cee + i] >= 0.5)):
            op = 0.0
            done = 1.0
        X[xt + i] = t
        X[xo + i] = op
        X[xd + i] = done
        X[f + i] = op * max(0.0, 1.0 - X[cg + i])
    # FeedForward and VariableGain: products of two channels
    f, n, c1, c2 = o[55], o[56], o[57], o[58]
    for i in range(n):
        X[f + i] = X[c1 + i] * X[c2 + i]
    f, n, c1, c2 = o[59], o[60], o[61], o[62]
    for i in range(n):
        X[f + i] = X[c1 + i] * X[c2 + i]


@njit(cache=False, fastmath=False, error_model="numpy")
def hand_run(n, X, P, I, D, sig, dt, o):
    for _ in range(n):
        hand_step(X, P, I, D, sig, dt, o)


def _offsets(layout) -> np.ndarray:
    blocks = {b.name: b for b in layout.blocks}
    need = ["Tonic", "Interneuron", "MotorNeuron", "Relay", "Sensory", "SynergyWindow", "FeedForward", "VariableGain"]
    missing = [k for k in need if k not in blocks]
    if missing or len(blocks) != len(need):
        raise SystemExit(f"the hand-written loop knows the standard kinds only; circuit has {sorted(blocks)}")
    o = [layout.channel_base, layout.channel_base + layout.channel_count, layout.n_synapses, layout.dw_base]
    b = blocks["Tonic"]
    o += [b.first, b.count, b.param_base["level"]]
    b = blocks["Interneuron"]
    o += [b.first, b.count, b.param_base["theta"], b.param_base["gain"], b.param_base["tau"],
          b.state_base["xp"], b.state_base["xm"], b.input_base["exc"], b.input_base["inh"],
          *b.derived_base["xp"], *b.derived_base["xm"]]
    b = blocks["MotorNeuron"]
    o += [b.first, b.count, b.input_base["net"]]
    b = blocks["Relay"]
    o += [b.first, b.count, b.signal_base["s"]]
    b = blocks["Sensory"]
    o += [b.first, b.count, b.param_base["s_off"], b.param_base["K_p"], b.param_base["K_v"], b.param_base["tau"],
          b.state_base["xp"], b.state_base["xm"], b.input_base["inh"], b.signal_base["s"],
          *b.derived_base["xp"], *b.derived_base["xm"]]
    b = blocks["SynergyWindow"]
    o += [b.first, b.count, b.param_base["t_start"], b.param_base["t_end"], b.param_base["start_on_event"],
          b.param_base["end_on_event"], b.input_base["phase"], b.input_base["start_event"], b.input_base["end_event"],
          b.input_base["gate"], b.state_base["t"], b.state_base["open"], b.state_base["done"], *b.derived_base["t"]]
    b = blocks["FeedForward"]
    o += [b.first, b.count, b.input_base["drive"], b.input_base["window"]]
    b = blocks["VariableGain"]
    o += [b.first, b.count, b.input_base["signal"], b.input_base["gain"]]
    assert len(o) == 63
    return np.array(o, dtype=np.int64)


# --------------------------------------------------------------------------


def _signals(layout, n):
    t = np.arange(n) * DT
    tab = np.zeros((n, 2 * layout.n_signals))
    for k in range(layout.n_signals):
        f = 1.0 + 0.1 * k
        tab[:, 2 * k] = 0.8 + 0.2 * np.sin(2 * np.pi * f * t + k)
        tab[:, 2 * k + 1] = 0.2 * 2 * np.pi * f * np.cos(2 * np.pi * f * t + k)
    return tab


_WARM = r"""
import sys, time, json, os
t0 = time.perf_counter()
import numba  # noqa: F401
t1 = time.perf_counter()
if len(sys.argv) > 2:  # numba's own one-time cost of a first cached function, measured apart
    sys.path.insert(0, sys.argv[2])
    import npgdsl_bench_trivial
    npgdsl_bench_trivial.f(1.0)
t2 = time.perf_counter()
from npgdsl.cache import load_kernel
text = open(sys.argv[1]).read()
k = load_kernel(text)
t3 = time.perf_counter()
st = k.module._kernel.stats
print(json.dumps({"import_numba": t1 - t0, "numba_first_load": t2 - t1, "kernel": t3 - t2,
                  "hits": sum(st.cache_hits.values()), "misses": sum(st.cache_misses.values())}))
"""
_TRIVIAL = "from numba import njit\n\n@njit(cache=True)\ndef f(x):\n    return x + 1.0\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--circuit", default=str(REPO / "circuits" / "cat.circuit"))
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--interp-steps", type=int, default=100)
    args = ap.parse_args(argv)

    cache = tempfile.mkdtemp(prefix="npgdsl-bench-")
    os.environ["NPGDSL_CACHE"] = cache
    from numba import njit as _nj

    @_nj
    def _touch(x):  # numba's own one-time start-up, not ours
        return x + 1.0

    _touch(1.0)
    t0 = time.perf_counter()
    from npgdsl.frontend import check_files

    t_import = time.perf_counter() - t0
    t0 = time.perf_counter()
    res = check_files([args.circuit])
    model = res.models[0]
    t_check = time.perf_counter() - t0
    from npgdsl.cache import load_kernel, warm_up
    from npgdsl.codegen import generate
    from npgdsl.interp import Interpreter
    from npgdsl.lower import fill_params, lower
    from npgdsl.lang.symbols import evaluate_symbols

    t0 = time.perf_counter()
    layout = lower(model)
    src = generate(layout)
    t_lower_gen = time.perf_counter() - t0
    kern = load_kernel(src, warm=False)
    t0 = time.perf_counter()
    warm_up(kern.module)
    t_jit = time.perf_counter() - t0

    values = evaluate_symbols(model)
    P, X0, I = fill_params(layout, values)
    D = np.zeros(layout.n_d)
    kern.prepare(P, DT, D)
    n = args.steps
    tab = _signals(layout, n)
    rec = np.empty((1, layout.n_neurons))
    o = _offsets(layout)
    sig0 = np.ascontiguousarray(tab[0])
    hand_run(1, X0.copy(), P, I, D, sig0, DT, o)  # JIT of the hand-written loop
    one = np.ascontiguousarray(tab[:1])

    def bench_kernel():
        X = X0.copy()
        t = time.perf_counter()
        kern.run(n, X, P, I, D, one, 0, rec)
        return (time.perf_counter() - t) / n, X

    def bench_hand():
        X = X0.copy()
        t = time.perf_counter()
        hand_run(n, X, P, I, D, sig0, DT, o)
        return (time.perf_counter() - t) / n, X

    ks, hs = [], []
    for _ in range(7):  # interleaved, best of 7: the machine is shared
        k_t, Xk = bench_kernel()
        h_t, Xh = bench_hand()
        ks.append(k_t)
        hs.append(h_t)
    same = bool(np.array_equal(Xk, Xh))
    k_best, h_best = min(ks), min(hs)

    it = Interpreter(model, values, DT)
    names = list(layout.signals)
    sigd = {nm: (float(sig0[2 * j]), float(sig0[2 * j + 1])) for j, nm in enumerate(names)}
    it.init_outputs(sigd)
    t = time.perf_counter()
    for _ in range(args.interp_steps):
        it.step(sigd)
    i_t = (time.perf_counter() - t) / args.interp_steps

    kfile = Path(cache) / "warm_kernel_source.py"
    kfile.write_text(src.text)
    env = dict(os.environ, NPGDSL_CACHE=cache)
    tdir = Path(cache) / "trivial"
    tdir.mkdir()
    (tdir / "npgdsl_bench_trivial.py").write_text(_TRIVIAL)

    def child(*extra):
        return json.loads(subprocess.run([sys.executable, "-c", _WARM, str(kfile), *extra], env=env,
                                         capture_output=True, text=True, check=True).stdout)

    child(str(tdir))  # fills the trivial function's cache
    warm = child()  # kernel first: numba's one-time start-up included
    apart = child(str(tdir))  # numba's start-up paid by another function first

    us = 1e6
    print(f"circuit {model.name}: {layout.n_neurons} neurons, {layout.n_synapses} synapses, "
          f"{layout.n_signals} signals, {len(layout.blocks)} kinds; {n} steps of {DT * 1e3:g} ms")
    print(f"  kernel (generated)      {k_best * us:8.3f} us/step")
    print(f"  hand-written Numba loop {h_best * us:8.3f} us/step   kernel / hand = {k_best / h_best:5.2f}  (goal <= 1.5)"
          f"   same result: {same}")
    print(f"  plain-Python interp     {i_t * us:8.1f} us/step   interp / kernel = {i_t / k_best:7.0f}  (goal >= 100)")
    print(f"  per step <= 2 us: {'yes' if k_best <= 2e-6 else 'NO'}")
    print(f"  import frontend {t_import:.3f} s; check {t_check:.3f} s + lower/codegen {t_lower_gen:.3f} s "
          f"= {t_check + t_lower_gen:.3f} s before JIT (goal <= 2 s)")
    print(f"  JIT (cold cache)        {t_jit:.3f} s (goal <= 2 s)")
    print(f"  warm start (2nd process): import numba {warm['import_numba']:.3f} s, then kernel ready in "
          f"{warm['kernel']:.3f} s (goal <= 0.2 s); cache hits {warm['hits']}, misses {warm['misses']}")
    print(f"    of which numba's own first cached load (any function) {apart['numba_first_load']:.3f} s; "
          f"the kernel after it {apart['kernel']:.3f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
