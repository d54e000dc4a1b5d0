#!/usr/bin/python3
"""Where a velocity model does not hold its goal: is it the belief or the policy?

usage: diagnose_holds.py TRACE.csv [TRACE2.csv ...] [--settle N] [--gap V] [--min-ticks N]

Reads cemrl_eval --trace CSVs of a one-class goal-velocity model. A segment is the run of
ticks from an episode start or a goal change to the next; it counts when it outlasts
--settle (40, the evaluator's exclude_after_change) by at least --min-ticks (40), and it
is unheld when its mean velocity v after --settle is more than --gap (0.2 m/s) from the
goal: an offset that stays, where the evaluator's share of ticks within 0.3 m/s counts a
stall 0.25 m/s below the goal as held. The belief is read as a goal through the per-goal
median z0 of the ticks within --gap of their goal (interpolated between goals, clamped to
the goals' range), and each unheld segment gets one cause, from the mean of that reading
b after settling: the one of the goal g, the velocity v and the mirror goal 2v - g that b
is nearest, when within --gap of it, else elsewhere.
  belief_at_goal   the belief is right and the policy does not run that speed.
  belief_at_robot  the belief sits at the robot's own speed, halfway between the goal
                   and its mirror.
  belief_at_mirror the belief is the goal reflected about the robot's speed.
  belief_elsewhere none of them.
Why the mirror: in a window of steady running the reward -|v - g| is the same for g and
2v - g, so the transitions cannot say on which side of v the goal is, and a policy that
runs the speed it believes (or short of it) stays there.
Prints greppable `key value` lines (segments, unheld_segments, unheld_<cause>,
belief_map_goals, belief_map_rho: Spearman rho of the map's per-goal medians) and one
`unheld FILE episode E tick T goal G from P velocity V belief B cause C` line per unheld
segment (P: the goal before the change, "start" at an episode start).
"""
import argparse
import os
import sys

import numpy as np

# Its own folder first: catkin's devel-space relay (rosrun in a devel space) runs this
# file from devel/lib/cemrl_ros, where its sibling modules are not.
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rank_correlation import spearman  # noqa: E402
from trace_csv import read_rows  # noqa: E402

REQUIRED = ["episode", "step", "task_param", "forward_velocity", "z0", "task_family"]
CAUSES = ("belief_at_goal", "belief_at_robot", "belief_at_mirror", "belief_elsewhere")


def fail(msg):
    print(f"diagnose_holds.py: {msg}", file=sys.stderr)
    sys.exit(2)


def read(path):
    """(episode, step, goal, velocity, z0) arrays of the goal-velocity ticks of one trace."""
    header, rows = read_rows(path, REQUIRED, fail)
    if "p1" in header:
        fail(f"{path}: several encoder classes; z0 belongs to different classes there, "
             "so it cannot be read as one goal (a one-class velocity model is needed)")
    idx = {c: header.index(c) for c in REQUIRED}
    data = []
    for n, r in enumerate(rows, start=2):
        if r[idx["task_family"]] != "goal_velocity":
            continue  # mixed tasks: no velocity to hold
        try:
            data.append([float(r[idx[c]]) for c in REQUIRED[:-1]])
        except ValueError:
            fail(f"{path}:{n}: non-numeric value")
    if not data:
        fail(f"{path}: no goal_velocity ticks")
    d = np.array(data)
    return d[:, 0], d[:, 1], d[:, 2], d[:, 3], d[:, 4]


def segments(episode, goal):
    """(start, end, previous goal or None) per segment, in trace order."""
    cuts = np.flatnonzero((episode[1:] != episode[:-1]) | (goal[1:] != goal[:-1])) + 1
    bounds = np.concatenate(([0], cuts, [len(goal)]))
    out = []
    for i, end in zip(bounds[:-1], bounds[1:]):
        start_of_episode = i == 0 or episode[i] != episode[i - 1]
        out.append((int(i), int(end), None if start_of_episode else float(goal[i - 1])))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("traces", nargs="+", help="CSV files from cemrl_eval --trace")
    ap.add_argument("--settle", type=int, default=40,
                    help="ticks after each start and change left out (default 40)")
    ap.add_argument("--gap", type=float, default=0.2,
                    help="m/s of mean offset from the goal that counts as unheld (default 0.2)")
    ap.add_argument("--min-ticks", type=int, default=40,
                    help="ticks after settling a segment needs to count (default 40)")
    args = ap.parse_args()
    if args.settle < 0:
        fail("--settle must be >= 0")
    if not args.gap > 0:
        fail("--gap must be > 0 m/s")
    if args.min_ticks < 1:
        fail("--min-ticks must be >= 1")

    traces = [(path, read(path)) for path in args.traces]
    # Per segment after settling: (path, episode, first step, goal, previous, v, z, held).
    segs = []
    for path, (episode, step, goal, v, z) in traces:
        for i, end, prev in segments(episode, goal):
            t = slice(i + args.settle, end)
            if end - i - args.settle < args.min_ticks:
                continue
            held = np.abs(v[t] - goal[t]) < args.gap
            segs.append((path, int(episode[i]), int(step[i]), float(goal[i]), prev, v[t], z[t], held))
    if not segs:
        fail(f"no segment outlasts --settle {args.settle} by --min-ticks {args.min_ticks}")

    # The belief's goal scale: per goal, the median z0 of its held ticks.
    by_goal = {}
    for s in segs:
        by_goal.setdefault(s[3], []).append(s[6][s[7]])
    map_goals = np.array(sorted(g for g, zs in by_goal.items() if sum(len(x) for x in zs)))
    if len(map_goals) < 2:
        fail(f"held ticks for {len(map_goals)} goal(s) only: the belief cannot be read as a goal")
    map_z = np.array([np.median(np.concatenate(by_goal[g])) for g in map_goals])
    order = np.argsort(map_z)

    def belief_goal(z):
        return np.interp(z, map_z[order], map_goals[order])

    print(f"segments {len(segs)}")
    print(f"belief_map_goals {len(map_goals)}")
    print(f"belief_map_rho {spearman(map_goals, map_z):.4f}")
    unheld = []
    for path, ep, step, goal, prev, v, z, held in segs:
        b, vm = float(belief_goal(z).mean()), float(v.mean())
        if abs(vm - goal) <= args.gap:
            continue
        points = (goal, vm, 2 * vm - goal)  # in the order of CAUSES
        near = int(np.argmin([abs(b - x) for x in points]))
        cause = CAUSES[near] if abs(b - points[near]) < args.gap else CAUSES[-1]
        unheld.append((path, ep, step, goal, prev, vm, b, cause))
    print(f"unheld_segments {len(unheld)}")
    for c in CAUSES:
        print(f"unheld_{c} {sum(u[7] == c for u in unheld)}")
    for path, ep, step, goal, prev, vm, b, cause in unheld:
        src = "start" if prev is None else f"{prev:.2f}"
        print(f"unheld {path} episode {ep} tick {step} goal {goal:.2f} from {src} "
              f"velocity {vm:.2f} belief {b:.2f} cause {cause}")


if __name__ == "__main__":
    main()
