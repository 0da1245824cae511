"""Evaluations per second of ilgm.stability.grasp_error (the public Python function).

Random but realistic contact sets: points on a sphere of radius 100 (the original simulator's
object scale), surface normals pointing inwards but tilted up to 20 degrees (a faceted object,
so torques do not vanish), force directions tilted up to 40 degrees from the normal, contacts
spread over 3/4 of the sphere (a hand rarely reaches all round). length_scale = the radius.

Run on one core:  NUMBA_NUM_THREADS=1 python studies/benchmarks/bench_stability.py
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from ilgm.stability import grasp_error


def _tilt(v: np.ndarray, max_deg: float, rng: np.random.Generator) -> np.ndarray:
    """Rotate each unit row of v by a random angle up to max_deg about a random axis."""
    out = np.empty_like(v)
    for i, a in enumerate(v):
        axis = np.cross(a, rng.normal(size=3))
        axis /= np.linalg.norm(axis)
        th = np.deg2rad(rng.uniform(0.0, max_deg))
        out[i] = a * np.cos(th) + np.cross(axis, a) * np.sin(th)
    return out / np.linalg.norm(out, axis=1, keepdims=True)


def contact_set(m: int, rng: np.random.Generator, radius: float = 100.0):
    """One random realistic contact set of m contacts around the origin."""
    pts = rng.normal(size=(m, 3))
    pts /= np.linalg.norm(pts, axis=1, keepdims=True)
    pts[:, 2] = np.minimum(pts[:, 2], 0.5)  # leave a cap free, as a hand would
    pts /= np.linalg.norm(pts, axis=1, keepdims=True)
    normals = _tilt(-pts, 20.0, rng)
    directions = _tilt(normals, 40.0, rng)
    return pts * radius, normals, directions, np.zeros(3)


def bench(m: int, n_sets: int, repeat: int, rng: np.random.Generator) -> tuple[float, float]:
    sets = [contact_set(m, rng) for _ in range(n_sets)]
    for s in sets[:10]:  # warm-up (compile / load the cache)
        grasp_error(*s, length_scale=100.0)
    best = np.inf
    iters = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for s in sets:
            grasp_error(*s, length_scale=100.0)
        best = min(best, time.perf_counter() - t0)
    for s in sets:
        iters.append(grasp_error(*s, length_scale=100.0).iterations)
    return n_sets / best, float(np.mean(iters))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sets", type=int, default=2000, help="contact sets per size")
    ap.add_argument("--repeat", type=int, default=5, help="timed passes (best is reported)")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    print(f"NUMBA_NUM_THREADS={os.environ.get('NUMBA_NUM_THREADS', '(unset)')}")
    print(f"{'contacts':>8} {'evals/s':>10} {'us/eval':>8} {'IPM iters':>9}")
    for m in (2, 6, 16):
        rate, it = bench(m, args.sets, args.repeat, rng)
        print(f"{m:>8d} {rate:>10.0f} {1e6 / rate:>8.1f} {it:>9.1f}")


if __name__ == "__main__":
    main()
