"""A straightforward numpy version of a rig frame, to measure the native core against.

Per frame it does what FaceRig.evaluate does for the muscles and the skin:
  1. muscle targets: for every muscle FAP, eq. 1-3 (docs/model.md) evaluated from `rig.muscles`
     over the vertices in its reach, summed per FAP, blended narrow/wide, scaled by the value;
  2. skin solve: the same energy (stretch springs on edges, the two diagonals of every quad, the
     data term), minimised by the same local/global scheme with the same stopping rule
     (largest vertex step / bounding-box diagonal < tolerance, at most max_iterations global
     steps), the global step by Jacobi-preconditioned conjugate gradients with np.add.at
     accumulation in place of the core's factorisation.

What it takes from the core instead of recomputing, because the bindings do not expose the
underlying data: per vertex of a FAP's reach, the zone factor (surface-distance gate, lip/side/
brow masks, region gain and the FAP's k: one scalar, found once by dividing the core's unit field
by the numpy eq. 1-3 sum, and checked to be a pure scale); the DPA base (jaw, eyelids).
The comparison therefore runs the core with settings that use only what numpy reproduces:
no anti-bending (k_b = 0: the virtual threads are not exposed), free_radius = 0 (solve all
skin), paired fields equal to the one-sided ones, and muscle FAPs only (no DPA motion); see
`comparison_settings`.

Agreement (`agreement`): the targets match the core's to rounding (1e-16) and the eq. 1-3 sum
is the core's field up to one scalar per vertex (residual 1e-15), pinned points match exactly;
the solved skin matches to the figures `agreement` reports (see native/bench/frame_vs_numpy.py).
Data weights follow FaceRig::build_solver: the narrow fields' reach and the jaw DPA's weights
(recovered from a thrust_jaw probe); the eyelid DPA's weights are not recoverable from outside
and stay 0 in numpy (a known, local difference around the eyes).
"""

import time

import numpy as np

from .core import _core

WIDE_SCALE = 3.5  # MuscleSettings::wide_scale (not bound): the wide copy's scale about the point


def comparison_settings():
    """RigSettings under which the core computes exactly what NumpyFrame reproduces."""
    s = _core.RigSettings()
    for name in _core.REGIONS:
        s.set_region(name, k_b=0.0)
    s.free_radius = 0.0
    s.fold_rounds = 0  # numpy has no fold relaxation; folded polygons are only counted
    # numpy probes each FAP's field alone; with mirrored FAPs active together the core would
    # switch to their paired fields, so those are made the same as the one-sided ones.
    s.muscles.paired_band = s.muscles.midline_band
    return s


def smoothstep(e0, e1, x):
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3 - 2 * t)


def muscle_sum(muscles, p):
    """Sum over muscles of gain * r(d) a(theta) * (v1 - p)/|v1 - p| (eq. 1-3, k left out)."""
    out = np.zeros_like(p)
    for m in muscles:
        v1 = np.asarray(m["v1"])
        axis = np.asarray(m["v2"]) - v1
        axis /= np.linalg.norm(axis)
        rel = p - v1
        d = np.linalg.norm(rel, axis=1)
        safe = np.where(d > 0, d, 1.0)
        cos_t = np.clip(rel @ axis / safe, -1.0, 1.0)
        theta = np.arccos(cos_t)
        rs, rf, phi = m["rs"], m["rf"], m["phi"]
        h = np.where(d <= rs, 1.0 - d / rs, np.where(d <= rf, (d - rs) / (rf - rs), 1.0))
        r = np.cos(np.pi / 2 * h)
        a = np.where(theta < phi / 2, np.cos(np.pi / 2 * 2 * theta / phi), 0.0)
        s = np.where((d > 0) & (d < rf), r * a, 0.0)
        out -= (m["gain"] * s / safe)[:, None] * rel
    return out


class _Fap:
    pass


class NumpyFrame:
    """Built from the rig's own inputs (the same mesh, feature points, regions and settings) and
    a rig built from them; `frame(faps, base)` returns the skin (#V, 3)."""

    def __init__(self, vertices, polygons, feature_points, regions, parts, settings):
        self.rest = np.ascontiguousarray(vertices, float)
        n = len(self.rest)
        self.settings = settings
        probe_settings = _core.RigSettings.from_dict(settings.to_dict())
        probe_settings.skin_solve = False
        probe = _core.FaceRig(self.rest, polygons, feature_points, regions=regions, parts=parts,
                              settings=probe_settings)
        self.rig_probe = probe
        table = _core.fap_table()
        fapu = probe.fapu
        fp_vertex = {k: v["vertex"] for k, v in feature_points.items()
                     if v.get("object", "skin") == "skin" and v.get("vertex") is not None
                     and v["vertex"] >= 0}
        by_fap = {}
        for m in probe.muscles:
            by_fap.setdefault(m["fap"], []).append(m)
        self.faps = []
        self.reach = np.zeros(n)
        self.max_factor_residual = 0.0
        for fap, muscles in sorted(by_fap.items()):
            row = table[fap - 1]
            f = _Fap()
            f.fap, f.muscles = fap, muscles
            f.unit = fapu[row["unit"]]
            f.vertex = fp_vertex[row["fdp"]]
            f.direction = np.zeros(3)
            f.direction[row["axis"]] = row["sign"]
            p0 = self.rest[f.vertex]
            # R of the placement (FapField::radius, the wide blend's scale): every placed muscle
            # has rf = rs + R (muscle_placement.cpp).
            f.radius = muscles[0]["rf"] - muscles[0]["rs"]
            f.wide_muscles = []
            for m in muscles:
                w = dict(m)
                w["v1"] = p0 + WIDE_SCALE * (np.asarray(m["v1"]) - p0)
                w["v2"] = p0 + WIDE_SCALE * (np.asarray(m["v2"]) - p0)
                w["rs"], w["rf"] = m["rs"] * WIDE_SCALE, m["rf"] * WIDE_SCALE
                f.wide_muscles.append(w)
            # Unit fields from the core: narrow where the wide blend is 0, wide where it is 1.
            small = 0.1 * f.radius / f.unit
            big = 2.0 * f.radius / f.unit
            # Data weight (the solver's reach) comes from the narrow field only, as in
            # FaceRig::build_solver (wide-only skin is held by free_radius there).
            f.narrow = self._zone(probe, fap, small, muscles, f, weights=True)
            f.wide = self._zone(probe, fap, big, f.wide_muscles, f, weights=False)
            self.faps.append(f)
        self._add_jaw_weights(probe, table)
        self._build_skin(polygons, feature_points, fp_vertex, regions)
        self._build_coupling(table)

    def _build_coupling(self, table):
        """Each FAP's unit field (narrow and wide) at every FAP's feature point, for the joint
        scaling of FAPs active together (docs/model.md, "FAPs active together")."""
        n = len(self.faps)
        self.cross = np.zeros((2, n, n, 3))  # [narrow/wide, point i, field j]
        for j, f in enumerate(self.faps):
            f.fdp = table[f.fap - 1]["fdp"]
            for w, ((idx, c), muscles) in enumerate(((f.narrow, f.muscles),
                                                     (f.wide, f.wide_muscles))):
                for i, g in enumerate(self.faps):
                    if g.vertex == f.vertex:
                        self.cross[w, i, j] = f.unit * f.direction
                        continue
                    k = np.searchsorted(idx, g.vertex)
                    if k < len(idx) and idx[k] == g.vertex:
                        self.cross[w, i, j] = c[k] * muscle_sum(muscles, self.rest[[g.vertex]])[0]
            if len(f.wide[0]) == 0:  # no wide field: the core uses the narrow one
                self.cross[1, :, j] = self.cross[0, :, j]

    def coupling_scales(self, values, shares):
        """Per FAP the factor on its value: the damped least squares that lands every active
        feature point where its own FAPs command (FapCoupling in native/rig)."""
        act = [j for j, v in enumerate(values) if v != 0]
        scale = np.ones(len(values))
        if len(act) < 2:
            return scale
        v = values[act]
        b = shares[act]
        A = np.empty((len(act), 3, len(act)))
        c = np.zeros((len(act), 3))
        for r, i in enumerate(act):
            A[r] = (v * ((1 - b) * self.cross[0, i, act].T + b * self.cross[1, i, act].T))
            for k, j in enumerate(act):
                if self.faps[j].fdp == self.faps[i].fdp:
                    c[r] += v[k] * self.faps[j].unit * self.faps[j].direction
        A = A.reshape(3 * len(act), len(act))
        M, rhs = A.T @ A, A.T @ c.ravel()
        d = 0.05 * (v * np.array([self.faps[j].unit for j in act])) ** 2
        M[np.diag_indices_from(M)] += d
        scale[act] = np.clip(np.linalg.solve(M, rhs + d), 0.0, 2.0)
        return scale

    def _add_jaw_weights(self, probe, table):
        """The jaw DPA's blend weights are data weights too (FaceRig::build_solver). thrust_jaw
        alone is a pure translation T blended by weight w: disp = w T, so w = disp.T / |T|^2."""
        if 14 in probe.unsupported_faps:
            return
        row = table[13]
        value = 10.0
        faps = np.zeros(68)
        faps[13] = value
        disp = np.asarray(probe.evaluate(faps)["skin"]) - self.rest
        T = np.zeros(3)
        T[row["axis"]] = row["sign"] * value * probe.fapu[row["unit"]]
        self.jaw_weight = np.clip(disp @ T / (T @ T), 0.0, 1.0)
        np.maximum(self.reach, self.jaw_weight, out=self.reach)

    def _zone(self, probe, fap, value, muscles, f, weights):
        faps = np.zeros(68)
        faps[fap - 1] = value
        field = (np.asarray(probe.evaluate(faps)["skin"]) - self.rest) / value
        idx = np.flatnonzero(np.abs(field).max(axis=1) > 0)
        idx = idx[idx != f.vertex]
        raw = muscle_sum(muscles, self.rest[idx])
        rr = np.einsum("ij,ij->i", raw, raw)
        keep = rr > 0
        idx, raw, rr = idx[keep], raw[keep], rr[keep]
        c = np.einsum("ij,ij->i", field[idx], raw) / rr
        # The core's field must be the numpy eq. 1-3 sum times one scalar per vertex.
        resid = np.abs(field[idx] - c[:, None] * raw).max(initial=0.0)
        self.max_factor_residual = max(self.max_factor_residual, resid / f.unit)
        if weights:
            reach = np.minimum(1.0, np.linalg.norm(field[idx], axis=1) / f.unit)
            np.maximum.at(self.reach, idx, reach)
            self.reach[f.vertex] = 1.0
        return idx, c

    def _build_skin(self, polygons, feature_points, fp_vertex, regions):
        rest = self.rest
        n = len(rest)
        regs = self.settings.to_dict()["regions"]
        names = list(_core.REGIONS)
        k_s = np.array([regs[r]["k_s"] for r in names])[regions]
        k_d = np.array([regs[r]["k_d"] for r in names])[regions]
        scale = np.array([regs[r]["rest_scale"] for r in names])[regions]
        edges = set()
        diags = []
        for poly in polygons:
            for i in range(len(poly)):
                a, b = int(poly[i]), int(poly[(i + 1) % len(poly)])
                edges.add((min(a, b), max(a, b)))
            if len(poly) == 4:
                diags += [(int(poly[0]), int(poly[2])), (int(poly[1]), int(poly[3]))]
        e = np.array(sorted(edges))
        d = np.array(diags, int).reshape(-1, 2)
        elen = np.linalg.norm(rest[e[:, 0]] - rest[e[:, 1]], axis=1)
        self.edge_scale = elen.mean()
        ij = np.vstack([e, d])
        k = np.concatenate([(k_s[e[:, 0]] + k_s[e[:, 1]]) / 2, (k_d[d[:, 0]] + k_d[d[:, 1]]) / 2])
        L = (scale[ij[:, 0]] + scale[ij[:, 1]]) / 2 * np.linalg.norm(
            rest[ij[:, 0]] - rest[ij[:, 1]], axis=1)
        keep = k > 0
        self.I, self.J = ij[keep, 0], ij[keep, 1]
        self.w, self.r = k[keep] / L[keep] ** 2, L[keep]
        self.mass = self.settings.data_weight * self.reach / self.edge_scale ** 2
        self.free = np.ones(n, bool)
        self.free[sorted(set(fp_vertex.values()))] = False
        diag = np.zeros(n)
        np.add.at(diag, self.I, self.w)
        np.add.at(diag, self.J, self.w)
        self.kdiag = diag + self.mass
        self.diagonal = np.linalg.norm(rest.max(axis=0) - rest.min(axis=0))
        self.x = rest.copy()
        self.prev_target = rest.copy()
        self.iterations = 0

    def targets(self, faps, base):
        """Muscle targets: base + sum over FAPs of value x (narrow (1 - b) + wide b)."""
        t = np.array(base, float)
        values = np.array([faps[f.fap - 1] for f in self.faps], float)
        shares = np.array([float(smoothstep(0.2 * f.radius, 1.2 * f.radius, abs(v * f.unit)))
                           for f, v in zip(self.faps, values)])
        scales = self.coupling_scales(values, shares)
        for f, v, b in zip(self.faps, values * scales, shares):
            if v == 0:
                continue
            for (idx, c), share, muscles in ((f.narrow, 1 - b, f.muscles),
                                             (f.wide, b, f.wide_muscles)):
                if share == 0 or len(idx) == 0:
                    continue
                t[idx] += (v * share * c)[:, None] * muscle_sum(muscles, self.rest[idx])
            t[f.vertex] += v * f.unit * f.direction
        return t

    def _apply_k(self, y):
        d = self.w[:, None] * (y[self.I] - y[self.J])
        out = self.mass[:, None] * y
        np.add.at(out, self.I, d)
        np.subtract.at(out, self.J, d)
        return out

    def _local_rhs(self, y, target):
        d = y[self.I] - y[self.J]
        length = np.linalg.norm(d, axis=1)
        wq = (self.w * self.r / np.where(length > 1e-300, length, 1.0))[:, None] * d
        rhs = self.mass[:, None] * target
        np.add.at(rhs, self.I, wq)
        np.subtract.at(rhs, self.J, wq)
        return rhs

    def solve(self, target, x, cg_max=5000):
        """Local/global minimisation from x, the core's stopping rule; returns (x, iterations)."""
        free = self.free
        x = x.copy()
        x[~free] = target[~free]
        limit2 = (self.settings.tolerance * self.diagonal) ** 2
        inv = np.where(free, 1.0 / self.kdiag, 0.0)[:, None]
        iterations, last = 0, False
        while True:
            rhs = self._local_rhs(x, target)
            g = np.where(free[:, None], rhs - self._apply_k(x), 0.0)  # minus the gradient
            jacobi2 = ((g * inv) ** 2).sum(axis=1).max()
            if last or jacobi2 <= limit2 or iterations >= self.settings.max_iterations:
                break
            # Global step: K y = rhs over the free vertices, pinned ones fixed (CG from x).
            y = x.copy()
            res = g
            z = res * inv
            p = z.copy()
            rz = (res * z).sum()
            # CG stops when the Jacobi step of its residual is a tenth of the outer tolerance:
            # the core's direct solve is exact, so the inner error must stay below what the
            # outer stopping rule can see.
            for _ in range(cg_max):
                if ((res * inv) ** 2).sum(axis=1).max() <= 0.01 * limit2:
                    break
                kp = np.where(free[:, None], self._apply_k(p), 0.0)
                alpha = rz / (p * kp).sum()
                y += alpha * p
                res -= alpha * kp
                z = res * inv
                rz, rz_old = (res * z).sum(), rz
                p = z + (rz / rz_old) * p
            step2 = ((y - x) ** 2).sum(axis=1).max()
            x = y
            iterations += 1
            last = step2 <= limit2
        return x, iterations

    def frame(self, faps):
        """One frame of muscle FAPs, warm-started like FaceRig.evaluate: -> skin (#V, 3)."""
        target = self.targets(faps, self.rest)
        step = np.abs(target - self.prev_target).max()
        motion = np.abs(self.prev_target - self.rest).max()
        start = self.x + (target - self.prev_target) if step <= 0.25 * motion else target
        self.prev_target = target
        self.x, self.iterations = self.solve(target, start)
        return self.x


    def muscle_faps(self, fraction):
        """Every muscle FAP at `fraction` of its range maximum, the others 0: (68,)."""
        f = np.zeros(68)
        table = _core.fap_table()
        for m in self.faps:
            f[m.fap - 1] = fraction * table[m.fap - 1]["range"][1]
        return f


def _timed(fn, repeats):
    """Median wall and process-CPU ms of fn(i) over repeats calls (process time: all threads)."""
    wall, cpu = [], []
    for i in range(repeats):
        w0, c0 = time.perf_counter(), time.process_time()
        fn(i)
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - w0)
    return 1e3 * float(np.median(wall)), 1e3 * float(np.median(cpu))


def _rig(h, settings):
    return _core.FaceRig(h.skin_vertices, h.skin_polygons, h.feature_points, regions=h.regions,
                         parts=h.parts, settings=settings)


def all_faps(fraction):
    """Every low-level FAP (3..68) at `fraction` of its range maximum: (68,)."""
    f = np.zeros(68)
    for row in _core.fap_table()[2:]:
        f[row["number"] - 1] = fraction * row["range"][1]
    return f


# Frames alternate between these fractions of each FAP's range maximum, like consecutive frames
# of a lively track (an identical repeated frame is already converged and costs no solve). A
# tenth of the (Greta editor) range is what the shared Xface and Greta tracks reach; at half of
# it every FAP at once drives the lips through each other and the brows past the eyes, a frame
# whose cost is that of fold relaxation giving up (docs/model.md, Folded polygons).
FRACTIONS = (0.1, 0.09)
VISEME = (4, 9, 40)  # a blend of two visemes
EXPRESSION = (2, 40, 0, 0)  # joy at 40/63


def run(head, repeats=5, numpy=True):
    """The figures of `bin/fapmuscle bench` for one sample head (see cli/benchmark.py)."""
    out = {"vertices": int(len(head.skin_vertices)), "repeats": int(repeats)}
    w0, c0 = time.perf_counter(), time.process_time()
    rig = _rig(head, _core.RigSettings())
    out["build_ms"] = 1e3 * (time.perf_counter() - w0)
    out["build_cpu_ms"] = 1e3 * (time.process_time() - c0)
    frames = [all_faps(f) for f in FRACTIONS]
    rig.evaluate(frames[1], VISEME, EXPRESSION)  # the first frame is a jump from neutral
    out["core_ms"], out["core_cpu_ms"] = _timed(
        lambda i: rig.evaluate(frames[i % 2], VISEME, EXPRESSION), repeats)
    out["core_iterations"] = rig.last_report["iterations"]
    out["numpy_ms"] = None
    if not numpy:
        return out

    # Side by side: the same frames of muscle FAPs under settings numpy reproduces exactly.
    settings = comparison_settings()
    nf = NumpyFrame(head.skin_vertices, head.skin_polygons, head.feature_points, head.regions,
                    head.parts, settings)
    same = _rig(head, settings)
    mframes = [nf.muscle_faps(f) for f in FRACTIONS]
    same.evaluate(mframes[1])
    nf.frame(mframes[1])
    out["core_same_ms"], out["core_same_cpu_ms"] = _timed(
        lambda i: same.evaluate(mframes[i % 2]), repeats)
    np_repeats = max(3, min(repeats, 5))  # numpy frames take seconds on big heads
    out["numpy_ms"], out["numpy_cpu_ms"] = _timed(lambda i: nf.frame(mframes[i % 2]), np_repeats)
    out["numpy_repeats"] = np_repeats
    out["core_same_iterations"] = int(same.last_report["iterations"])
    out["numpy_iterations"] = int(nf.iterations)  # global steps of the last timed frame
    out["ratio"] = out["numpy_ms"] / out["core_same_ms"]
    out["ratio_cpu"] = out["numpy_cpu_ms"] / out["core_same_cpu_ms"]
    out["agreement"] = agreement(nf, same, mframes[0])
    return out


def agreement(nf, rig, faps):
    """How close numpy is to the core on one frame: targets (no solve) and the solved skin."""
    core_t = np.asarray(nf.rig_probe.evaluate(faps)["skin"])
    disp = np.linalg.norm(core_t - nf.rest, axis=1).max()
    target_diff = np.abs(core_t - nf.targets(faps, nf.rest)).max()
    core_x = np.asarray(rig.evaluate(faps)["skin"]).copy()
    x = nf.frame(faps)
    pinned = ~nf.free
    return {
        "max_displacement": float(disp),
        "zone_factor_residual": float(nf.max_factor_residual),
        "target_max_diff": float(target_diff),
        "skin_max_diff": float(np.abs(core_x - x).max()),
        "skin_rms_diff": float(np.sqrt(((core_x - x) ** 2).sum(axis=1).mean())),
        "pinned_max_diff": float(np.abs(core_x[pinned] - x[pinned]).max()),
        "core_iterations": int(rig.last_report["iterations"]),
        "numpy_iterations": int(nf.iterations),
    }
