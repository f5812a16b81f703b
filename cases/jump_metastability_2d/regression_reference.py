#!/usr/bin/env python3
"""Writes the regression reference of a preset of jump_metastability_2d from one of its runs.

Usage: regression_reference.py RESULTS_DIR PRESET "PROVENANCE" > reference/jump_metastability_2d/PRESET.tsv

Our own numbers, not the thesis': the saturated flux of every sustained sweep theta except the
lowest (the jump is metastable: one step above it a run may live or die with round-off), with
the tolerance max(5% of q, 4.2 x its block standard error), and the highest dead sweep theta with
one sweep step of tolerance. Why 4.2: 3 sigma, with sigma the seed-to-seed spread, which the trade
table measured at up to 1.4 x the block error (case README, "Speed-accuracy trade").
"""
import sys


def theta_tag(t):
    """theta as the case writes it in keys: three decimals, four when it needs them."""
    return f"{t:.4f}" if abs(t * 1000 - round(t * 1000)) > 1e-9 else f"{t:.3f}"


def main():
    results, preset, provenance = sys.argv[1], sys.argv[2], sys.argv[3]
    sweep = []
    with open(f"{results}/saturated_flux.tsv") as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            c = line.rstrip("\n").split("\t")
            if c[5] == "sweep":
                sweep.append((float(c[0]), float(c[1]), float(c[2]), c[4] == "1"))
    sweep.sort()
    alive = [t for t, _, _, s in sweep if s]
    dead = [t for t, _, _, s in sweep if not s]
    lowest = min(alive)
    above = [t for t in alive if t > lowest]
    step = (min(above) - lowest) if above else lowest
    highest_dead = max(dead) if dead else 0.0
    print(f"# Regression reference of jump_metastability_2d, preset {preset}: our own numbers, not the thesis'.")
    print(f"# Provenance: {provenance}")
    print("# Written by cases/jump_metastability_2d/regression_reference.py from that run's saturated_flux.tsv.")
    print("# Tolerance: the larger of 5% of q and 4.2 x the run's block standard error: 3 sigma, with sigma")
    print("# the seed-to-seed spread, which the trade table measured at up to 1.4 x the block error (case")
    print("# README, \"Speed-accuracy trade\"). A change of summation order alone (another bed settling, kernel")
    print("# rounding) gives another chaotic realisation of the same statistics and stays inside; a change")
    print("# of the physics moves q by more. The lowest sustained sweep theta is left out: one step above")
    print("# the jump a run lives or dies with round-off (metastable), and the highest dead theta gets one")
    print("# sweep step of tolerance for the same reason.")
    print("# quantity\tsource\tvalue\ttolerance\twhy")
    for t, q, e, s in sweep:
        if not s or t == lowest:
            continue
        tol = max(0.05 * q, 4.2 * e)
        rule = "4.2 x block error %.2g" % e if 4.2 * e > 0.05 * q else "5%"
        print(f"q_theta_{theta_tag(t)}\t{preset} run\t{q:.10g}\t{tol:.3g}\tsaturated q~ (A = L_x W) at theta = {theta_tag(t)}, {rule} (see header)")
    print(f"theta_highest_dead\t{preset} run\t{highest_dead:.6g}\t{step:.3g}\tthe highest sweep theta where saltation stopped; "
          f"one sweep step of tolerance: the jump is metastable")


if __name__ == "__main__":
    main()
