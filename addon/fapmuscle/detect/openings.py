"""Boundary loops sorted into mouth, eyes, and the outer (neck/back or mask) border.

Works in the normalised face frame (nose tip at 0, x = face's left, z = up, unit = width).
The outer border is the longest loop; the mouth crosses the midline below the nose; the eyes
are a mirrored pair above it. Anything else is reported as an unexpected hole."""

import numpy as np


def split_chains(Q, loop, i, j):
    """The two vertex chains of a loop between positions i and j, both running i -> j."""
    n = len(loop)
    a = [loop[(i + k) % n] for k in range((j - i) % n + 1)]
    b = [loop[(i - k) % n] for k in range((i - j) % n + 1)]
    return a, b


def upper_lower(Q, loop, i, j):
    """(upper chain, lower chain) of a loop between its two corners at positions i, j."""
    a, b = split_chains(Q, loop, i, j)
    za = Q[a[1:-1], 2].mean() if len(a) > 2 else Q[a, 2].mean()
    zb = Q[b[1:-1], 2].mean() if len(b) > 2 else Q[b, 2].mean()
    return (a, b) if za >= zb else (b, a)


def classify(Q, loops):
    """{"outer": loop or None, "mouth": loop or None, "eye_l": loop, "eye_r": loop,
    "other": [loops]} from boundary loops in frame coordinates."""
    out = {"outer": None, "mouth": None, "eye_l": None, "eye_r": None, "other": []}
    if not loops:
        return out
    stats = []
    for loop in loops:
        P = Q[loop]
        per = float(np.linalg.norm(P - np.roll(P, 1, axis=0), axis=1).sum())
        stats.append({"loop": loop, "c": P.mean(0), "xmin": P[:, 0].min(), "xmax": P[:, 0].max(),
                      "per": per})
    stats.sort(key=lambda s: -s["per"])
    rest = stats
    if stats[0]["per"] > 0.8:  # a neck opening or a mask's rim, not a facial feature
        out["outer"] = stats[0]["loop"]
        rest = stats[1:]
    mouth = [s for s in rest if s["xmin"] < -0.03 and s["xmax"] > 0.03
             and abs(s["c"][0]) < 0.05 and -0.5 < s["c"][2] < -0.03 and s["c"][1] < 0.35
             and 0.08 < s["xmax"] - s["xmin"] < 0.8]
    if mouth:
        best = max(mouth, key=lambda s: s["per"])
        out["mouth"] = best["loop"]
        rest = [s for s in rest if s is not best]
    left = [s for s in rest if 0.06 < s["c"][0] < 0.5 and 0.0 < s["c"][2] < 0.6 and s["per"] > 0.05]
    right = [s for s in rest if -0.5 < s["c"][0] < -0.06 and 0.0 < s["c"][2] < 0.6 and s["per"] > 0.05]
    best, err = None, np.inf
    for a in left:
        for b in right:
            mirror = np.abs(a["c"] - b["c"] * np.array([-1.0, 1.0, 1.0])).sum()
            e = mirror + abs(a["per"] - b["per"])
            if e < err and mirror < 0.1:
                best, err = (a, b), e
    if best is not None:
        out["eye_l"], out["eye_r"] = best[0]["loop"], best[1]["loop"]
        rest = [s for s in rest if s is not best[0] and s is not best[1]]
    out["other"] = [s["loop"] for s in rest]
    return out
