#!/usr/bin/python3
"""Learning-curve figures over training seeds, from their progress.csv files.

usage: seed_curves.py --reference NAME [--until STEPS] [--epoch-seconds S] PROGRESS.csv ...

For the per-epoch evaluation columns eval_return_fixed (task fixed per episode) and
eval_return_switch (task changes inside episodes) of runs of one config on several
training seeds: per released CEMRL figure of NAME (scripts/plot_training.py's
REFERENCE), each seed's first env step whose return reaches it, and where the median
curve over the seeds (the median at each env step that every run logged) first reaches
it; then the median curve's last value and the seeds' range there. Learning-curve claims
("passes the released X at N steps") should come from the median curve: one seed's first
crossing of a few-episode evaluation is a lucky epoch as often as not. The per-epoch
evaluation is cemrl_train's (eval.episodes test episodes, the same seeds every epoch).
Last, each seed's mean over its last --last (10) common epochs and their median: one
epoch's 5-episode evaluation moves by tens of percent. --until STEPS reads each run only up to that many env steps (to set runs of different
lengths side by side at the same budget). --epoch-seconds S also gives each crossing of
the median curve as a wall clock, at S seconds an epoch (an epoch's time measured apart,
e.g. by bench/epoch_profile.sh on an idle machine: the runs' own wall_time_s depends on
what shared the machine with them).
"""
import argparse
import csv
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
COLUMNS = [("eval_return_fixed", "task fixed per episode"),
           ("eval_return_switch", "task changes inside episodes")]


def load(path):
    """env steps -> row of a progress.csv."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no epochs logged")
    return {int(float(r["env_steps"])): r for r in rows}


def value(row, column):
    try:
        v = float(row[column])
    except (KeyError, ValueError):
        return math.nan
    return v


def steps_k(steps):
    return "never" if steps is None else f"{steps / 1e3:g}k"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reference", required=True, help="a key of plot_training.REFERENCE")
    ap.add_argument("--until", type=float, default=math.inf,
                    help="read each run up to this many env steps")
    ap.add_argument("--epoch-seconds", type=float, default=None,
                    help="seconds an epoch, to give the median curve's crossings as time")
    ap.add_argument("--last", type=int, default=10,
                    help="epochs of each seed's closing mean (less noisy than one epoch)")
    ap.add_argument("csv", nargs="+")
    args = ap.parse_args()
    # Imported here: plot_training pulls in matplotlib, which --help does not need.
    import plot_training  # noqa: E402
    if args.reference not in plot_training.REFERENCE:
        sys.exit(f"unknown reference '{args.reference}' (known: "
                 f"{', '.join(sorted(plot_training.REFERENCE))})")
    reference = plot_training.REFERENCE[args.reference]
    runs = [{s: r for s, r in load(p).items() if s <= args.until} for p in args.csv]
    if not all(runs):
        sys.exit(f"a run has no epoch up to {args.until:g} env steps")
    common = sorted(set.intersection(*(set(r) for r in runs)))
    print(f"{len(runs)} training seeds: {' '.join(os.path.basename(p) for p in args.csv)}")
    print(f"per-epoch evaluation, {len(common)} env-step values every run logged, last "
          f"{steps_k(common[-1])}; released CEMRL {args.reference} (median of 3 seeds): "
          + ", ".join(f"{r:.1f} at {steps_k(s)}" for s, r in reference))
    for column, label in COLUMNS:
        median = []
        for s in common:
            vals = [value(r[s], column) for r in runs]
            if all(math.isfinite(v) for v in vals):
                median.append((s, statistics.median(vals), min(vals), max(vals)))
        if not median:
            print(f"{column} ({label}): no epoch evaluated in every run")
            continue
        print(f"{column} ({label}):")
        for s_ref, r_ref in reference:
            firsts = []
            for r in runs:
                firsts.append(next((s for s in sorted(r) if value(r[s], column) >= r_ref), None))
            med_first = next((s for s, m, _, _ in median if m >= r_ref), None)
            when = ""
            if args.epoch_seconds and med_first is not None:
                epoch = int(runs[0][med_first]["epoch"])
                when = (f" (epoch {epoch}: {epoch * args.epoch_seconds / 60:.1f} min at "
                        f"{args.epoch_seconds:g} s an epoch)")
            print(f"  reaches {r_ref:.1f} (released at {steps_k(s_ref)}): median curve "
                  f"{steps_k(med_first)}{when}; per seed " + ", ".join(steps_k(f) for f in firsts))
        s, m, lo, hi = median[-1]
        best = max(median, key=lambda t: t[1])
        print(f"  median curve at {steps_k(s)}: {m:.1f} (seeds {lo:.1f} to {hi:.1f}); its best "
              f"{best[1]:.1f} at {steps_k(best[0])}")
        tail = common[-args.last:]
        means = [statistics.mean(value(r[t], column) for t in tail) for r in runs]
        print(f"  mean of the last {len(tail)} epochs ({steps_k(tail[0])}-{steps_k(tail[-1])}): "
              f"median {statistics.median(means):.1f}; per seed "
              + ", ".join(f"{v:.1f}" for v in means))
    return 0


if __name__ == "__main__":
    sys.exit(main())
