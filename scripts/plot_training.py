#!/usr/bin/python3
"""Plot a cemrl_train progress.csv as learning curves (PNG).

usage: plot_training.py RUN_DIR/progress.csv [--out curve.png] [--reference NAME]

Return with task switches inside evaluation episodes and without, against environment
steps, with the released CEMRL results (docs/results.md) as reference points; and the
velocity-tracking error, ELBO terms and SAC temperature.
"""
import argparse
import csv
import math
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Released CEMRL results, median of 3 seeds: (env steps, return).
REFERENCE = {
    "cheetah-stationary-vel": [(0.2e6, -39.0), (1e6, -22.7), (2e6, -19.0)],
    "cheetah-non-stationary-vel": [(0.2e6, -352.0), (1e6, -148.0), (4.9e6, -78.0)],
    "cheetah-stationary-dir": [(0.1e6, 1143.0), (1e6, 1857.0)],
    "cheetah-non-stationary-dir": [(0.1e6, 2471.0), (1e6, 3324.0), (1.6e6, 3388.0)],
}


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no epochs logged yet")
    return rows


def column(rows, name):
    out = []
    for r in rows:
        try:
            out.append(float(r[name]))
        except (KeyError, ValueError):
            out.append(math.nan)
    return out


def finite(xs, ys):
    """The (x, y) pairs whose y is a number: runs with eval.every > 1 log NaN in the
    epochs between evaluations, and a line through NaN draws nothing."""
    pairs = [(x, y) for x, y in zip(xs, ys) if not math.isnan(y)]
    return [x for x, _ in pairs], [y for _, y in pairs]


def plot_reference(ax, name, unit=1e6, max_steps=math.inf,
                   label="released CEMRL (no switches)"):
    """The released CEMRL returns of environment `name` as stars, steps divided by unit."""
    ref = [(s, r) for s, r in REFERENCE[name] if s <= max_steps]
    ax.plot([s / unit for s, _ in ref], [r for _, r in ref], "k*", ms=10, label=label)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("--out", default=None, help="PNG path (default: next to the CSV)")
    ap.add_argument("--reference", choices=sorted(REFERENCE), default=None,
                    help="draw the released CEMRL returns of this environment")
    ap.add_argument("--title", default=None)
    args = ap.parse_args()
    rows = read(args.csv)
    steps = [s / 1e6 for s in column(rows, "env_steps")]
    hours = [t / 3600 for t in column(rows, "wall_time_s")]

    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    ax = axes[0][0]
    ax.plot(*finite(steps, column(rows, "eval_return_switch")), "o-", ms=3,
            label="eval, task switches")
    ax.plot(*finite(steps, column(rows, "eval_return_fixed")), "s-", ms=3,
            label="eval, task fixed")
    ax.plot(steps, column(rows, "collect_return"), ":", label="collection (stochastic)")
    if args.reference:
        plot_reference(ax, args.reference)
    ax.set_xlabel("environment steps (M)")
    ax.set_ylabel("mean episode return")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    ax.set_title(f"{steps[-1]:.3f} M steps in {hours[-1]:.2f} h of wall time", fontsize=9)

    ax = axes[0][1]
    vel_switch = column(rows, "eval_velocity_error_switch")
    if all(math.isnan(v) for v in vel_switch):
        # Direction and other non-velocity tasks: there is no goal velocity to track.
        ax.text(0.5, 0.5, "no goal-velocity tasks:\nno velocity error", ha="center",
                va="center", transform=ax.transAxes)
        ax.set_axis_off()
    else:
        ax.plot(*finite(steps, vel_switch), "o-", ms=3, label="|v - v_goal|, switches")
        ax.plot(*finite(steps, column(rows, "eval_velocity_error_fixed")), "s-", ms=3,
                label="|v - v_goal|, fixed")
        ax.set_ylabel("m/s after settling")
        ax2 = ax.twinx()
        ax2.plot(*finite(steps, column(rows, "eval_settle_ticks_switch")), "r--",
                 label="ticks to 0.3 m/s")
        ax2.set_ylabel("ticks", color="r")
        ax.set_xlabel("environment steps (M)")
        ax.legend(fontsize=8, loc="upper right")
        ax.grid(alpha=0.3)

    ax = axes[1][0]
    for name in ("elbo_validation", "state_loss", "reward_loss"):
        ax.plot(steps, column(rows, name), label=name)
    ax.set_yscale("log")
    ax.set_xlabel("environment steps (M)")
    ax.set_ylabel("reconstruction")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)

    ax = axes[1][1]
    ax.plot(steps, column(rows, "alpha"), label="alpha")
    ax.plot(steps, column(rows, "q1_loss"), label="Q1 loss")
    ax.set_yscale("log")
    ax.set_xlabel("environment steps (M)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)

    fig.suptitle(args.title or args.csv)
    fig.tight_layout()
    out = args.out or args.csv.rsplit(".", 1)[0] + ".png"
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
