#!/usr/bin/python3
"""Checks the layering of the core: no layer includes a header of a layer above it.

  scripts/check_layers.py [REPO]    exit 1 on any violation; prints each as
                                    file:line: layer A includes layer B (header)

A file's layer is its folder: src/core/<layer>/, include/cemrl/<layer>/, src/tools/
(tools); an included header's layer is its folder under cemrl/ ("cemrl/nn/linear.h":
nn). Headers directly in include/cemrl/ (eigen_core.h) are the base every layer may use.
The core (all of the above) never includes ROS: "ros/...", "cemrl_ros/..." (our nodes
and generated messages) or any catkin package's headers (a folder named after a package
with /usr/share/<name>/package.xml here: std_msgs/, tf2_ros/, rosbag/ ...). ROS code
(src/ros, src/nodes, src/nodelets, include/cemrl_ros) sits above the core and is not
checked here.

Order, low to high (a layer may include its own and lower layers only):
  env      robots, tasks, the MuJoCo simulation
  nn       layers, losses, optimisers, the matrix products
  io       checkpoints (of nn parameters: io/checkpoint.h includes nn/param.h, hence
           nn < io within the level the design gives nn, data and io), config_reader
  data     replay buffer, normaliser, context windows (same level as io: neither
           includes the other)
  config   the config types of every part and their parser, CemrlConfig (issue 45:
           the ground floor of model and train); above io for io's ConfigReader and
           above nn for nn::Index in the network sizes, above env for EnvConfig and the
           robot's dimensions
  model    the encoder, decoder, SAC, the model that bundles them
  control  the open-loop gait: a policy without learning, beside model
  train    the trainer, evaluators, schedules
  tools    src/tools: the command-line programs
Known violations are listed with a reason each in scripts/layer_exceptions.txt; the
check also fails when a listed one is gone (delete its line: the list only shrinks).
"""

import glob
import os
import re
import sys

# Rank of each layer; equal ranks may not include each other.
RANKS = {"env": 0, "nn": 1, "io": 2, "data": 2, "config": 3, "model": 4, "control": 4,
         "train": 5, "tools": 6}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^">]+)[">]')


def file_layer(path):
    parts = path.split("/")
    if parts[:2] == ["src", "core"] and len(parts) > 3:
        return parts[2]
    if parts[:2] == ["include", "cemrl"] and len(parts) > 3:
        return parts[2]
    if parts[:2] == ["include", "cemrl"]:
        return "base"
    if parts[:2] == ["src", "tools"]:
        return "tools"
    return None


def header_layer(header):
    """The layer of an included header, "base", "ros", or None (not ours, not ROS)."""
    parts = header.split("/")
    if parts[0] == "cemrl":
        return parts[1] if len(parts) > 2 else "base"
    if parts[0] in ("ros", "cemrl_ros") or (
            len(parts) > 1 and os.path.exists("/usr/share/%s/package.xml" % parts[0])):
        return "ros"
    return None


def read_exceptions(path):
    """{(file, header): reason} from the exceptions file; (errors)."""
    known, errors = {}, []
    if not os.path.exists(path):
        return known, errors
    for n, row in enumerate(open(path, encoding="utf-8"), 1):
        row = row.strip()
        if not row or row.startswith("#"):
            continue
        m = re.fullmatch(r"(\S+)\s+(\S+)\s+#\s*(\S.*)", row)
        if not m:
            errors.append("%s:%d: expected 'FILE HEADER # reason', got: %s" % (path, n, row))
            continue
        known[(m.group(1), m.group(2))] = m.group(3)
    return known, errors


def main():
    repo = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(os.path.dirname(__file__), ".."))
    os.chdir(repo)
    exceptions_file = "scripts/layer_exceptions.txt"
    known, problems = read_exceptions(exceptions_file)
    files = sorted(f for pattern in ("src/core/**/*", "include/cemrl/**/*", "src/tools/**/*")
                   for f in glob.glob(pattern, recursive=True)
                   if f.endswith((".h", ".hpp", ".cpp", ".cc")))
    seen = set()
    checked = 0
    for f in files:
        layer = file_layer(f)
        if layer not in RANKS and layer != "base":
            problems.append("%s: layer %s is not in the order of scripts/check_layers.py "
                            "(RANKS): add it where it belongs" % (f, layer))
            continue
        for n, row in enumerate(open(f, encoding="utf-8", errors="replace"), 1):
            m = INCLUDE.match(row)
            if not m:
                continue
            header = m.group(1)
            target = header_layer(header)
            if target is None or target == layer or target == "base":
                continue
            checked += 1
            if target == "ros":
                bad = True
            elif target not in RANKS:
                problems.append("%s:%d: includes %s, of a layer (%s) not in the order of "
                                "scripts/check_layers.py" % (f, n, header, target))
                continue
            else:
                bad = layer == "base" or RANKS[target] >= RANKS[layer]
            if not bad:
                continue
            if (f, header) in known:
                seen.add((f, header))
                continue
            what = "ROS" if target == "ros" else "layer " + target
            problems.append("%s:%d: layer %s includes %s (%s)" % (f, n, layer, what, header))
    for (f, header), reason in sorted(known.items()):
        if (f, header) not in seen:
            problems.append("%s lists %s including %s (%s), which is no longer a violation: "
                            "delete that line" % (exceptions_file, f, header, reason))
    for p in problems:
        print("check_layers: " + p)
    if problems:
        print("check_layers: FAILED (%d problems; layer order in scripts/check_layers.py)"
              % len(problems))
        return 1
    print("check_layers: %d cross-layer includes in %d core files follow the layer order "
          "(%d known exceptions in %s)" % (checked, len(files), len(seen), exceptions_file))
    return 0


if __name__ == "__main__":
    sys.exit(main())
