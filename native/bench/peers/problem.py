"""One rig frame as plain arrays, read from the core once: the peers' shared ground.

What the core computes per frame, the peers compute from this too:
  1. muscle targets: each muscle FAP's unit fields (narrow and wide, eq. 1-3 times the core's zone
     factor), computed once here; per frame the values, the wide share (`_core.wide_blend`) and
     the joint scaling of FAPs active together (`coupling_scales`, FapCoupling) weight them,
     and one np.bincount adds them up;
  2. skin solve: the same energy (stretch springs on edges and quad diagonals, the data term),
     local/global with the core's stopping rule (`solve`); the peers differ only in the global
     step they pass in.
Constants come from the core: settings through RigSettings, the wide share and the coupling's
damping and clamp through `_core.wide_blend`, `_core.COUPLING_DAMPING` and
`_core.COUPLING_MAX_SCALE`.

Under `comparison_settings` the core computes exactly this: no anti-bending (its virtual threads
are not exposed), all skin solved (free_radius 0), the plain iteration (no Anderson acceleration), no fold relaxation, paired fields equal to the
one-sided ones, eyelid data weights at their smallest reach; muscle FAPs only (no DPA motion).
"""

import numpy as np

from fapmuscle import fap_names
from fapmuscle.core import _core

EYELID_REACH = 1.0001  # just above the core's lower bound (1): the lids' data weights vanish
PROBE_NARROW = 0.1  # probe values, in field radii: the wide share is 0 here ...
PROBE_WIDE = 2.0  # ... and 1 here (checked against _core.wide_blend)


def comparison_settings(**overrides):
    """RigSettings under which the core computes exactly what FrameProblem reproduces."""
    s = _core.RigSettings()
    for name in _core.REGIONS:
        s.set_region(name, k_b=0.0)
    s.free_radius = 0.0
    s.anderson_window = 0  # the plain local/global iteration, as the peers do it
    s.fold_rounds = 0  # no fold relaxation; folded polygons are only counted
    # Fields are probed one FAP at a time; with mirrored FAPs active together the core would
    # switch to their paired fields, so those are made the same as the one-sided ones.
    s.muscles.paired_band = s.muscles.midline_band
    s.muscles.paired_reach = 0.0  # nor does a paired wide field stop at the midline
    s.dpa.eyelid_reach = EYELID_REACH
    for key, value in overrides.items():
        setattr(s, key, value)
    return s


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
        theta = np.arccos(np.clip(rel @ axis / safe, -1.0, 1.0))
        rs, rf, phi = m["rs"], m["rf"], m["phi"]
        h = np.where(d <= rs, 1.0 - d / rs, np.where(d <= rf, (d - rs) / (rf - rs), 1.0))
        a = np.where(theta < phi / 2, np.cos(np.pi * theta / phi), 0.0)
        s = np.where((d > 0) & (d < rf), np.cos(np.pi / 2 * h) * a, 0.0)
        out -= (m["gain"] * s / safe)[:, None] * rel
    return out


def scatter3(index3, values, n):
    """Row sums of values (k, 3) into n rows; index3 = 3 * rows[:, None] + (0, 1, 2), flattened."""
    return np.bincount(index3, values.ravel(), 3 * n).reshape(n, 3)


def rows3(rows):
    return (3 * np.asarray(rows)[:, None] + np.arange(3)).ravel()


class FrameProblem:
    """The skin and the muscle fields of the sample head `head` under `settings`."""

    def __init__(self, head, settings):
        self.rest = np.ascontiguousarray(head.skin_vertices, float)
        self.n = len(self.rest)
        self.settings = settings
        probe_settings = _core.RigSettings.from_dict(settings.to_dict())
        probe_settings.skin_solve = False
        self.probe = _core.FaceRig(self.rest, head.skin_polygons, head.feature_points,
                                   regions=head.regions, parts=head.parts,
                                   settings=probe_settings)
        self.reach = np.zeros(self.n)
        self.zone_factor_residual = 0.0
        self._build_fields(head.feature_points)
        self._add_jaw_weights()
        self._build_skin(head.skin_polygons, head.feature_points, head.regions)

    # -- muscle targets --------------------------------------------------------------------
    def _build_fields(self, feature_points):
        table, fapu = _core.fap_table(), self.probe.fapu
        by_fap = {}
        for m in self.probe.muscles:
            by_fap.setdefault(m["fap"], []).append(m)
        self.fap_numbers = np.array(sorted(by_fap))
        self.units, self.radii, self.points = [], [], []
        fields = []  # (field id, vertices, unit displacements): narrow 2k, wide 2k + 1
        for k, fap in enumerate(self.fap_numbers):
            muscles = by_fap[fap]
            unit = fapu[table[fap - 1]["unit"]]
            radius = muscles[0]["rf"] - muscles[0]["rs"]  # every placed muscle has rf = rs + R
            assert _core.wide_blend(PROBE_NARROW * radius, radius) == 0.0
            assert _core.wide_blend(PROBE_WIDE * radius, radius) == 1.0
            point = feature_points[table[fap - 1]["fdp"]]["vertex"]
            narrow = self._probe_field(fap, PROBE_NARROW * radius / unit, muscles, point)
            wide = self._probe_field(fap, PROBE_WIDE * radius / unit)
            reach = np.minimum(1.0, np.linalg.norm(narrow[1], axis=1) / unit)
            np.maximum.at(self.reach, narrow[0], reach)  # the data weight: narrow fields' reach
            fields += [(2 * k, *narrow), (2 * k + 1, *wide)]
            self.units.append(unit)
            self.radii.append(radius)
            self.points.append(table[fap - 1]["fdp"])
        self.units, self.radii = np.array(self.units), np.array(self.radii)
        self.field_id = np.concatenate([np.full(len(v), f) for f, v, _ in fields])
        self.field_rows3 = rows3(np.concatenate([v for _, v, _ in fields]))
        self.field_disp = np.concatenate([d for _, _, d in fields])
        self._build_coupling(fields, feature_points)

    def _probe_field(self, fap, value, muscles=None, point=None):
        """The core's unit field of one FAP at `value` (no skin solve): (vertices, (m, 3)).
        With `muscles`, also checks that off the feature point `point` (moved by the FAP
        directly) it is numpy's eq. 1-3 sum times one scalar per vertex."""
        faps = np.zeros(68)
        faps[fap - 1] = value
        field = (np.asarray(self.probe.evaluate(faps)["skin"]) - self.rest) / value
        idx = np.flatnonzero(np.abs(field).max(axis=1) > 0)
        if muscles is not None:
            raw = muscle_sum(muscles, self.rest[idx])
            rr = np.einsum("ij,ij->i", raw, raw)
            c = np.einsum("ij,ij->i", field[idx], raw) / np.where(rr > 0, rr, 1.0)
            on = (rr > 0) & (idx != point)
            resid = np.abs(field[idx][on] - c[on, None] * raw[on]).max(initial=0.0)
            scale = np.abs(field[idx][on]).max(initial=1.0)
            self.zone_factor_residual = max(self.zone_factor_residual, resid / scale)
        return idx, field[idx]

    def _build_coupling(self, fields, feature_points):
        """Each field at every FAP's feature point: the joint scaling's matrix (FapCoupling)."""
        n = len(self.fap_numbers)
        point_vertex = [feature_points[p]["vertex"] for p in self.points]
        at = np.zeros((2, n, n, 3))  # [narrow/wide, point of FAP i, field of FAP j]
        for f, idx, disp in fields:
            j, w = divmod(f, 2)
            k = np.searchsorted(idx, point_vertex)
            hit = (k < len(idx)) & (idx[np.minimum(k, len(idx) - 1)] == point_vertex)
            at[w, hit, j] = disp[k[hit]]
        self.cross = at
        self.own = at[0, np.arange(n), np.arange(n)]
        self.same_point = np.array(self.points)[:, None] == np.array(self.points)[None, :]
        # A field that moves no other point's FAP's point leaves the scaling at 1.
        self.coupled = (np.abs(at).sum(axis=(0, 3)) * ~self.same_point).sum(axis=0) > 0

    def coupling_scales(self, values, shares):
        """Per FAP the factor on its value: the damped least squares that lands every active
        feature point where its own FAPs command (FapCoupling::scales)."""
        scale = np.ones(len(values))
        act = np.flatnonzero((values != 0) & (np.linalg.norm(self.own, axis=1) > 0))
        if len(act) < 2 or not self.coupled[act].any():
            return scale
        v, b = values[act], shares[act]
        sub = np.ix_(act, act)
        A = v[None, :, None] * ((1 - b)[None, :, None] * self.cross[0][sub]
                                + b[None, :, None] * self.cross[1][sub])  # [i, j, xyz]
        c = (self.same_point[sub][:, :, None] * (v[:, None] * self.own[act])[None]).sum(axis=1)
        # Only the axes each point's own active FAPs command are rows (an axis none speaks for
        # is free).
        commanded = (self.same_point[sub][:, :, None] * np.abs(self.own[act])[None]).sum(axis=1)
        A = A * (commanded > 0)[:, None, :]
        A = A.transpose(0, 2, 1).reshape(3 * len(act), len(act))
        d = _core.COUPLING_DAMPING * ((v[:, None] * self.own[act]) ** 2).sum(axis=1)
        M = A.T @ A + np.diag(d)
        scale[act] = np.clip(np.linalg.solve(M, A.T @ c.ravel() + d), 0.0,
                              _core.COUPLING_MAX_SCALE)
        return scale

    def targets(self, faps):
        """Muscle targets of a frame of muscle FAPs: rest + the weighted unit fields (#V, 3)."""
        values = np.asarray(faps, float)[self.fap_numbers - 1]
        shares = np.array([_core.wide_blend(a, r)
                           for a, r in zip(values * self.units, self.radii)])
        shares[values == 0] = 0.0
        v = values * self.coupling_scales(values, shares)
        coeff = np.column_stack([v * (1 - shares), v * shares]).ravel()  # field 2k, 2k + 1
        contrib = self.field_disp * coeff[self.field_id][:, None]
        return self.rest + scatter3(self.field_rows3, contrib, self.n)

    # -- skin ------------------------------------------------------------------------------
    def _add_jaw_weights(self):
        """The jaw's blend weights are data weights too (FaceRig::build_solver): thrust_jaw alone
        is a translation T blended by weight w, so w = disp . T / |T|^2."""
        thrust = fap_names.NUMBER["thrust_jaw"]
        if thrust in self.probe.unsupported_faps:
            return
        row = fap_names.TABLE[thrust - 1]
        value = 10.0
        faps = fap_names.zeros()
        faps[thrust - 1] = value
        disp = np.asarray(self.probe.evaluate(faps)["skin"]) - self.rest
        T = np.zeros(3)
        T[row["axis"]] = row["sign"] * value * self.probe.fapu[row["unit"]]
        np.maximum(self.reach, np.clip(disp @ T / (T @ T), 0.0, 1.0), out=self.reach)

    def _build_skin(self, polygons, feature_points, regions):
        """Springs (I, J, w = k / L^2, r = L), data masses and pinned vertices (SkinSolver)."""
        rest, n = self.rest, self.n
        regs = self.settings.to_dict()["regions"]
        per_region = {key: np.array([regs[r][key] for r in _core.REGIONS])[regions]
                      for key in ("k_s", "k_d", "rest_scale")}
        edges, diags = set(), []
        for poly in polygons:
            for i in range(len(poly)):
                a, b = int(poly[i]), int(poly[(i + 1) % len(poly)])
                edges.add((min(a, b), max(a, b)))
            if len(poly) == 4:
                diags += [(int(poly[0]), int(poly[2])), (int(poly[1]), int(poly[3]))]
        e = np.array(sorted(edges))
        d = np.array(diags, int).reshape(-1, 2)
        edge_scale = np.linalg.norm(rest[e[:, 0]] - rest[e[:, 1]], axis=1).mean()
        ij = np.vstack([e, d])
        k = np.concatenate([per_region["k_s"][e].mean(axis=1), per_region["k_d"][d].mean(axis=1)])
        L = per_region["rest_scale"][ij].mean(axis=1) * np.linalg.norm(
            rest[ij[:, 0]] - rest[ij[:, 1]], axis=1)
        keep = k > 0
        self.I, self.J = ij[keep, 0], ij[keep, 1]
        self.w, self.wr = k[keep] / L[keep] ** 2, k[keep] / L[keep]
        self.spring_rows3 = rows3(np.concatenate([self.I, self.J]))
        self.mass = self.settings.data_weight * self.reach / edge_scale ** 2
        self.free = np.ones(n, bool)
        pinned = [p["vertex"] for p in feature_points.values()
                  if p.get("object", "skin") == "skin" and p.get("vertex") is not None
                  and p["vertex"] >= 0]
        self.free[pinned] = False
        self.kdiag = self.mass + np.bincount(self.I, self.w, n) + np.bincount(self.J, self.w, n)
        self.inv_kdiag = np.where(self.free, 1.0 / self.kdiag, 0.0)[:, None]
        self.limit2 = (self.settings.tolerance
                       * np.linalg.norm(rest.max(axis=0) - rest.min(axis=0))) ** 2

    def minus_gradient(self, x, target):
        """The local step at x folded into minus the energy gradient over the free vertices:
        sum w A^T (q - A x) + M (target - x), pinned rows 0."""
        dx = x[self.I] - x[self.J]
        length = np.linalg.norm(dx, axis=1)
        s = (self.wr / np.where(length > 1e-300, length, 1.0) - self.w)[:, None] * dx
        g = scatter3(self.spring_rows3, np.concatenate([s, -s]), self.n)
        g += self.mass[:, None] * (target - x)
        g[~self.free] = 0.0
        return g

    def solve(self, target, x, global_step):
        """Local/global from x with the core's stopping rule (SkinSolver::solve): stop when the
        Jacobi step of the gradient, or the last global step, is under tolerance x the rest
        diagonal, or after max_iterations global steps. global_step(x, g) -> x + K^-1 g over
        the free vertices. Returns (x, global steps)."""
        x = np.where(self.free[:, None], x, target)
        iterations, last = 0, False
        while True:
            g = self.minus_gradient(x, target)
            jacobi2 = ((g * self.inv_kdiag) ** 2).sum(axis=1).max()
            if last or jacobi2 <= self.limit2 or iterations >= self.settings.max_iterations:
                return x, iterations
            y = global_step(x, g)
            last = ((y - x) ** 2).sum(axis=1).max() <= self.limit2
            x = y
            iterations += 1

    def muscle_faps(self, fraction):
        """Every muscle FAP at `fraction` of its range maximum, the others 0: (68,)."""
        f = np.zeros(68)
        table = _core.fap_table()
        for fap in self.fap_numbers:
            f[fap - 1] = fraction * table[fap - 1]["range"][1]
        return f


class Peer:
    """A peer's per-frame state; subclasses give global_step(x, g) -> x + K^-1 g."""

    def __init__(self, problem):
        self.p = problem
        self.x = problem.rest.copy()
        self.prev_target = problem.rest.copy()
        self.iterations = 0

    def frame(self, faps, warm=True):
        """One frame: warm: from the previous solution moved by how the targets moved (as the
        core does between close frames); else from the targets. -> skin (#V, 3)."""
        target = self.p.targets(faps)
        start = self.x + (target - self.prev_target) if warm else target
        self.prev_target = target
        self.x, self.iterations = self.p.solve(target, start, self.global_step)
        return self.x
