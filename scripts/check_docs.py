#!/usr/bin/python3
"""Check that every relative link in the package's Markdown files leads somewhere.

usage: check_docs.py [REPO]

For each tracked *.md file (git ls-files; every *.md below REPO outside .ws/ when REPO is
not a git checkout): every [text](target) and ![alt](target) outside code must name an
existing file or folder, and a #fragment must be a heading of the target Markdown file
(GitHub's anchors: lowercase, punctuation other than - and _ dropped, spaces to -, a
repeated heading gets -1, -2, ...). Web links are not fetched. Prints one line per broken
link and exits 1 if there is any.
"""
import functools
import os
import re
import subprocess
import sys

LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
FENCE = re.compile(r"^\s*(```|~~~)")


def markdown_files(repo):
    try:
        out = subprocess.run(["git", "-C", repo, "ls-files", "*.md"],
                             check=True, capture_output=True, text=True).stdout.split()
        return sorted(set(os.path.join(repo, f) for f in out))
    except (OSError, subprocess.CalledProcessError):
        found = []
        for root, dirs, files in os.walk(repo):
            dirs[:] = [d for d in dirs if d not in (".ws", ".git")]
            found += [os.path.join(root, f) for f in files if f.endswith(".md")]
        return sorted(found)


def prose_lines(path):
    """The file's lines outside fenced code, with inline code blanked out."""
    fenced = False
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            if FENCE.match(line):
                fenced = not fenced
                continue
            if not fenced:
                yield number, re.sub(r"`[^`]*`", "", line)


@functools.lru_cache(maxsize=None)
def anchors(path):
    seen, out = {}, set()
    for _, line in prose_lines(path):
        m = HEADING.match(line.rstrip("\n"))
        if not m:
            continue
        slug = re.sub(r"[^\w\- ]", "", m.group(2).strip().lower()).replace(" ", "-")
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        out.add(slug if n == 0 else f"{slug}-{n}")
    return out


def main():
    repo = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else
                           os.path.join(os.path.dirname(__file__), ".."))
    bad = 0
    files = markdown_files(repo)
    for md in files:
        for number, line in prose_lines(md):
            for target in LINK.findall(line):
                if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, mailto:, ...
                    continue
                path, _, fragment = target.partition("#")
                dest = os.path.normpath(os.path.join(os.path.dirname(md), path)) if path else md
                where = f"{os.path.relpath(md, repo)}:{number}: {target}"
                if not os.path.exists(dest):
                    print(f"{where}: no such file")
                    bad += 1
                elif fragment and dest.endswith(".md") and fragment not in anchors(dest):
                    print(f"{where}: no heading with that anchor in {os.path.relpath(dest, repo)}")
                    bad += 1
    print(f"check_docs: {len(files)} Markdown files, {bad} broken links")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
