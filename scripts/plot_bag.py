#!/usr/bin/python3
"""Turn a bag of transitions (and beliefs) into PNG plots.

usage: plot_bag.py BAG [--transition-topic transition] [--belief-topic belief]
                       [--out-prefix PREFIX]

Writes PREFIX_velocity.png (goal vs actual forward velocity over time, task changes and
episode starts marked), and when the bag has beliefs PREFIX_belief.png (the task code z with its
spread against the true task parameter, and the class probabilities over time).
Topic names may be given with or without a leading slash or namespace.
"""
import argparse
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import rosbag  # noqa: E402


def find_topic(bag, wanted):
    topics = bag.get_type_and_topic_info().topics
    for name in topics:
        if name == wanted or name.lstrip("/") == wanted.lstrip("/") or name.endswith("/" + wanted):
            return name
    return None


def legend_above(ax, handles, labels):
    # Above the axes, not inside: a legend in a corner hid the true goal wherever the
    # goal sat at the top of its range.
    ax.legend(handles, labels, loc="lower left", bbox_to_anchor=(0.0, 1.0), ncol=len(labels),
              fontsize=8, frameon=False)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bag")
    ap.add_argument("--transition-topic", default="transition")
    ap.add_argument("--belief-topic", default="belief")
    ap.add_argument("--out-prefix", default=None)
    args = ap.parse_args()
    prefix = args.out_prefix or os.path.splitext(args.bag)[0]

    try:
        bag = rosbag.Bag(args.bag)
    except Exception as e:  # rosbag raises several types for unreadable files
        sys.exit(f"cannot read bag {args.bag}: {e}")
    t_topic = find_topic(bag, args.transition_topic)
    if t_topic is None:
        sys.exit(f"{args.bag}: no topic '{args.transition_topic}' "
                 f"(has: {', '.join(sorted(bag.get_type_and_topic_info().topics))})")
    b_topic = find_topic(bag, args.belief_topic)

    times, goals, velocities, family = [], [], [], None
    stamps_task = {}
    resets = []
    for _, msg, _ in bag.read_messages(topics=[t_topic]):
        if msg.reset:
            resets.append(msg.header.stamp.to_sec())
        if msg.reset or not msg.task.params:
            continue
        t = msg.header.stamp.to_sec()
        times.append(t)
        goals.append(msg.task.params[0])
        velocities.append(msg.forward_velocity)
        family = msg.task.name
        stamps_task[msg.header.stamp] = msg.task.params[0]
    if not times:
        sys.exit(f"{args.bag}: no transitions on {t_topic}")
    t0 = times[0]
    rel = [t - t0 for t in times]

    fig, ax = plt.subplots(figsize=(10, 4))
    if family == "goal_velocity":
        ax.plot(rel, goals, "k-", lw=2, label="goal velocity")
    else:
        ax.plot(rel, goals, "k-", lw=2, label="goal direction")
    ax.plot(rel, velocities, "-", lw=0.8, label="forward velocity")
    for i in range(1, len(goals)):
        if goals[i] != goals[i - 1]:
            ax.axvline(rel[i], color="grey", ls=":", lw=0.8)
    # A new episode starts from rest: its speed dip is the restart, not a stumble.
    for k, t in enumerate(resets):
        ax.axvline(t - t0, color="tab:red", ls="--", lw=0.8,
                   label="new episode (from rest)" if k == 0 else None)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("m/s")
    legend_above(ax, *ax.get_legend_handles_labels())
    ax.grid(alpha=0.3)
    ax.set_title(os.path.basename(args.bag), pad=28)
    fig.tight_layout()
    fig.savefig(prefix + "_velocity.png", dpi=110)
    print(prefix + "_velocity.png")

    if b_topic is None:
        return
    bt, z, spread, truth, probs = [], [], [], [], []
    for _, msg, _ in bag.read_messages(topics=[b_topic]):
        if not msg.z:
            continue
        bt.append(msg.header.stamp.to_sec() - t0)
        z.append(msg.z[0])
        spread.append(math.sqrt(max(msg.z_variance[0], 0.0)))
        truth.append(stamps_task.get(msg.header.stamp, math.nan))
        probs.append(list(msg.class_probs))
    if not bt:
        return
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    ax = axes[0]
    ax.plot(bt, z, label="z (most likely class)")
    ax.fill_between(bt, [a - s for a, s in zip(z, spread)], [a + s for a, s in zip(z, spread)],
                    alpha=0.3, label="+/- 1 std")
    ax.set_ylabel("z")
    ax2 = ax.twinx()
    ax2.plot(bt, truth, "k--", lw=1, label="true task parameter")
    ax2.set_ylabel("true task parameter")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    legend_above(ax, h1 + h2, l1 + l2)
    ax.grid(alpha=0.3)
    ax = axes[1]
    for k in range(len(probs[0])):
        ax.plot(bt, [p[k] for p in probs], label=f"q(y={k})")
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("class probability")
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.0, 0.5))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(prefix + "_belief.png", dpi=110)
    print(prefix + "_belief.png")


if __name__ == "__main__":
    main()
