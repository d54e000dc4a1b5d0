"""Spearman rank correlation, for plot_encoding.py and diagnose_holds.py."""
import numpy as np


def ranks(a):
    """Ranks 1..n, ties get the average of the ranks they span."""
    uniq, inv, counts = np.unique(a, return_inverse=True, return_counts=True)
    start = np.cumsum(counts) - counts
    return (start + (counts + 1) / 2.0)[inv]


def spearman(x, y):
    """Pearson correlation of the ranks; nan when either side has no spread."""
    if len(x) < 2:
        return float("nan")
    rx, ry = ranks(np.asarray(x)), ranks(np.asarray(y))
    rx, ry = rx - rx.mean(), ry - ry.mean()
    den = np.sqrt((rx * rx).sum() * (ry * ry).sum())
    return float((rx * ry).sum() / den) if den > 0 else float("nan")
