"""Test faces for detection (helpers, no tests): faces with their known feature points.

MediaPipe's canonical face (vertex i = landmark i), Candide-3 (FDPs read from its own FAP
annotations) and the project's sample head. Readers convert OBJ/WFM's Y-up, +Z-facing axes to
Blender's: (x, y, z) -> (x, -z, y)."""

import csv

import numpy as np
import pytest

# MediaPipe landmark -> FDP, checked against the coordinates (in Blender axes the face's left
# is +X, so MediaPipe's "left eye" landmarks 263/362/386/374 are the subject's left):
#   9.3 nose tip 4 (most forward), 2.1 chin bottom 152 (lowest midline point),
#   inner lips 13 (upper) / 14 (lower) / 308 (left corner) / 78 (right corner),
#   outer lips 0 (upper) / 17 (lower) / 291 (left corner) / 61 (right corner),
#   eyelid middles 386/374 (left upper/lower), 159/145 (right upper/lower),
#   eye corners 263 (left outer, 3.7), 362 (left inner, 3.11), 133 (right inner, 3.8),
#   33 (right outer, 3.12).
MEDIAPIPE_FDP = {"9.3": 4, "2.1": 152, "2.2": 13, "2.3": 14, "2.4": 308, "2.5": 78,
                 "8.1": 0, "8.2": 17, "8.3": 291, "8.4": 61, "3.1": 386, "3.3": 374,
                 "3.2": 159, "3.4": 145, "3.7": 263, "3.11": 362, "3.8": 133, "3.12": 33}


def to_blender(V):
    V = np.asarray(V, dtype=np.float64)
    return np.column_stack([V[:, 0], -V[:, 2], V[:, 1]])


def read_obj(path):
    V, F = [], []
    with open(path) as fh:
        for line in fh:
            t = line.split()
            if not t:
                continue
            if t[0] == "v":
                V.append([float(x) for x in t[1:4]])
            elif t[0] == "f":
                F.append([int(x.split("/")[0]) - 1 for x in t[1:]])
    return to_blender(V), F


def mediapipe(data):
    V, F = read_obj(data / "faces" / "mediapipe" / "canonical_face_model.obj")
    truth = {k: V[i] for k, i in MEDIAPIPE_FDP.items()}
    # pupils: the middle of each eye's corners and lids (the canonical mesh has no iris)
    truth["3.5"] = V[[263, 362, 386, 374]].mean(0)
    truth["3.6"] = V[[33, 133, 159, 145]].mean(0)
    return V, F, truth


def read_wfm(path):
    """Candide-3 .wfm: vertices, faces, and per FAP its list of (vertex, weights)."""
    lines = [ln.strip() for ln in open(path, encoding="latin-1")]

    def after(title):
        for k, ln in enumerate(lines):
            if ln.startswith("# " + title):
                return k + 1
        raise ValueError(f"{path}: no '# {title}' section")

    k = after("VERTEX LIST")
    n = int(lines[k])
    V = np.array([[float(x) for x in lines[k + 1 + j].split()] for j in range(n)])
    k = after("FACE LIST")
    m = int(lines[k])
    F = [[int(x) for x in lines[k + 1 + j].split()] for j in range(m)]
    stop = after("FAPs not implemented")
    faps = {}
    for k, ln in enumerate(lines[:stop]):
        head = ln[5:].split()
        if ln.startswith("# FAP") and head and head[0].isdigit():
            j = k + 1
            while not lines[j] or lines[j].startswith("#"):
                j += 1
            count = int(lines[j])
            rows = [lines[j + 1 + q].split() for q in range(count)]
            faps[int(head[0])] = [(int(r[0]), np.array([float(x) for x in r[1:]])) for r in rows]
    return to_blender(V), F, faps


def fap_feature_points(table_csv):
    """FAP number -> the FDP it moves (fap_table.csv's fp column; single points only)."""
    out = {}
    with open(table_csv) as fh:
        for row in csv.DictReader(fh):
            fp = row["fp_greta"].strip()
            if fp and "," not in fp:
                out[int(row["fap"])] = fp
    return out


def candide(data, table_csv):
    """Candide-3 with its FDPs: for each FAP, the vertices it moves with the largest weight
    (the midline one when the FDP is on the midline, else their centroid: the 4 pupil
    vertices, the 2 of a mid eyebrow)."""
    V, F, faps = read_wfm(data / "faces" / "candide3" / "candide3.wfm")
    truth = {}
    for fap, fp in fap_feature_points(table_csv).items():
        if fap not in faps or fp in truth:
            continue
        ent = faps[fap]
        top = max(np.abs(w).max() for _, w in ent)
        best = [v for v, w in ent if np.abs(w).max() >= top - 1e-9]
        mid = [v for v in best if abs(V[v][0]) < 1e-6]
        truth[fp] = V[mid[0]] if mid else V[best].mean(0)
    return V, F, truth


def rotation(axis, degrees):
    t = np.radians(degrees)
    c, s = np.cos(t), np.sin(t)
    return {"x": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
            "y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
            "z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])}[axis]


def errors(result, truth, width, M=None):
    """FDP -> distance of the detected point from the truth in % of the head width; M maps
    truth (Blender axes) to the detector's input (then the result is mapped back)."""
    Minv = np.eye(3) if M is None else np.linalg.inv(M)
    out = {}
    for fdp, t in truth.items():
        if fdp in result["points"]:
            co = np.asarray(result["points"][fdp]["co"]) @ Minv.T
            out[fdp] = 100.0 * np.linalg.norm(co - np.asarray(t)) / width
    return out


ALT_SHAPE = {"face_width": 1.3, "nose_length": 0.7, "eye_spacing": 1.2, "lip_thickness": 1.4,
             "jaw_width": 0.8}
# a wide face on a narrow jaw with a long nose: its temples stick out as far as its ears
WIDE_SHAPE = {"face_width": 1.15, "jaw_width": 0.9, "nose_length": 1.2}


@pytest.fixture(scope="session")
def sample_heads():
    """The project's sample head at two densities and two shapes, and a third shape at a middle
    density (skips if not importable)."""
    try:
        from fapmuscle.samplehead import generate
    except ImportError as exc:  # the generator lives in sample_scenes/, beside this checkout
        pytest.skip(f"sample_scenes/samplehead is not importable: {exc}")
    heads = {(n, name): generate(vertices=n, shape=shape)
             for n in (5000, 20000) for name, shape in (("default", {}), ("alt", ALT_SHAPE))}
    heads[(12000, "wide")] = generate(vertices=12000, shape=WIDE_SHAPE)
    return heads
