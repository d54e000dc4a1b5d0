#!/usr/bin/env python3
"""Per-episode summary of a cemrl_eval --trace CSV: goal, steps lived, mean velocity (all
ticks and after the first SKIP ticks), mean encoder z, return, and the torso's x at the end
(the sum of v dt). With --ablation all the rows of each variant are kept apart.

    scripts/trace_episodes.py TRACE.csv [--skip 250] [--dt 0.008] [--alive-from 3 --alive-to 1]

--alive-from/--alive-to add the return the same ticks would have scored with another alive
bonus (every tick lived is healthy until the last): what a reward change does to a
behaviour the policy already has, without training anything.
"""
import argparse
import collections
import csv


def rows_of(path):
    with open(path) as f:
        reader = csv.reader(f)
        header = next(reader)
        for fields in reader:
            # cemrl_eval writes the ablation label unquoted and it may hold a comma
            # ("z noise N(0, 5^2)"): the surplus fields belong to the last column.
            if len(fields) > len(header):
                fields = fields[:len(header) - 1] + [",".join(fields[len(header) - 1:])]
            yield dict(zip(header, fields))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("trace")
    ap.add_argument("--skip", type=int, default=250, help="ticks left out of the late mean v")
    ap.add_argument("--dt", type=float, default=0.008, help="s per tick (torso x at the end)")
    ap.add_argument("--alive-from", type=float, help="the alive bonus the trace was run with")
    ap.add_argument("--alive-to", type=float, help="the alive bonus to rescore with")
    a = ap.parse_args()
    episodes = collections.OrderedDict()
    for r in rows_of(a.trace):
        episodes.setdefault((r.get("ablation", "as configured"), int(r["episode"])), []).append(r)
    rescore = a.alive_from is not None and a.alive_to is not None
    cols = ["z the policy sees", "episode", "goal", "steps lived", "mean v", f"mean v after tick {a.skip}",
            "mean encoder z0", "x at the end (m)", "return"]
    if rescore:
        cols.append(f"return with alive bonus {a.alive_to:g}")
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    for (label, e), rs in episodes.items():
        v = [float(r["forward_velocity"]) for r in rs]
        late = v[a.skip:] or v
        ret = sum(float(r["reward"]) for r in rs)
        out = [label, str(e), f"{float(rs[0]['task_param']):.2f}", str(len(rs)), f"{sum(v) / len(v):.2f}",
               f"{sum(late) / len(late):.2f}", f"{sum(float(r['z0']) for r in rs) / len(rs):+.2f}",
               f"{sum(v) * a.dt:.1f}", f"{ret:.1f}"]
        if rescore:
            out.append(f"{ret + (a.alive_to - a.alive_from) * len(rs):.1f}")
        print("| " + " | ".join(out) + " |")


if __name__ == "__main__":
    main()
