"""The rows of a cemrl_eval --trace CSV, for plot_encoding.py and diagnose_holds.py."""
import csv
import sys


def read_rows(path, required, fail):
    """(header, rows) of one trace, the rows as lists of strings of the header's length.

    fail(message) ends the script on a file it cannot open, an empty file, a header
    without the `required` columns or a row of another length; a short last line (an
    eval killed mid-write) is skipped with a note on stderr."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    if not rows or not rows[0]:
        fail(f"{path}: empty file")
    header = [h.strip() for h in rows[0]]
    missing = [c for c in required if c not in header]
    if missing:
        fail(f"{path}: missing column(s) {', '.join(missing)}")
    out = []
    for n, r in enumerate(rows[1:], start=2):
        if len(r) != len(header):
            if n == len(rows):
                print(f"{path}:{n}: incomplete last line skipped", file=sys.stderr)
                break
            fail(f"{path}:{n}: {len(r)} fields, header has {len(header)}")
        out.append(r)
    return header, out
