"""What a Python call adds to the same work done by the Rust library (issue 14: at most 5 %).

Two operations on a 20k-vertex mesh:

* exact distances from one source: ``gnathos.ExactGeodesic(V, F).distances(0)`` against
  the library building the mesh from plain arrays, the exact solver, and the solve;
* surface comparison both ways: ``gnathos.compare(VA, FA, VB, FB)`` against the library's
  ``compare_loaded`` on meshes built from the arrays.

The Rust side is ``crates/gnathos-pipeline/examples/python_overhead_baseline.rs`` (same
release profile as the wheel), run as a child process; the two sides alternate
(Rust, Python, Rust, Python, ...) so that load from other work on the machine hits both
alike. Reported: the median and the minimum per side and their ratios, and the load.

Usage (from the repository root, in a venv where the gnathos wheel is installed):

    cargo build --release -p gnathos-pipeline --example python_overhead_baseline
    python python/bench/overhead.py [A.ply B.ply] [--rounds 7] [--repeats 3]

Without meshes, two deterministic 20k-vertex meshes are made with ``gnathos.synth``
(two specimens of the synthetic class) in a temporary folder.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import gnathos

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
BASELINE = os.path.join(ROOT, "target", "release", "examples", "python_overhead_baseline")


def python_times(VA, FA, VB, FB, repeats):
    geo, cmp = [], []
    for _ in range(repeats):
        t = time.perf_counter()
        gnathos.ExactGeodesic(VA, FA).distances(0)
        geo.append(time.perf_counter() - t)
        t = time.perf_counter()
        gnathos.compare(VA, FA, VB, FB)
        cmp.append(time.perf_counter() - t)
    return geo, cmp


def rust_times(a, b, repeats):
    out = subprocess.run([BASELINE, a, b, str(repeats)], check=True, capture_output=True, text=True)
    d = json.loads(out.stdout)
    return d["geodesic"], d["compare"]


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("meshes", nargs="*", help="A and B (default: two synthetic 20k mandibles)")
    p.add_argument("--rounds", type=int, default=7)
    p.add_argument("--repeats", type=int, default=3)
    args = p.parse_args()
    if not os.path.exists(BASELINE):
        sys.exit(f"build the Rust side first: cargo build --release -p gnathos-pipeline --example python_overhead_baseline")
    tmp = None
    if args.meshes:
        a, b = args.meshes
    else:
        tmp = tempfile.TemporaryDirectory()
        c = gnathos.synth(tmp.name, seed=3, specimens=2, observers=1, sessions=1, vertices=20000)
        a, b = (s["mesh"] for s in c["specimens"])
    VA, FA = gnathos.read_mesh(a)
    VB, FB = gnathos.read_mesh(b)
    rust = {"geodesic": [], "compare": []}
    py = {"geodesic": [], "compare": []}
    for _ in range(args.rounds):
        g, c = rust_times(a, b, args.repeats)
        rust["geodesic"] += g
        rust["compare"] += c
        g, c = python_times(VA, FA, VB, FB, args.repeats)
        py["geodesic"] += g
        py["compare"] += c
    load = os.getloadavg()
    result = {
        "meshes": [os.path.basename(a), os.path.basename(b)],
        "vertices": [len(VA), len(VB)],
        "samples_per_side": args.rounds * args.repeats,
        "load_1min": round(load[0], 2),
        "cpus": os.cpu_count(),
    }
    print(f"A {len(VA)} vertices, B {len(VB)} vertices; {args.rounds} rounds x {args.repeats}; "
          f"load {load[0]:.1f} on {os.cpu_count()} cpus")
    print(f"{'operation':<22}{'rust median':>13}{'python median':>15}{'ratio':>8}{'rust min':>11}{'python min':>12}{'ratio':>8}")
    for op in ("geodesic", "compare"):
        rm, pm = statistics.median(rust[op]), statistics.median(py[op])
        rn, pn = min(rust[op]), min(py[op])
        name = "exact distances" if op == "geodesic" else "compare (both ways)"
        print(f"{name:<22}{rm * 1e3:>11.1f}ms{pm * 1e3:>13.1f}ms{pm / rm:>8.3f}{rn * 1e3:>9.1f}ms{pn * 1e3:>10.1f}ms{pn / rn:>8.3f}")
        result[op] = {"rust_median_s": rm, "python_median_s": pm, "median_ratio": pm / rm,
                      "rust_min_s": rn, "python_min_s": pn, "min_ratio": pn / rn}
    print(json.dumps(result))
    if tmp:
        tmp.cleanup()


if __name__ == "__main__":
    main()
