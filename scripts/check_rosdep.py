#!/usr/bin/env python3
"""Check that package.xml's rosdep keys resolve to installed Debian 12 packages.

usage: check_rosdep.py [--no-rosdep] [REPO]

Through the rosdep source shipped in REPO/rosdep/ (cemrl_ros.yaml, docs/packaging.md):
  1. every dependency key of package.xml has a debian/bookworm entry in cemrl_ros.yaml,
     and cemrl_ros.yaml has no key that package.xml does not use;
  2. every Debian package a key maps to is installed (dpkg-query);
  3. where Debian's own rosdep database (python3-rosdep2's debian.yaml) defines a key
     too, cemrl_ros.yaml maps it to Debian's packages plus additions, never fewer: our
     source is read first (05-cemrl_ros.list) and so decides the key for every package
     on the machine;
  4. every package of scripts/debian_packages.txt is installed by some key (directly or
     as a dependency of a package a key maps to), unless EXCEPTIONS below says why not;
     and the converse: every package a key maps to is named in scripts/debian_packages.txt
     or pulled in by a package it names (else the quick start, which installs the list,
     lacks what rosdep would install: it passes only where the package is there by
     accident, as libgmock-dev was on the build machines);
  5. unless --no-rosdep or rosdep is not installed: the real rosdep, with the shipped
     source as its only one (a temporary ROS_HOME and ROSDEP_SOURCE_PATH, the shipped
     empty rosdistro index, no network), resolves every key and `rosdep check` finds
     nothing missing.
Prints what it checked and one line per problem (naming the key or package), and exits 1
if there is any problem. Python standard library only (runs before anything is built or
installed); /usr/bin/python3 as everywhere in this package. Takes a few seconds.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

OS_NAME, OS_CODENAME = "debian", "bookworm"
DEBIAN_DB = "/usr/share/python3-rosdep2/debian.yaml"
DEPEND_TAGS = ("buildtool_depend", "buildtool_export_depend", "build_depend",
               "build_export_depend", "exec_depend", "depend", "test_depend", "doc_depend")

# Packages of scripts/debian_packages.txt that no package.xml key installs, on purpose.
EXCEPTIONS = {
    "g++": "the compiler: rosdep and bloom take build-essential as given (ROS packages "
           "do not declare it; bloom's debian/control gets it from debhelper)",
    "git": "fetches the source; neither the build, the nodes nor the tests run it",
    "make": "catkin_make's build tool, like the compiler taken as given by rosdep and "
            "bloom (build-essential); listed because a minbase root lacks it",
    "python3-rosservice": "the README's rosservice call; no code, launch file or test "
                          "runs it (rostopic comes with rosnode, a test key)",
    "rosbash": "rosrun for the README's commands; the tests run the binaries by path",
    "ros-core": "metapackage for the user (roscore, rostopic, ...); what the package "
                "needs of it comes through roslaunch and rostest",
    "libtf2-eigen-dev": "nothing includes tf2_eigen (left from the planning list)",
    "clang-14": "scripts/fuzz.sh only (libFuzzer), not part of the package's build",
    "libclang-rt-14-dev": "scripts/fuzz.sh only (libFuzzer's runtime)",
    "clang-tidy-14": "scripts/lint.sh only",
    "rviz": "optional viewer, started only with rviz:=true (a user with a display)",
    "xvfb": "scripts/check_monitors.sh only: the tests' display",
    "xauth": "scripts/check_monitors.sh only: xvfb-run's display authority",
    "tmux": "scripts/check_monitors.sh only: the terminal monitor's test",
    "catkin-lint": "scripts/lint.sh only",
    "python3-rosdep2": "rosdep itself: this check's real-rosdep half and a user's "
                       "`rosdep install`, not a dependency of the package",
}


class YamlError(Exception):
    pass


def parse_yaml(path):
    """The subset of YAML that rosdep sources use: nested mappings, block sequences of
    scalars and flow sequences of scalars ([a, b]); comments and directives skipped.
    Anything else is an error, not a guess (the result decides what gets installed)."""
    lines = []
    with open(path, encoding="utf-8") as f:
        for number, raw in enumerate(f, 1):
            text = re.sub(r"(^|\s)#.*$", "", raw.rstrip("\n")).rstrip()
            if not text.strip() or text.startswith("%") or text.strip() in ("---", "..."):
                continue
            if "\t" in raw[:len(raw) - len(raw.lstrip())]:
                raise YamlError(f"{path}:{number}: tab in indentation")
            lines.append((number, len(text) - len(text.lstrip()), text.strip()))
    value, end = _parse_block(lines, 0, 0, path)
    if end != len(lines):
        raise YamlError(f"{path}:{lines[end][0]}: unexpected indentation")
    return value if value is not None else {}


def _scalar(text, where):
    if len(text) >= 2 and text[0] == text[-1] and text[0] in "'\"":
        return text[1:-1]
    if text == "[]":
        return []
    if text == "{}":
        return {}
    if text.startswith("[") and text.endswith("]"):
        return [_scalar(item.strip(), where) for item in text[1:-1].split(",") if item.strip()]
    if text[:1] in "[{&*!|>":
        raise YamlError(f"{where}: unsupported YAML: {text}")
    return text


def _parse_block(lines, i, indent, path):
    if i >= len(lines) or lines[i][1] < indent:
        return None, i
    indent = lines[i][1]
    if lines[i][2].startswith("- ") or lines[i][2] == "-":
        items = []
        while i < len(lines) and lines[i][1] == indent and lines[i][2].startswith("-"):
            number, _, text = lines[i]
            if text == "-" or ":" in text[2:].split("'")[0].split('"')[0]:
                raise YamlError(f"{path}:{number}: unsupported YAML (nested sequence item)")
            items.append(_scalar(text[2:].strip(), f"{path}:{number}"))
            i += 1
        return items, i
    mapping = {}
    while i < len(lines) and lines[i][1] == indent:
        number, _, text = lines[i]
        m = re.match(r"^('[^']*'|\"[^\"]*\"|[^:]+?):(?:\s+(.*))?$", text)
        if not m:
            raise YamlError(f"{path}:{number}: expected 'key: value', got: {text}")
        key = _scalar(m.group(1).strip(), f"{path}:{number}")
        if key in mapping:
            raise YamlError(f"{path}:{number}: key '{key}' defined twice")
        i += 1
        if m.group(2) is not None:
            mapping[key] = _scalar(m.group(2).strip(), f"{path}:{number}")
        elif i < len(lines) and lines[i][1] > indent:
            mapping[key], i = _parse_block(lines, i, lines[i][1], path)
        elif i < len(lines) and lines[i][1] == indent and lines[i][2].startswith("-"):
            # rosdep files (Debian's included) write a key's list at the key's indent.
            mapping[key], i = _parse_block(lines, i, indent, path)
        else:
            mapping[key] = None
    return mapping, i


def debian_packages(entry):
    """The bookworm packages of one key's rosdep entry, or None where it has none."""
    if not isinstance(entry, dict) or OS_NAME not in entry:
        return None
    os_entry = entry[OS_NAME]
    if isinstance(os_entry, list):          # {debian: [pkgs]}: every Debian release
        return os_entry
    if isinstance(os_entry, dict):
        packages = os_entry.get(OS_CODENAME, os_entry.get("*"))
        if isinstance(packages, dict):      # {bookworm: {apt: {packages: [...]}}}
            packages = packages.get("apt", packages).get("packages")
        return packages if isinstance(packages, list) else None
    return None


def package_xml_keys(path):
    """{key: [tags]} of every dependency in package.xml."""
    keys = {}
    root = ET.parse(path).getroot()
    for tag in DEPEND_TAGS:
        for element in root.findall(tag):
            name = (element.text or "").strip()
            if not name:
                raise YamlError(f"{path}: empty <{tag}>")
            keys.setdefault(name, []).append(tag)
    return keys


def installed_packages():
    """({package: [[alternatives] per dependency]}, {virtual name: [providers]}) of every
    installed package (Depends and Pre-Depends), from one dpkg-query call."""
    out = subprocess.run(
        ["dpkg-query", "-W", "-f",
         "${Package}\t${db:Status-Abbrev}\t${Depends}, ${Pre-Depends}\t${Provides}\n"],
        check=True, capture_output=True, text=True).stdout
    deps, provides = {}, {}
    for line in out.splitlines():
        name, status, depends, provided = (line.split("\t") + ["", "", ""])[:4]
        if not status.startswith("ii"):
            continue
        clauses = []
        for clause in depends.split(","):
            alternatives = [re.sub(r"\(.*?\)|\[.*?\]", "", a).strip().split(":")[0]
                            for a in clause.split("|")]
            if any(alternatives):
                clauses.append([a for a in alternatives if a])
        deps[name] = clauses
        for p in provided.split(","):
            p = re.sub(r"\(.*?\)", "", p).strip()
            if p:
                provides.setdefault(p, []).append(name)
    return deps, provides


def closure(roots, deps, provides):
    """Every installed package that installing `roots` pulls in: of a dependency's
    alternatives the first one installed (apt's choice), a virtual one by its installed
    providers."""
    seen, todo = set(), list(roots)
    while todo:
        name = todo.pop()
        for real in ([name] if name in deps else provides.get(name, [])):
            if real in seen:
                continue
            seen.add(real)
            for alternatives in deps[real]:
                chosen = next((a for a in alternatives if a in deps or a in provides), None)
                if chosen:
                    todo.append(chosen)
    return seen


def read_package_list(path):
    with open(path, encoding="utf-8") as f:
        return [line.split("#")[0].strip() for line in f if line.split("#")[0].strip()]


def run_rosdep(repo, keys, problems):
    """Real rosdep, offline, with the shipped source only."""
    rosdep = shutil.which("rosdep", path="/usr/bin:/usr/local/bin")
    if not rosdep:
        print("rosdep: not installed (Debian python3-rosdep2), real rosdep run skipped")
        return
    with tempfile.TemporaryDirectory(prefix="check_rosdep.") as tmp:
        sources = os.path.join(tmp, "sources.list.d")
        os.makedirs(sources)
        with open(os.path.join(repo, "rosdep", "05-cemrl_ros.list"), encoding="utf-8") as f:
            text = f.read().replace("@CEMRL_ROS_DIR@", os.path.abspath(repo))
        with open(os.path.join(sources, "05-cemrl_ros.list"), "w", encoding="utf-8") as f:
            f.write(text)
        env = dict(os.environ, ROS_HOME=os.path.join(tmp, "ros_home"),
                   ROSDEP_SOURCE_PATH=sources,
                   ROSDISTRO_INDEX_URL="file://" + os.path.abspath(
                       os.path.join(repo, "rosdep", "offline_index.yaml")),
                   PATH="/usr/bin:" + os.environ.get("PATH", ""))

        def call(*args):
            r = subprocess.run([rosdep, *args], env=env, capture_output=True, text=True)
            return r.returncode, r.stdout + r.stderr

        rc, out = call("update")
        if rc != 0:
            problems.append("rosdep update with the shipped source failed:\n" + out)
            return
        rc, out = call("resolve", *sorted(keys))
        if rc != 0:
            problems.append("rosdep resolve failed:\n" + out)
        rc, out = call("check", "--from-paths", repo, "--ignore-src")
        if rc != 0:
            problems.append("rosdep check --from-paths found missing packages:\n" + out)
        if not problems:
            print(f"rosdep: update, resolve of {len(keys)} keys and check --from-paths "
                  "passed with the shipped source only")


def main(argv):
    use_rosdep = "--no-rosdep" not in argv
    args = [a for a in argv if a != "--no-rosdep"]
    if any(a.startswith("-") for a in args) or len(args) > 1:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    repo = args[0] if args else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    problems = []
    try:
        keys = package_xml_keys(os.path.join(repo, "package.xml"))
        ours = parse_yaml(os.path.join(repo, "rosdep", "cemrl_ros.yaml"))
        debian_db = parse_yaml(DEBIAN_DB) if os.path.exists(DEBIAN_DB) else None
        wanted = read_package_list(os.path.join(repo, "scripts", "debian_packages.txt"))
    except (OSError, ET.ParseError, YamlError) as e:
        print(f"check_rosdep: {e}", file=sys.stderr)
        return 1
    try:
        deps, provides = installed_packages()
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"check_rosdep: cannot list the installed packages with dpkg-query (a Debian "
              f"system is needed): {e}", file=sys.stderr)
        return 1

    # 1 and 2: every key maps, every mapped package is installed.
    mapped = {}
    for key in sorted(keys):
        packages = debian_packages(ours.get(key))
        if not packages:
            problems.append(f"key '{key}' ({', '.join(keys[key])}): no {OS_NAME}/{OS_CODENAME} "
                            "entry in rosdep/cemrl_ros.yaml")
            continue
        mapped[key] = packages
        missing = [p for p in packages if p not in deps]
        if missing:
            problems.append(f"key '{key}': maps to {', '.join(missing)}, not installed "
                            f"(apt-get install {' '.join(missing)})")
    for key in sorted(set(ours) - set(keys)):
        problems.append(f"key '{key}' of rosdep/cemrl_ros.yaml: package.xml does not use it")
    print(f"package.xml: {len(keys)} keys; {len(mapped)} map to "
          f"{len({p for ps in mapped.values() for p in ps})} Debian packages")

    # 3: never fewer packages than Debian's own database for the same key.
    if debian_db is None:
        print(f"{DEBIAN_DB}: absent (python3-rosdep2 not installed), parity check skipped")
    else:
        shared = fewer_keys = 0
        for key, packages in mapped.items():
            theirs = debian_packages(debian_db.get(key))
            if theirs is None:
                continue
            shared += 1
            fewer = [p for p in theirs if p not in packages]
            if fewer:
                fewer_keys += 1
                problems.append(f"key '{key}': Debian's database maps it also to "
                                f"{', '.join(fewer)}, rosdep/cemrl_ros.yaml does not (it "
                                "is read first: every package on the machine would lose them)")
        print(f"{DEBIAN_DB}: {shared} of the keys defined there too, "
              f"{fewer_keys} with fewer packages here")

    # 4: what the quick start installs is what the keys install.
    reached = closure([p for ps in mapped.values() for p in ps], deps, provides)
    for package in wanted:
        if package in reached:
            if package in EXCEPTIONS:
                # Not a failure: a key may pull it in by accident of Debian's dependencies
                # (python3-matplotlib -> ... -> python3-pythran -> g++), not because the
                # package declares it.
                print(f"note: {package} is in EXCEPTIONS and also comes with a key's "
                      "dependencies")
            continue
        if package in EXCEPTIONS:
            continue
        problems.append(f"{package} (scripts/debian_packages.txt): no package.xml key "
                        "installs it; declare the key that needs it or add it to EXCEPTIONS "
                        "in scripts/check_rosdep.py with the reason")
    listed = closure(wanted, deps, provides)
    for key, packages in sorted(mapped.items()):
        for package in packages:
            if package in deps and package not in listed:
                problems.append(f"key '{key}': maps to {package}, which "
                                "scripts/debian_packages.txt neither names nor pulls in "
                                f"(a minimal root would lack it; add {package} to the list)")
    for package in sorted(set(EXCEPTIONS) - set(wanted)):
        # Not a failure either: an exception may be written before the list gets the
        # package (python3-rosdep2, for the real-rosdep half of this check).
        print(f"note: {package} is in EXCEPTIONS but not in scripts/debian_packages.txt")
    print(f"scripts/debian_packages.txt: {len(wanted)} packages, "
          f"{sum(p in reached for p in wanted)} installed through keys, "
          f"{sum(p in EXCEPTIONS and p not in reached for p in wanted)} exceptions")

    # 5: the real tool agrees.
    if use_rosdep and not problems:
        run_rosdep(repo, keys, problems)

    for problem in problems:
        print(f"FAIL: {problem}")
    print("check_rosdep: " + ("OK" if not problems else f"{len(problems)} problem(s)"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
