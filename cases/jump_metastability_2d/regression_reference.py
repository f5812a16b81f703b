#!/usr/bin/env python3
"""Writes the regression reference of a preset of jump_metastability_2d from runs of it.

Usage: regression_reference.py PRESET "PROVENANCE" RUN [RUN ...] > reference/jump_metastability_2d/PRESET.tsv
RUN: a results directory (its saturated_flux.tsv) or a saturated_flux.tsv itself.

Our own numbers, not the thesis': the saturated flux of every sweep theta that lived in every run,
except the lowest that lived in each (the jump is metastable: one step above it a run may live or
die with round-off), and the highest dead sweep theta (the median over the runs) with one sweep
step of tolerance, or, with three runs or more, the largest distance of a run from the median.

With three runs or more (different seeds), the value is their mean and the tolerance 3 sigma of
one new run against that mean: 3 x s x sqrt(1 + 1/N), s the runs' standard deviation, and at
least 5% of q. With fewer runs there is no measured spread, and the tolerance is max(5% of q,
4.2 x the run's block standard error): 3 sigma if sigma were 1.4 block errors, the ratio that the
paper-scale trade table measured; eight ci runs measured up to 4 block errors at some theta
(case README, "References and their tolerances"), so a single-run reference is too tight there.
"""
import math
import os
import statistics
import sys


def theta_tag(t):
    """theta as the case writes it in keys: three decimals, four when it needs them."""
    return f"{t:.4f}" if abs(t * 1000 - round(t * 1000)) > 1e-9 else f"{t:.3f}"


def read_sweep(path):
    """(theta, q, block error, sustained) of each sweep run in a saturated_flux.tsv."""
    if os.path.isdir(path):
        path = os.path.join(path, "saturated_flux.tsv")
    sweep = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            c = line.rstrip("\n").split("\t")
            if c[5] == "sweep":
                sweep.append((round(float(c[0]), 6), float(c[1]), float(c[2]), c[4] == "1"))
    if not sweep:
        sys.exit(f"regression_reference.py: no sweep rows in {path}")
    return sorted(sweep)


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    preset, provenance, paths = sys.argv[1], sys.argv[2], sys.argv[3:]
    runs = [read_sweep(p) for p in paths]
    thetas = [t for t, _, _, _ in runs[0]]
    if any([t for t, _, _, _ in r] != thetas for r in runs):
        sys.exit("regression_reference.py: the runs do not share one sweep")
    n = len(runs)
    measured = n >= 3
    # Left out: the lowest sustained theta of every run, and any theta that stopped in some run.
    lowest_alive = max(min(t for t, _, _, s in r if s) for r in runs)
    kept = [k for k, t in enumerate(thetas) if t > lowest_alive and all(r[k][3] for r in runs)]
    above = [t for t in thetas if t > lowest_alive]
    step = (min(above) - lowest_alive) if above else lowest_alive
    dead = [max([t for t, _, _, s in r if not s], default=0.0) for r in runs]
    highest_dead = statistics.median(dead)
    # One sweep step, or, with three runs or more, as far as a measured run lies from the median:
    # near the jump a run may die one θ above another run's survivor (the ci preset's seeds put
    # it anywhere from 0.02 to 0.04), and a run of the reference's own must pass its gate.
    dead_tolerance = max(step, max(abs(d - highest_dead) for d in dead)) if measured else step

    print(f"# Regression reference of jump_metastability_2d, preset {preset}: our own numbers, not the thesis'.")
    print(f"# Provenance: {provenance}")
    print(f"# Written by cases/jump_metastability_2d/regression_reference.py from {n} run(s) of the preset.")
    if measured:
        print(f"# Value: the mean of the {n} runs. Tolerance: 3 sigma of one new run against that mean,")
        print(f"# 3 x s x sqrt(1 + 1/{n}) with s the runs' standard deviation, and at least 5% of q. A change of")
    else:
        print("# Tolerance: the larger of 5% of q and 4.2 x the run's block standard error (3 sigma if sigma were")
        print("# 1.4 block errors; a measured seed spread is better: give three runs or more). A change of")
    print("# summation order alone (another bed settling, kernel rounding) gives another chaotic realisation")
    print("# of the same statistics and stays inside; a change of the physics moves q by more. The lowest")
    print("# sustained sweep theta is left out: one step above the jump a run lives or dies with round-off")
    print("# (metastable), and the highest dead theta gets one sweep step of tolerance for the same reason, or, with")
    print("# three runs or more, as far as the farthest run lies from their median.")
    print("# quantity\tsource\tvalue\ttolerance\twhy")
    for k in kept:
        t = thetas[k]
        qs = [r[k][1] for r in runs]
        if measured:
            q = statistics.mean(qs)
            s = statistics.stdev(qs)
            spread = 3.0 * s * math.sqrt(1.0 + 1.0 / n)
            tol = max(0.05 * q, spread)
            rule = (f"3 x seed spread {s:.2g} ({100 * s / q:.1f}%) x sqrt(1 + 1/{n})" if spread > 0.05 * q
                    else f"5% (3 x seed spread {s:.2g} is less)")
            what = f"mean of {n} runs"
        else:
            q, e = qs[0], runs[0][k][2]
            tol = max(0.05 * q, 4.2 * e)
            rule = "4.2 x block error %.2g" % e if 4.2 * e > 0.05 * q else "5%"
            what = "one run"
        print(f"q_theta_{theta_tag(t)}\t{preset} run\t{q:.10g}\t{tol:.3g}\tsaturated q~ (A = L_x W) at theta = "
              f"{theta_tag(t)}, {what}; {rule} (see header)")
    spread = f"its runs from {min(dead):.6g} to {max(dead):.6g}" if measured else "one run"
    print(f"theta_highest_dead\t{preset} run\t{highest_dead:.6g}\t{dead_tolerance:.3g}\tthe highest sweep theta where saltation "
          f"stopped (median of the runs, {spread}); one sweep step of tolerance or the runs' largest distance from the "
          f"median: the jump is metastable")


if __name__ == "__main__":
    main()
