"""Where the eyes, mouth and chin are, from feature points, and the face's axes they give."""

import numpy as np

# In an upright face the mouth lies ahead of the eyes: the line from the eyes down to the mouth
# leans forward by this much (19.5 degrees on ICT's head, 18.9 on MakeHuman's)
MOUTH_LEAN = np.radians(19.0)
SITES = {"eye_l": (("3.5",), ("3.7", "3.11")), "eye_r": (("3.6",), ("3.8", "3.12")),
         "mouth": (("8.1", "8.2"), ("2.2", "2.3"), ("8.3", "8.4")), "chin": (("2.1",),)}


def anchors(points):
    """{"eye_l", "eye_r", "mouth", "chin"} from {fdp: (x, y, z)} (the first complete option of
    each, a mean of its points); missing ones None."""
    out = {}
    for name, options in SITES.items():
        keys = next((k for k in options if all(p in points for p in k)), None)
        out[name] = None if keys is None else \
            np.mean([np.asarray(points[k], dtype=np.float64) for k in keys], axis=0)
    return out


def rotation(points):
    """(3,3) rotation into face axes (rows: the face's left, back, up) from the eyes and the
    mouth or chin (leaning MOUTH_LEAN), or None when the points do not hold them."""
    a = anchors(points)
    low = a["mouth"] if a["mouth"] is not None else a["chin"]
    if a["eye_l"] is None or a["eye_r"] is None or low is None:
        return None
    x = a["eye_l"] - a["eye_r"]
    up = 0.5 * (a["eye_l"] + a["eye_r"]) - low
    if np.linalg.norm(x) == 0 or np.linalg.norm(np.cross(x, up)) == 0:
        return None
    x /= np.linalg.norm(x)
    z = up - (up @ x) * x
    z /= np.linalg.norm(z)
    z = np.cos(MOUTH_LEAN) * z - np.sin(MOUTH_LEAN) * np.cross(z, x)
    return np.array([x, np.cross(z, x), z])
