#!/usr/bin/python3
"""Check that every number of the README's top results table comes from a results file.

usage: check_results_numbers.py [REPO] [--readme FILE] [--results DIR]

Reads the first Markdown table (outside fenced code) whose header row has a cell
containing "model" (case-insensitive): README.md's results table. For each body row the
model is the first name in its first cell that is a folder of DIR (default
REPO/docs/results, written by scripts/results_all.sh). Every decimal number with exactly
one digit after the point in the row (-87.1, 99.6, 2240.0) must occur as a number in one
of that folder's *.txt files (eval_*.txt from cemrl_eval, released.txt with the released
CEMRL figures); a number written with a k (259.2k, env steps) must instead be some
"N env steps" of those files rounded to 0.1k. Numbers with no or with two and more
decimals (392k, 0.05 m/s, 1.00) are not checked: the rule is the table's one-decimal
returns and shares. A minus sign directly after a digit or letter is a range or a hyphen
(0.4-1.5), not a sign.

Prints one line per number not found, naming it and its row (and one per row whose
first cell names no model folder), and exits 1 if there is any; exits 2 when there is
no such table.
"""
import argparse
import glob
import os
import re
import sys

FENCE = re.compile(r"^\s*(```|~~~)")
# A number with its optional unit letters: the sign is judged from the character before.
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:[A-Za-z]+)?")
ENV_STEPS = re.compile(r"(\d+) env steps")
MODEL_NAME = re.compile(r"[A-Za-z0-9_]+")


def tokens(text):
    """(number as written, unit suffix) for every number in text."""
    out = []
    for m in NUMBER.finditer(text):
        tok = m.group(0)
        start = m.start()
        if start > 0 and (text[start - 1].isalnum() or text[start - 1] in "._"):
            if tok.startswith("-"):
                tok = tok[1:]  # 0.4-1.5: the second is 1.5, a range's end
            else:
                continue  # part of a word or of a longer number (v2, 1.2.3)
        num = re.match(r"-?\d+(?:\.\d+)?", tok).group(0)
        out.append((num, tok[len(num):]))
    return out


def one_decimal(num):
    return re.fullmatch(r"-?\d+\.\d", num) is not None


def cells(line):
    line = line.strip()
    if line.startswith("|"):
        line = line[1:]
    if line.endswith("|"):
        line = line[:-1]
    return [c.strip() for c in line.split("|")]


def first_model_table(path):
    """(header cells, [(line number, row cells)]) of the first table with a 'model' cell."""
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    fenced = False
    i = 0
    while i < len(lines):
        line = lines[i]
        if FENCE.match(line):
            fenced = not fenced
        elif (not fenced and line.lstrip().startswith("|") and i + 1 < len(lines)
              and re.fullmatch(r"\s*\|?\s*:?-+:?\s*(\|\s*:?-+:?\s*)*\|?\s*", lines[i + 1])):
            header = cells(line)
            rows = []
            j = i + 2
            while j < len(lines) and lines[j].lstrip().startswith("|"):
                rows.append((j + 1, cells(lines[j])))
                j += 1
            if any("model" in c.lower() for c in header):
                return header, rows
            i = j
            continue
        i += 1
    return None, []


def file_numbers(folder):
    """Numbers (as written, signed) and env-step counts of the folder's *.txt files."""
    numbers, steps = set(), set()
    for path in sorted(glob.glob(os.path.join(folder, "*.txt"))):
        with open(path, encoding="utf-8", errors="replace") as f:
            text = f.read()
        numbers.update(num for num, _ in tokens(text))
        steps.update(int(n) for n in ENV_STEPS.findall(text))
    return numbers, steps


def strip_links(text):
    """Markdown links keep their text; their targets (paths with digits) are not numbers."""
    return re.sub(r"\]\([^)]*\)", "]", text)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("repo", nargs="?", default=os.path.join(os.path.dirname(__file__), ".."))
    ap.add_argument("--readme", help="default: REPO/README.md")
    ap.add_argument("--results", help="default: REPO/docs/results")
    args = ap.parse_args()
    repo = os.path.normpath(args.repo)
    readme = args.readme or os.path.join(repo, "README.md")
    results = os.path.normpath(args.results or os.path.join(repo, "docs", "results"))

    header, rows = first_model_table(readme)
    if header is None:
        print(f"{readme}: no Markdown table with a 'model' column")
        return 2
    missing = 0
    checked = 0
    for line_no, row in rows:
        model = next((n for n in MODEL_NAME.findall(row[0])
                      if os.path.isdir(os.path.join(results, n))), None)
        if model is None:
            # Every number of the row is unsupported; the other rows are still checked.
            missing += 1
            print(f"{readme}:{line_no}: row '{row[0]}' names no model with a folder in "
                  f"{results}: none of its numbers has a file")
            continue
        numbers, steps = file_numbers(os.path.join(results, model))
        for cell in row:
            for num, unit in tokens(strip_links(cell)):
                if not one_decimal(num):
                    continue
                checked += 1
                if unit == "k":
                    ok = any(round(s / 1000.0, 1) == float(num) for s in steps)
                    what = f"{num}k env steps"
                else:
                    ok = num in numbers
                    what = num
                if not ok:
                    missing += 1
                    print(f"{readme}:{line_no}: {what} (row {model}) is in no "
                          f"{os.path.join(results, model)}/*.txt")
    if missing:
        print(f"{readme}: {missing} numbers or rows of the results table without a file in "
              f"{results} ({checked} numbers checked)")
        return 1
    print(f"all {checked} one-decimal numbers of the results table ({len(rows)} rows) "
          f"found in {results}/<model>/*.txt")
    return 0


if __name__ == "__main__":
    sys.exit(main())
