"""Sweep uncertain derivatives: broadcast generated code vs a plain loop, same run.

The generated ``matrices()`` functions broadcast over parameter arrays, so a sweep over
flight conditions or uncertain derivatives is one call, one batched ``numpy.linalg.solve``
and one batched ``eigvals``. This script perturbs every F-104A FC1 lateral derivative by a
seeded ±10 % (uniform), computes the Dutch-roll damping of each sample both ways, checks
that the two agree, and prints the times and their ratio.

    python benchmarks/sweep.py [--samples N]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from analysis.aircraft import load_aircraft
from generated import lateral

DERIVATIVES = ("Yv", "Lbeta", "Lp", "Lr", "Nbeta", "Np", "Nr")


def dutch_roll_damping(eigenvalues: np.ndarray) -> np.ndarray:
    """ζ of the complex pair with the largest imaginary part, per sample (last axis)."""
    pick = np.argmax(eigenvalues.imag, axis=-1)
    root = np.take_along_axis(eigenvalues, pick[..., None], axis=-1)[..., 0]
    return -root.real / np.abs(root)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=20000)
    n = parser.parse_args().samples
    base = load_aircraft("f104a").condition("FC1").lateral_parameters()
    rng = np.random.default_rng(2026)
    swept = {k: np.full(n, float(v)) for k, v in base.items()}
    for name in DERIVATIVES:
        swept[name] = base[name] * rng.uniform(0.9, 1.1, n)

    start = time.perf_counter()
    M, A, _B = lateral.matrices(**swept)
    batched = dutch_roll_damping(np.linalg.eigvals(np.linalg.solve(M, A)))
    t_batched = time.perf_counter() - start

    start = time.perf_counter()
    looped = np.empty(n)
    for i in range(n):
        M_i, A_i, _ = lateral.matrices(**{k: v[i] for k, v in swept.items()})
        looped[i] = dutch_roll_damping(np.linalg.eigvals(np.linalg.solve(M_i, A_i))[None])[0]
    t_loop = time.perf_counter() - start

    print(f"{n} samples, every lateral stability derivative of F-104A FC1 within ±10 %")
    print(f"  broadcast generated code + batched eig   {t_batched * 1e3:9.1f} ms")
    print(f"  plain loop over samples                  {t_loop * 1e3:9.1f} ms")
    print(f"  ratio loop / broadcast                   {t_loop / t_batched:9.1f}x")
    print(f"  largest difference between the two       {np.max(np.abs(batched - looped)):.1e}")
    print(f"  Dutch roll ζ: min {batched.min():.4f}, median {np.median(batched):.4f}, "
          f"max {batched.max():.4f}; divergent in {np.mean(batched < 0):.1%} of samples")


if __name__ == "__main__":
    main()
