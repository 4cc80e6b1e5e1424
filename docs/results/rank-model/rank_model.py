#!/usr/bin/env python3
"""The many-rank model of docs/distributed.md: seconds per iteration of one Hopper-v4 run (25000-step
batches, 64-64 networks, 128 env copies, one core per rank) on N ranks, from the phases measured on
this machine, for the exchanges of algos/copy_sum.h as they are (`now`) and as they were before the
chain's segments and the gathered small sums (`before`). Prints the tables of docs/distributed.md."""
import math

S = 0.003             # per iteration outside the per-copy work, seconds
M = 5100              # doubles of a vector sum (P_pi = 5126, P_V = 5057)
VECTOR_SUMS = 38      # per iteration: the critic's gradients, the policy's gradient and CG products
SMALL = [3] * 44 + [23]  # doubles per copy of the other 45 sums: scalars and moments; the filter's statistics
SEGMENT = 1024        # CopySum::kSegmentDoubles
COPIES = 128
PHASES = {"early": (1.62, 0.03), "late": (8.65, 0.0)}  # per-copy work W (s), the ranks' imbalance
NETWORKS = [(5e-6, 5e9), (1.5e-6, 10e9)]               # hop latency alpha (s), bandwidth beta (bytes/s)


def hops(n):
    return math.ceil(math.log2(n)) if n > 1 else 0


def exchanges(n, alpha, beta, design):
    if n == 1:
        return 0.0
    if design == "before":
        return (n - 1 + hops(n)) * (VECTOR_SUMS * (alpha + 8 * M / beta) + len(SMALL) * alpha)
    k = math.ceil(M / SEGMENT) if n > 2 else 1
    chain = (n + k - 2) * (alpha + 8 * (M / k) / beta)
    broadcast = hops(n) * (alpha + 8 * M / beta)
    gathers = sum(hops(n) * alpha + 8 * m * COPIES * (n - 1) / n / beta for m in SMALL)
    return VECTOR_SUMS * (chain + broadcast) + gathers


def iteration(n, phase, alpha, beta, design):
    w, imbalance = PHASES[phase]
    return w * (1 + (imbalance if n > 1 else 0)) / n + S + exchanges(n, alpha, beta, design)


for design in ("now", "before"):
    print(f"\n{design}: ranks | " + " | ".join(f"{p} (alpha {a * 1e6:g} us, beta {b / 1e9:g} GB/s)"
                                              for p in PHASES for a, b in NETWORKS))
    for n in (1, 8, 32, 128):
        cells = []
        for phase in PHASES:
            for alpha, beta in NETWORKS:
                t, t1 = iteration(n, phase, alpha, beta, design), iteration(1, phase, alpha, beta, design)
                cells.append(f"{t:.3f} s, {t1 / t:.1f}x, {t1 / t / n:.2f}")
        print(f"{n} | " + " | ".join(cells))
