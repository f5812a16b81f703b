#!/usr/bin/env python3
"""Writes a case's regression reference for a preset from several runs of it (different seeds).

Usage: regression_reference.py CASE PRESET "PROVENANCE" --key REGEX [--key REGEX ...]
           [--floor KEY=VALUE ...] RESULTS_DIR [RESULTS_DIR ...] > reference/CASE/PRESET.tsv
RESULTS_DIR: a directory holding the results.tsv of one run of the preset (e.g. --set
scene.seed=S bed.seed=S).

Our own numbers, not the thesis'. For every quantity matching one of the --key patterns and finite
in every run: with three runs or more, the value is their mean and the tolerance the 99.73% ("3
sigma") prediction interval of one new run, t x s x sqrt(1 + 1/N), with s the runs' standard
deviation and t Student's quantile for N - 1 degrees of freedom (19.2 for N = 3, 4.9 for 7, 3 as
N grows; between tabulated dof, the smaller dof's larger t): s from a few runs is itself
uncertain, and with 3 x s three ci seeds that happened to agree within 1.5% set a gate that the
next realisation missed by 6%. At least 5% of the value, and
at least its --floor (e.g. one sweep step for a bracket of the jump, which moves by whole steps).
With fewer runs there is no measured spread: the tolerance is the larger of 5% and 4.2 x the
quantity's own <name>_error / <name with "q_" -> "q_error_"> when the results give one (3
sigma if sigma were 1.4 standard errors, as the 2D case's paper-scale trade table measured), else
10%. A change of summation order alone gives another chaotic realisation of the same statistics and
stays inside; a change of the physics moves the numbers by more.
"""
import math
import re
import statistics
import sys


# Student's t at 0.99865 (two-sided 99.73%) by degrees of freedom (gsl_cdf_tdist_Pinv); 3.0 beyond.
T_99_73 = {2: 19.206, 3: 9.219, 4: 6.620, 5: 5.507, 6: 4.904, 7: 4.530, 8: 4.277, 9: 4.094, 10: 3.957,
           15: 3.584, 20: 3.420, 30: 3.273}


def t_quantile(dof):
    known = [d for d in sorted(T_99_73) if d <= dof]
    return T_99_73[known[-1]] if dof <= 30 else 3.0


def read_values(directory):
    values = {}
    with open(f"{directory}/results.tsv") as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            key, value = line.rstrip("\n").split("\t")[:2]
            values[key] = float(value)
    return values


def error_of(values, key):
    # <key>_error, or "_error" put in before one of the key's suffixes, as the cases name them:
    # flux_factor_e0.7 -> flux_factor_error_e0.7, q_kg_m_s_theta_0.1 -> q_error_kg_m_s_theta_0.1
    cuts = [i for i, c in enumerate(key) if c == "_"]
    for name in [key + "_error"] + [key[:i] + "_error" + key[i:] for i in cuts]:
        if name != key and name in values and math.isfinite(values[name]):
            return values[name]
    return None


def main():
    args = sys.argv[1:]
    if len(args) < 4:
        sys.exit(__doc__)
    case, preset, provenance = args[:3]
    patterns, floors, dirs = [], {}, []
    rest = iter(args[3:])
    for a in rest:
        if a == "--key":
            patterns.append(re.compile(next(rest)))
        elif a == "--floor":
            k, v = next(rest).split("=")
            floors[k] = float(v)
        else:
            dirs.append(a)
    if not patterns or not dirs:
        sys.exit(__doc__)
    runs = [read_values(d) for d in dirs]
    n = len(runs)
    keys = sorted(k for k in runs[0] if any(p.search(k) for p in patterns)
                  and all(k in r and math.isfinite(r[k]) for r in runs))
    if not keys:
        sys.exit("regression_reference.py: no quantity matches the --key patterns in every run")
    print(f"# Regression reference of {case}, preset {preset}: our own numbers, not the thesis'.")
    print(f"# Provenance: {provenance}")
    print(f"# Written by cases/common/regression_reference.py from {n} run(s) of the preset; its docstring states")
    print("# the tolerance rule: with three runs or more Student's t (99.73%, N - 1 dof) x the seed spread x")
    print("# sqrt(1 + 1/N), at least 5% and the floor given; with fewer, 4.2 x the quantity's own error, at least 5%.")
    print("# quantity\tsource\tvalue\ttolerance\twhy")
    for k in keys:
        xs = [r[k] for r in runs]
        floor = floors.get(k, 0.0)
        if n >= 3:
            v, s = statistics.mean(xs), statistics.stdev(xs)
            t = t_quantile(n - 1)
            spread = t * s * math.sqrt(1.0 + 1.0 / n)
            tol = max(0.05 * abs(v), spread, floor)
            rule = (f"t = {t:.3g} x seed spread {s:.2g} x sqrt(1 + 1/{n})" if tol == spread else
                    ("the floor" if tol == floor else f"5% (t x seed spread {s:.2g} is less)"))
            why = f"mean of {n} runs (from {min(xs):.6g} to {max(xs):.6g}); {rule}"
        else:
            v = xs[0]
            e = error_of(runs[0], k)
            tol = max(0.05 * abs(v), 4.2 * e if e is not None else 0.10 * abs(v), floor)
            why = "one run; " + (f"4.2 x its error {e:.2g}" if e is not None and tol == 4.2 * e else "5%, 10% or the floor")
        print(f"{k}\t{preset} run\t{v:.10g}\t{tol:.3g}\t{why}")


if __name__ == "__main__":
    main()
