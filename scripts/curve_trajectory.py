#!/usr/bin/env python3
"""How one configuration of a sweep moves over its iterations, from its runs' progress.csv files:
per chosen iteration, the mean over seeds (and min, max) of each chosen column, and per seed the
iteration of its peak. For reading a curve's shape (a collapse, a dip) off the committed runs.

  /usr/bin/python3 scripts/curve_trajectory.py docs/results/fig1b/sweep SR-CartPole__thor__k10 \
      --columns rollout/ep_reward_mean,rollout/ep_len_mean --iterations 0,5,10,20,50,100,199
"""
import argparse
import csv
import pathlib
import statistics
import sys


def read_runs(sweep, prefix):
    """{seed: {column: [values by iteration]}} for the finished runs named PREFIX__s<seed>."""
    runs = {}
    for run in sorted((pathlib.Path(sweep) / "runs").glob(prefix + "__s*")):
        if not (run / "summary.json").is_file():
            continue  # unfinished: its progress.csv stops early
        seed = int(run.name.rsplit("__s", 1)[1])
        with open(run / "progress.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        runs[seed] = {key: [float(row[key]) for row in rows] for key in rows[0]}
    return runs


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweep", help="a sweep directory (holding runs/)")
    parser.add_argument("configuration", help="the run directories' name before __s<seed>, e.g. SR-CartPole__thor__k10")
    parser.add_argument("--columns", default="rollout/ep_reward_mean")
    parser.add_argument("--iterations", default="0,5,10,20,50,100,150,199")
    args = parser.parse_args()
    runs = read_runs(args.sweep, args.configuration)
    if not runs:
        sys.exit(f"curve_trajectory: no finished runs {args.configuration}__s* under {args.sweep}/runs")
    columns = args.columns.split(",")
    iterations = [int(i) for i in args.iterations.split(",")]
    for column in columns:
        missing = [seed for seed, run in runs.items() if column not in run]
        if missing:
            sys.exit(f"curve_trajectory: column '{column}' is not in the progress.csv of seed {missing[0]}")
    length = min(len(run[columns[0]]) for run in runs.values())
    if max(iterations) >= length:
        sys.exit(f"curve_trajectory: iteration {max(iterations)} is past the runs' {length} iterations")
    print(f"{args.configuration}: {len(runs)} seeds ({', '.join(map(str, sorted(runs)))})\n")
    print("| iteration | " + " | ".join(f"{c} mean [min, max]" for c in columns) + " |")
    print("|---|" + "---|" * len(columns))
    for i in iterations:
        cells = []
        for c in columns:
            values = [run[c][i] for run in runs.values()]
            cells.append(f"{statistics.fmean(values):.3g} [{min(values):.3g}, {max(values):.3g}]")
        print(f"| {i} | " + " | ".join(cells) + " |")
    first = columns[0]
    peaks = {seed: max(range(length), key=lambda i: run[first][i]) for seed, run in runs.items()}
    print(f"\npeak of {first} per seed (iteration: value, then the last iteration's value):")
    for seed in sorted(runs):
        values = runs[seed][first]
        print(f"  seed {seed}: {peaks[seed]}: {values[peaks[seed]]:.3g}, last {values[length - 1]:.3g}")


if __name__ == "__main__":
    main()
