"""Which piece of a face is what, from its geometry alone (never its name).

The skin is the largest surface. Eyeballs are closed, round pieces in the eye openings (found as
the largest mirrored pair of round pieces when no feature points are given). Near an eyeball,
pieces lying on its surface are tear or occlusion shells and pieces standing off it are lashes.
Inside the mouth, a piece deeper than it is wide is the tongue, or the gums when it is as wide as
the teeth's arch; the others are teeth, upper or lower by the widest gap between them.
Positions are in face axes (the face's left at +X, looking along -Y, +Z up)."""

import numpy as np

ROUND = 0.85             # roundness of an eyeball (1 - std/mean of the distance to its centre)
EYE_RADIUS = (0.12, 0.45)  # eyeball radius, in eye separations
EYE_REACH = 0.35         # an eyeball's centre lies this close to the eye, seen from the front
NEAR_EYE = 0.75          # shells and lashes lie this close to an eyeball's centre
SHELL_REACH = 1.37       # a shell keeps within this many eyeball radii of its centre
MOUTH_BOX = (0.8, 0.75)  # mouth region half-width, half-height (eye separations)
MOUTH_DROP = 1.05        # without points: the mouth lies this far below the eyes (separations)
GUM_WRAP = 0.95          # gums are as wide as the teeth's arch (a tongue lies inside it)
GUM_SPAN = 0.2           # without teeth: gums reach this far above and below the lip line
TONGUE_DEPTH = 1.1       # a tongue is deeper (along y) than this times its width
TONGUE_WIDTH = 0.3       # and wider than this (eye separations): a single tooth is not


def classify(pieces, anchors=None):
    """[(kind, confidence)] for `pieces` (pieces.Piece, face axes) in their order. anchors:
    {"eye_l", "eye_r", "mouth"} positions from feature points (any may be missing)."""
    kinds = [("other", 0.3)] * len(pieces)
    if not pieces:
        return kinds
    skin = _skin(pieces)
    kinds[skin] = ("skin", _skin_confidence(pieces, skin))
    rest = [i for i in range(len(pieces)) if i != skin]
    eyes = _eye_anchors(pieces, rest, anchors or {})
    if eyes is None:
        return kinds
    es = float(np.linalg.norm(eyes[0] - eyes[1]))
    balls = {}
    for i in rest:
        side, conf = _eyeball(pieces[i].shape, eyes, es)
        if conf > 0:
            kinds[i] = (side, conf)
            balls.setdefault(side, []).append(pieces[i])
    mouth = _mouth(anchors or {}, eyes, es)
    mouth_items = []
    for i in rest:
        if kinds[i][0] in ("eyeball_l", "eyeball_r"):
            continue
        near = _near_eye(pieces[i], balls, es)
        if near is not None:
            kinds[i] = near
        elif _in_mouth(pieces[i].shape, mouth, es):
            mouth_items.append(i)
    for i, kind in _mouth_kinds(pieces, mouth_items, mouth, es).items():
        kinds[i] = kind
    return kinds


def _ramp(x, bad, good):
    """0 at `bad`, 1 at `good`, linear between (either order)."""
    return float(np.clip((x - bad) / (good - bad), 0.0, 1.0))


def _skin(pieces):
    return int(np.argmax([p.shape["area"] for p in pieces]))


def _skin_confidence(pieces, skin):
    areas = sorted((p.shape["area"] for p in pieces), reverse=True)
    second = areas[1] / areas[0] if len(areas) > 1 else 0.0
    open_bonus = 0.0 if pieces[skin].shape["closed"] else 0.1
    return round(min(1.0, 0.5 + 0.5 * (1.0 - second) + open_bonus), 3)


def _eye_anchors(pieces, rest, anchors):
    """(eye_l, eye_r) centres: from the anchors, else the largest mirrored pair of round pieces."""
    if anchors.get("eye_l") is not None and anchors.get("eye_r") is not None:
        return np.asarray(anchors["eye_l"], float), np.asarray(anchors["eye_r"], float)
    round_ = [i for i in rest if pieces[i].shape["closed"] and pieces[i].shape["roundness"] > ROUND]
    best, best_r = None, 0.0
    for a in round_:
        for b in round_:
            sa, sb = pieces[a].shape, pieces[b].shape
            if sa["centre"][0] <= sb["centre"][0]:
                continue
            sep = sa["centre"][0] - sb["centre"][0]
            mirror = np.abs(sa["centre"] - sb["centre"] * [-1, 1, 1])
            r = min(sa["radius"], sb["radius"])
            if mirror.max() < 0.1 * sep and r > max(sa["radius"], sb["radius"]) * 0.8 and \
                    EYE_RADIUS[0] < r / sep < EYE_RADIUS[1] and r > best_r:
                best, best_r = (sa["centre"], sb["centre"]), r
    return best


def _eyeball(s, eyes, es):
    """(part name, confidence) when the piece is an eyeball, else (None, 0)."""
    side = 0 if s["centre"][0] > 0.5 * (eyes[0][0] + eyes[1][0]) else 1
    d = float(np.linalg.norm((s["centre"] - eyes[side])[[0, 2]])) / es  # eye points sit in front
    r = s["radius"] / es
    if not s["closed"] or s["roundness"] < ROUND or not EYE_RADIUS[0] < r < EYE_RADIUS[1] \
            or d > EYE_REACH:
        return None, 0.0
    conf = 0.6 + 0.4 * min(_ramp(s["roundness"], ROUND, 0.95), _ramp(d, EYE_REACH, 0.1))
    return ("eyeball_l", "eyeball_r")[side], round(conf, 3)


def _near_eye(piece, balls, es):
    """('shell' | 'lashes', confidence) for an open piece by an eyeball, else None."""
    s = piece.shape
    if s["closed"]:
        return None
    for side in balls.values():
        ball = max(side, key=lambda p: p.shape["radius"])
        c, r = ball.shape["centre"], ball.shape["radius"]
        if np.linalg.norm(s["centre"] - c) > NEAR_EYE * es:
            continue
        reach = float(np.linalg.norm(piece.vertices - c, axis=1).max()) / r
        if reach < SHELL_REACH:
            return "shell", round(0.5 + 0.5 * _ramp(reach, SHELL_REACH, 1.15), 3)
        return "lashes", round(0.5 + 0.5 * _ramp(reach, SHELL_REACH, 1.5), 3)
    return None


def _mouth(anchors, eyes, es):
    """The mouth's centre: the lip points', else below the eyes' midpoint."""
    if anchors.get("mouth") is not None:
        return np.asarray(anchors["mouth"], float)
    return 0.5 * (eyes[0] + eyes[1]) - np.array([0.0, 0.0, MOUTH_DROP * es])


def _in_mouth(s, mouth, es):
    """Within the mouth's box seen from the front (its depth is left out: detected lip points
    may lie anywhere from the lips to the back of the mouth)."""
    d = np.abs(s["centre"] - mouth) / es
    return d[0] < MOUTH_BOX[0] and d[2] < MOUTH_BOX[1]


def _mouth_kinds(pieces, items, mouth, es):
    """{piece: (kind, confidence)} for the pieces inside the mouth: the deep ones are the tongue,
    or the gums when they wrap the teeth's arch (as wide as it) or, without teeth, reach above
    and below the lip line; the others are teeth."""
    c = mouth
    out, deep, teeth = {}, [], []
    for i in items:
        s = pieces[i].shape
        width, depth = s["hi"][0] - s["lo"][0], s["hi"][1] - s["lo"][1]
        (deep if depth > TONGUE_DEPTH * width and width > TONGUE_WIDTH * es else teeth).append(i)
    z = np.array([pieces[i].shape["centre"][2] for i in teeth])
    split, gap = _split_height(z, c[2])
    for i, zi in zip(teeth, z):
        conf = 0.5 + 0.4 * _ramp(gap / es, 0.0, 0.1)
        out[i] = ("teeth_upper" if zi > split else "teeth_lower", round(conf, 3))
    arch = np.ptp(np.vstack([pieces[i].vertices for i in teeth])[:, 0]) if teeth else 0.0
    for i in deep:
        s = pieces[i].shape
        width, depth = s["hi"][0] - s["lo"][0], s["hi"][1] - s["lo"][1]
        if arch > 0:
            wrap = width / arch
            gums, conf = wrap > GUM_WRAP, 0.5 + 0.5 * _ramp(abs(wrap - GUM_WRAP), 0.0, 0.1)
        else:
            span = min(s["hi"][2] - c[2], c[2] - s["lo"][2]) / es
            gums, conf = span > GUM_SPAN, 0.5 + 0.5 * _ramp(abs(span - GUM_SPAN), 0.0, GUM_SPAN)
        if not gums:
            conf = min(conf, 0.5 + 0.5 * _ramp(depth / width, TONGUE_DEPTH, 1.4))
        out[i] = ("gums" if gums else "tongue", round(conf, 3))
    return out


def _split_height(z, fallback):
    """The height between the upper and lower teeth (the widest gap of their centres) and the gap;
    with fewer than two pieces, `fallback` and no gap."""
    if len(z) < 2:
        return fallback, 0.0
    s = np.sort(z)
    k = int(np.argmax(np.diff(s)))
    return 0.5 * (s[k] + s[k + 1]), float(s[k + 1] - s[k])
