#!/usr/bin/python3
"""What a direction run's replay buffer holds: how much of it needs the task to explain.

usage: buffer_direction_stats.py RUN/checkpoint.ckpt [...] [--bin STEPS]

On goal_direction tasks the reward is r = d v - c |a|^2 (d = +1 / -1, v the forward
velocity, c the config's ctrl_cost_weight), so d v = r + c |a|^2 comes from the stored
transition alone. Once a policy runs the way it is told, d v = |v| and the decoder can
predict the reward from the state without z; only wrong-way transitions (after a flip,
before the robot turns) make the encoder's task code necessary. Per block of --bin
transitions in the order they were collected, prints the share with d v < -0.3 m/s, the
mean d v and the mean |d v|.

Reads the checkpoint container (magic, CRC, sections; include/cemrl/io/checkpoint.h) and
the buffer snapshot in its trainer.buffer section (ReplayBuffer::serialize): a run made
with train.snapshot_buffer: true. Needs numpy only.
"""
import argparse
import re
import struct
import sys
import zlib

import numpy as np

SNAPSHOT_MAGICS = {0x32524250, 0x43524250}  # "PBR2" and the older "PBRC": same leading columns
WRONG_WAY = -0.3  # m/s: the evaluation's settling tolerance


def sections(path):
    try:
        data = open(path, "rb").read()
    except OSError as e:
        sys.exit(f"{path}: {e.strerror}")
    if len(data) < 28 or data[:8] != b"CEMRLCKP":
        sys.exit(f"{path}: not a cemrl checkpoint")
    version, length, count = struct.unpack_from("<IQI", data, 8)
    if version != 1:
        sys.exit(f"{path}: checkpoint format version {version}, this script reads 1")
    if length != len(data):
        sys.exit(f"{path}: truncated ({len(data)} of {length} bytes)")
    if zlib.crc32(data[:-4]) != struct.unpack_from("<I", data, len(data) - 4)[0]:
        sys.exit(f"{path}: CRC mismatch (corrupted)")
    out, off = {}, 24
    for _ in range(count):
        (n,) = struct.unpack_from("<I", data, off)
        name = data[off + 4:off + 4 + n].decode()
        off += 4 + n + 1 + 16
        (p,) = struct.unpack_from("<Q", data, off)
        off += 8
        out[name] = data[off:off + p]
        off += p
    return out


def config_value(text, key, path):
    m = re.search(rf"^\s*{key}:\s*([^\s#]+)", text, re.M)
    if not m:
        sys.exit(f"{path}: the config has no {key}")
    return m.group(1)


def buffer_columns(blob, path):
    magic, cap, obs, act, lat, size, head = struct.unpack_from("<I6i", blob, 0)
    if magic not in SNAPSHOT_MAGICS:
        sys.exit(f"{path}: trainer.buffer is not a replay buffer snapshot")
    off = 28 + 8  # dims, then u64 total added
    def take(rows, dtype):
        nonlocal off
        a = np.frombuffer(blob, dtype=dtype, count=rows * size, offset=off)
        off += a.nbytes
        return a.reshape(size, rows) if rows > 1 else a
    take(obs, np.float32)  # states
    actions = take(act, np.float32)
    take(obs, np.float32)  # next states
    take(lat, np.float32)  # task codes
    rewards = take(1, np.float32)
    # A full ring's oldest transition is at head; until then slots fill in order.
    order = (np.arange(size) + head) % cap if size == cap else np.arange(size)
    return actions[order], rewards[order]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoint", nargs="+")
    ap.add_argument("--bin", type=int, default=50000, help="transitions per block")
    args = ap.parse_args()
    if args.bin < 1:
        ap.error("--bin must be positive")
    for path in args.checkpoint:
        sec = sections(path)
        if "trainer.buffer" not in sec or "config" not in sec:
            sys.exit(f"{path}: no buffer snapshot (train.snapshot_buffer: false, or a model file)")
        config = sec["config"].decode()
        family = config_value(config, "family", path)
        if family != "goal_direction":
            sys.exit(f"{path}: task family {family}; this applies to goal_direction only")
        c = float(config_value(config, "ctrl_cost_weight", path))
        actions, rewards = buffer_columns(sec["trainer.buffer"], path)
        dv = rewards + c * (actions.astype(np.float64) ** 2).sum(axis=1)
        print(f"{path}: {len(dv)} transitions, ctrl_cost_weight {c}")
        for start in range(0, len(dv), args.bin):
            x = dv[start:start + args.bin]
            print(f"  {start / 1e3:6.1f}k-{(start + len(x)) / 1e3:6.1f}k"
                  f"  wrong_way {np.mean(x < WRONG_WAY):.3f}"
                  f"  mean_dv {x.mean():.2f}  mean_abs_v {np.abs(x).mean():.2f}")


if __name__ == "__main__":
    main()
