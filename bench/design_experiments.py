#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The inverse-design experiments of docs/RESULTS.md, run through the luxplan CLI.

Usage: bench/design_experiments.py [--luxplan PATH] [--seeds N] [--only NAME ...] [--out DIR]

Each experiment runs `luxplan design` once per seed (after one run that fills the operator
cache, so the times below are the design's; the operator's own time is reported separately),
and prints a table of the median, min and max of the normalised illumination difference, the
time per stage and the number of lights, then one JSON line with everything.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
APARTMENT = os.path.join(ROOT, "data/apartment/apartment.luxplan.json")
APARTMENT_LAYOUT = os.path.join(ROOT, "data/apartment/apartment.luminaires.json")
APARTMENT_SAME_TYPE = os.path.join(ROOT, "data/apartment/apartment.same-type.luminaires.json")
STUDIO = os.path.join(ROOT, "data/studio/studio.luxplan.json")
STUDIO_PAINT = os.path.join(ROOT, "data/studio/studio.paint.json")
OFFICE = os.path.join(ROOT, "data/office_floor/office_floor.luxplan.json")
OFFICE_LUMINAIRE = os.path.join(ROOT, "data/photometry/sample_01.ldt")

# name: (arguments, what the paper reports)
EXPERIMENTS = {
    "1-correctness-10": (
        [APARTMENT, "--goal-from", APARTMENT_LAYOUT, "--lights", "10", "--mount", "free"],
        "paper: 4.3 % in 40 s"),
    "1-correctness-10-same-type": (
        [APARTMENT, "--goal-from", APARTMENT_SAME_TYPE, "--lights", "10", "--mount", "free"],
        "paper: 4.3 % in 40 s (goal and design with one luminaire type)"),
    "1-correctness-10-same-type-random-sa": (
        [APARTMENT, "--goal-from", APARTMENT_SAME_TYPE, "--lights", "10", "--mount", "free", "--method", "random-sa"],
        "baseline: random mutation"),
    "1-correctness-10-random-sa": (
        [APARTMENT, "--goal-from", APARTMENT_LAYOUT, "--lights", "10", "--mount", "free", "--method", "random-sa"],
        "baseline: random mutation"),
    "2-robustness-8": (
        [APARTMENT, "--goal-from", APARTMENT_LAYOUT, "--lights", "8", "--mount", "free"],
        "paper: 12 % (Lin et al. 2013: 36.7 %)"),
    "2-robustness-8-uniform": (
        [APARTMENT, "--goal-from", APARTMENT_LAYOUT, "--lights", "8", "--mount", "free", "--method", "uniform"],
        "baseline: uniform array per room"),
    "2-robustness-8-same-type": (
        [APARTMENT, "--goal-from", APARTMENT_SAME_TYPE, "--lights", "8", "--mount", "free"],
        "paper: 12 % (Lin et al. 2013: 36.7 %)"),
    "1-correctness-10-same-type-lin2013": (
        [APARTMENT, "--goal-from", APARTMENT_SAME_TYPE, "--lights", "10", "--mount", "free", "--method", "lin2013"],
        "baseline: Lin et al. 2013"),
    "2-robustness-8-same-type-lin2013": (
        [APARTMENT, "--goal-from", APARTMENT_SAME_TYPE, "--lights", "8", "--mount", "free", "--method", "lin2013"],
        "baseline: Lin et al. 2013 (paper: 36.7 %)"),
    "3-studio-2-painted-lin2013": (
        [STUDIO, "--goal-paint", STUDIO_PAINT, "--lights", "2", "--mount", "free", "--method", "lin2013"],
        "baseline: Lin et al. 2013 (paper: 44.5 %)"),
    "2-robustness-8-same-type-uniform": (
        [APARTMENT, "--goal-from", APARTMENT_SAME_TYPE, "--lights", "8", "--mount", "free", "--method", "uniform"],
        "baseline: uniform array per room"),
    "3-studio-2-painted": (
        [STUDIO, "--goal-paint", STUDIO_PAINT, "--lights", "2", "--mount", "free"],
        "paper: 24.8 % (Lin et al. 2013: 44.5 %)"),
    "3-studio-2-painted-uniform": (
        [STUDIO, "--goal-paint", STUDIO_PAINT, "--lights", "2", "--mount", "free", "--method", "uniform"],
        "baseline: uniform array per room"),
    "5-targets-apartment-auto": (
        [APARTMENT, "--targets", "rooms", "--lights", "auto"],
        "per-room EN 12464-1 targets, ceiling mount"),
    "5-targets-apartment-uniform-auto": (
        [APARTMENT, "--targets", "rooms", "--lights", "auto", "--method", "uniform"],
        "baseline: uniform array per room"),
    "5-targets-office-auto": (
        [OFFICE, "--targets", "rooms", "--lights", "auto", "--photometry", OFFICE_LUMINAIRE],
        "per-room EN 12464-1 targets (walls and ceilings too), ceiling mount, 26 rooms"),
    "5-targets-office-uniform-auto": (
        [OFFICE, "--targets", "rooms", "--lights", "auto", "--photometry", OFFICE_LUMINAIRE, "--method", "uniform"],
        "baseline: uniform array per room"),
}


def run_design(luxplan, args, seed, out_dir, name, cache):
    result = os.path.join(out_dir, f"{name}-seed{seed}.json")
    curve = os.path.join(out_dir, f"{name}-seed{seed}.curve.csv")
    command = [luxplan, "design", *args, "--seed", str(seed), "--json", result, "--curve", curve,
               "--cache", cache, "--quiet"]
    start = time.monotonic()
    done = subprocess.run(command, capture_output=True, text=True)
    wall = time.monotonic() - start
    # 3: the design finished and wrote its outputs, but some room fails (a result, not an error).
    if done.returncode not in (0, 3):
        sys.exit(f"{' '.join(command)} failed ({done.returncode}):\n{done.stderr}")
    with open(result) as f:
        doc = json.load(f)
    doc["wall_s"] = wall
    return doc


def summary(values):
    return {"median": statistics.median(values), "min": min(values), "max": max(values)}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--luxplan", default=os.path.join(ROOT, "build/release/src/cli/luxplan"))
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--only", nargs="*", default=None)
    parser.add_argument("--out", default=None, help="directory for the JSON results and curves")
    options = parser.parse_args()
    out_dir = options.out or tempfile.mkdtemp(prefix="luxplan-design-")
    os.makedirs(out_dir, exist_ok=True)
    cache = os.path.join(out_dir, "cache")
    rows = []
    for name, (args, paper) in EXPERIMENTS.items():
        if options.only and not any(name.startswith(o) for o in options.only):
            continue
        warm = run_design(options.luxplan, args, 0, out_dir, name + "-warmup", cache)
        runs = [run_design(options.luxplan, args, seed, out_dir, name, cache) for seed in range(1, options.seeds + 1)]
        row = {
            "experiment": name,
            "paper": paper,
            "seeds": options.seeds,
            "operator_s_first_run": warm["seconds"]["operator"],
            "normalized_error": summary([r["normalized_error"] for r in runs]),
            "normalized_error_operator": summary([r["normalized_error_operator"] for r in runs]),
            "lights": summary([r["lights"] for r in runs]),
            "installed_power_w": summary([r["installed_power_w"] for r in runs]),
            "rooms_passing": summary([r["rooms_passing"] for r in runs]),
            "coarse_s": summary([r["seconds"]["coarse"] for r in runs]),
            "refinement_s": summary([r["seconds"]["refinement"] for r in runs]),
            "index_s": summary([r["seconds"]["index"] for r in runs]),
            "total_s_cached_operator": summary([r["seconds"]["total"] for r in runs]),
        }
        rows.append(row)
        print(f"{name}: error {100 * row['normalized_error']['median']:.2f} % "
              f"[{100 * row['normalized_error']['min']:.2f}, {100 * row['normalized_error']['max']:.2f}], "
              f"lights {row['lights']['median']:.0f}, power {row['installed_power_w']['median']:.0f} W, "
              f"rooms passing {row['rooms_passing']['median']:.0f}, coarse {row['coarse_s']['median']:.2f} s, "
              f"refinement {row['refinement_s']['median']:.2f} s, total {row['total_s_cached_operator']['median']:.2f} s "
              f"(operator first run {row['operator_s_first_run']:.1f} s) — {paper}", flush=True)
    print(json.dumps({"benchmark": "design_experiments", "out": out_dir, "rows": rows}))


if __name__ == "__main__":
    main()
