#!/usr/bin/python3
"""Plot the task encoding z against the true task from cemrl_eval --trace CSVs (PNG).

usage: plot_encoding.py TRACE.csv [TRACE2.csv ...] [--out-prefix PREFIX] [--settle N] [--title T]

Like CEMRL's Fig. 6/9: per true task value the mean z0 of the settled ticks (the first
--settle ticks after each episode start and each task change are dropped, the belief is
still moving there), with the belief's own spread (mean sqrt(z0_var)) and, lighter, the
spread of the per-tick means. With several classes a second panel stacks the mean class
probabilities per task. Prints greppable `key value` lines: tasks, settled_ticks,
spearman_rho, spearman_rho_ticks and, with several classes, class_accuracy and
class_separation. Writes PREFIX_encoding.png (PREFIX: first trace without .csv).

For task changes inside episodes it also prints how the belief gets to its new level,
per direction of the change (up: task_param rises): changes_up/_down (changes whose
segment outlasts --settle), then _level_ticks_median/_max and _level_never: with one
class, the first tick with z0 within 10 % of the goals' z scale (the span of the per-task
means) of the segment's settled mean, and _off_scale_share / _off_scale_ticks_median/_max,
the ticks before it with z0 outside that span widened by 5 % (a belief that leaves the
scale of the goals on its way); with several classes, the first tick whose most likely
class is the segment's settled majority class (z0 belongs to different classes there).
"""
import argparse
import os
import re
import sys

import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Its own folder first: catkin's devel-space relay (rosrun in a devel space) runs this
# file from devel/lib/cemrl_ros, where its sibling modules are not.
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rank_correlation import spearman  # noqa: E402
from trace_csv import read_rows  # noqa: E402

REQUIRED = ["episode", "task_param", "most_likely_class", "z0", "z0_var"]


def fail(msg):
    print(f"plot_encoding.py: {msg}", file=sys.stderr)
    sys.exit(2)


def read(path, pcols):
    """Rows of one trace as floats; pcols from the first file so all files agree."""
    header, rows = read_rows(path, REQUIRED, fail)
    if pcols is None:
        # p0, p1, ... in class order; cemrl_eval writes one per encoder class.
        pcols = sorted((h for h in header if re.fullmatch(r"p\d+", h)), key=lambda h: int(h[1:]))
    missing = [c for c in pcols if c not in header]
    if missing:
        fail(f"{path}: missing column(s) {', '.join(missing)}")
    idx = [header.index(c) for c in REQUIRED + pcols]
    data = []
    for n, r in enumerate(rows, start=2):
        try:
            data.append([float(r[i]) for i in idx])
        except ValueError:
            fail(f"{path}:{n}: non-numeric value")
    if not data:
        fail(f"{path}: no ticks after the header")
    return np.array(data), pcols


def settled_mask(episode, task, settle):
    """True from the settle-th tick on after every episode start and every task change."""
    mask = np.zeros(len(task), dtype=bool)
    since = 0
    for i in range(len(task)):
        if i == 0 or episode[i] != episode[i - 1] or task[i] != task[i - 1]:
            since = 0
        mask[i] = since >= settle
        since += 1
    return mask


def change_response(episode, task, z, cls, settle, lo, hi):
    """Per change inside an episode: (direction, ticks to its level, ticks off the scale).

    cls None: z's level; else the class's (ticks off the scale None). None for the ticks
    to its level when the belief never gets there within the segment."""
    width = hi - lo
    near, margin = 0.10 * width, 0.05 * width
    # Segment starts: every episode start and every task change, then the end.
    cuts = np.flatnonzero((episode[1:] != episode[:-1]) | (task[1:] != task[:-1])) + 1
    bounds = np.concatenate(([0], cuts, [len(task)]))
    out = []
    for i, end in zip(bounds[:-1], bounds[1:]):
        if i == 0 or episode[i] != episode[i - 1]:
            continue  # an episode start, no change
        if end - i <= settle:
            continue  # too short to have a settled level
        way = "up" if task[i] > task[i - 1] else "down"
        if cls is not None:
            seg = cls[i:end]
            hit = np.flatnonzero(seg == np.bincount(seg[settle:]).argmax())
            out.append((way, int(hit[0]) if len(hit) else None, None))
            continue
        seg = z[i:end]
        hit = np.flatnonzero(np.abs(seg - seg[settle:].mean()) <= near)
        reach = int(hit[0]) if len(hit) else None
        before = seg[:reach if reach is not None else len(seg)]
        off = int(np.sum((before < lo - margin) | (before > hi + margin)))
        out.append((way, reach, off))
    return out


def print_change_response(changes):
    for way in ("up", "down"):
        mine = [c for c in changes if c[0] == way]
        print(f"changes_{way} {len(mine)}")
        if not mine:
            continue
        reached = [c[1] for c in mine if c[1] is not None]
        if reached:
            print(f"changes_{way}_level_ticks_median {np.median(reached):g}")
            print(f"changes_{way}_level_ticks_max {max(reached)}")
        print(f"changes_{way}_level_never {len(mine) - len(reached)}")
        off = [c[2] for c in mine if c[2] is not None]
        if not off:
            continue
        print(f"changes_{way}_off_scale_share {np.mean([o > 0 for o in off]):.3f}")
        print(f"changes_{way}_off_scale_ticks_median {np.median(off):g}")
        print(f"changes_{way}_off_scale_ticks_max {max(off)}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("traces", nargs="+", help="CSV files from cemrl_eval --trace")
    ap.add_argument("--out-prefix", help="output prefix (default: first trace without .csv)")
    ap.add_argument("--settle", type=int, default=20,
                    help="ticks dropped after each episode start and task change (default 20)")
    ap.add_argument("--title", help="figure title")
    args = ap.parse_args()
    if args.settle < 0:
        fail("--settle must be >= 0")

    parts, masks, pcols = [], [], None
    for path in args.traces:
        d, pcols = read(path, pcols)
        # The mask restarts per file, so equal episode numbers in two files never merge.
        masks.append(settled_mask(d[:, 0], d[:, 1], args.settle))
        parts.append(d)
    d = np.concatenate(parts)[np.concatenate(masks)]
    if len(d) == 0:
        fail(f"no settled ticks: every task segment is shorter than --settle {args.settle}")
    task, cls, z, zstd = d[:, 1], d[:, 2].astype(int), d[:, 3], np.sqrt(np.clip(d[:, 4], 0, None))
    probs = d[:, 5:]
    tasks = np.unique(task)
    sel = [task == t for t in tasks]
    zmean = np.array([z[s].mean() for s in sel])
    zbelief = np.array([zstd[s].mean() for s in sel])
    zticks = np.array([z[s].std() for s in sel])

    print(f"tasks {len(tasks)}")
    print(f"settled_ticks {len(d)}")
    rho, rho_ticks = spearman(tasks, zmean), spearman(task, z)
    print(f"spearman_rho {rho:.4f}")
    print(f"spearman_rho_ticks {rho_ticks:.4f}")
    several = len(pcols) > 1
    if several:
        # Majority class per task value: the class that task is "encoded as".
        major = np.array([np.bincount(cls[s]).argmax() for s in sel])
        hits = sum(int((cls[s] == m).sum()) for s, m in zip(sel, major))
        print(f"class_accuracy {hits / len(d):.4f}")
        # A task is separated when no other task value shares its majority class.
        unique = [np.sum(major == m) == 1 for m in major]
        print(f"class_separation {np.mean(unique):.4f}")
    if len(tasks) > 1:
        changes = []
        for r in parts:  # per file, like the mask
            changes += change_response(r[:, 0], r[:, 1], r[:, 3],
                                       r[:, 2].astype(int) if several else None,
                                       args.settle, zmean.min(), zmean.max())
        if changes:
            print_change_response(changes)

    fig, axes = plt.subplots(1, 2 if several else 1, figsize=(11 if several else 6.5, 4.5),
                             squeeze=False)
    ax = axes[0, 0]
    ax.errorbar(tasks, zmean, yerr=zticks, fmt="none", ecolor="tab:blue", alpha=0.3,
                elinewidth=6, label="std of per-tick z0 over ticks")
    ax.errorbar(tasks, zmean, yerr=zbelief, fmt="o-", color="tab:blue", capsize=4,
                label="mean z0 ± mean belief std sqrt(z0_var)")
    ax.set_xlabel("true task (task_param)")
    ax.set_ylabel("z0 (task code of most likely class)")
    rho_txt = f"{rho:.3f}" if np.isfinite(rho) else "n/a"
    ax.set_title(f"encoding vs task: Spearman rho {rho_txt} "
                 f"(ticks {rho_ticks:.3f}), {len(d)} settled ticks", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    if several:
        ax = axes[0, 1]
        pos = np.arange(len(tasks))
        bottom = np.zeros(len(tasks))
        for k, name in enumerate(pcols):
            m = np.array([probs[s, k].mean() for s in sel])
            ax.bar(pos, m, bottom=bottom, label=f"class {name[1:]}")
            bottom += m
        ax.set_xticks(pos)
        ax.set_xticklabels([f"{t:g}" for t in tasks], rotation=45 if len(tasks) > 8 else 0)
        ax.set_xlabel("true task (task_param)")
        ax.set_ylabel("mean class probability")
        ax.set_ylim(0, 1.05)
        ax.set_title("class probabilities per task", fontsize=9)
        ax.legend(fontsize=8)
    if args.title:
        fig.suptitle(args.title)
    fig.tight_layout()
    prefix = args.out_prefix or re.sub(r"\.csv$", "", args.traces[0])
    out = f"{prefix}_encoding.png"
    try:
        fig.savefig(out, dpi=120)
    except OSError as e:
        fail(f"{out}: {e.strerror}")
    print(f"plot {out}")
    if len(tasks) < 2:
        fail(f"only {len(tasks)} distinct task value: Spearman rho cannot be computed "
             f"(plot written to {out})")


if __name__ == "__main__":
    main()
