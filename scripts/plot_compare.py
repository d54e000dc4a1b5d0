#!/usr/bin/python3
"""Plot the evaluation returns of several cemrl_train runs against env steps (PNG).

usage: plot_compare.py A/progress.csv B/progress.csv ... --label A --label B
                       [--out compare.png] [--reference NAME] [--max-steps N] [--collect]
                       [--switch]

Per run: the per-epoch evaluation with the task fixed per episode (zero-shot, the
CEMRL protocol) and, for pearl-mode runs, the few-shot return (PEARL's protocol: the
last of a task's episodes, posterior from the earlier ones); with --collect also the
mean return of the epoch's collection episodes (the stochastic policy on training tasks),
which shows where the deterministic policy falls behind the one it was trained as; the
released CEMRL results as reference points. With --switch a second panel shows the
evaluation with task switches inside the episodes, where a run whose belief does not
follow the task falls behind even when its fixed-task return is high.
"""
import argparse
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Its own folder first: catkin's devel-space relay (rosrun in a devel space) runs this
# file from devel/lib/cemrl_ros, where its sibling modules are not.
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_training import REFERENCE, column, finite, plot_reference, read  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv", nargs="+")
    ap.add_argument("--label", action="append", default=[],
                    help="one per CSV, in order (default: the CSV path)")
    ap.add_argument("--out", default="compare.png")
    ap.add_argument("--reference", choices=sorted(REFERENCE), default=None)
    ap.add_argument("--max-steps", type=float, default=math.inf,
                    help="leave out epochs past this many env steps")
    ap.add_argument("--title", default=None)
    ap.add_argument("--collect", action="store_true",
                    help="also draw the collection return (stochastic policy), dotted")
    ap.add_argument("--switch", action="store_true",
                    help="second panel: the evaluation with task switches inside episodes")
    args = ap.parse_args()
    if args.label and len(args.label) != len(args.csv):
        ap.error(f"{len(args.label)} labels for {len(args.csv)} CSVs")
    labels = args.label or args.csv

    fig, axes = plt.subplots(1, 2 if args.switch else 1, figsize=(15 if args.switch else 8, 5),
                             squeeze=False)
    ax = axes[0, 0]
    for path, label in zip(args.csv, labels):
        rows = [r for r in read(path) if float(r["env_steps"]) <= args.max_steps]
        steps = [s / 1e3 for s in column(rows, "env_steps")]
        line, = ax.plot(*finite(steps, column(rows, "eval_return_fixed")), "o-", ms=3,
                        label=f"{label}: zero-shot, task fixed")
        if args.switch:
            axes[0, 1].plot(*finite(steps, column(rows, "eval_return_switch")), "o-", ms=3,
                            color=line.get_color(), label=f"{label}: task switches")
        if args.collect:
            ax.plot(steps, column(rows, "collect_return"), ":", color=line.get_color(),
                    label=f"{label}: collection (stochastic policy)")
        few = column(rows, "eval_return_few_shot")
        if not all(math.isnan(v) for v in few):
            ax.plot(*finite(steps, few), "--", color=line.get_color(),
                    label=f"{label}: few-shot (PEARL protocol)")
    if args.reference:
        plot_reference(ax, args.reference, unit=1e3, max_steps=args.max_steps,
                       label="released CEMRL")
    ax.set_ylabel("mean episode return (5 test episodes per epoch)")
    ax.set_title(args.title or "evaluation return against env steps")
    if args.switch:
        axes[0, 1].set_ylabel("mean episode return, task switches inside episodes")
        axes[0, 1].set_title("with task switches (no released figure)")
    for a in axes[0]:
        a.set_xlabel("environment steps (k)")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(args.out)


if __name__ == "__main__":
    main()
