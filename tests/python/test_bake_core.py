"""The bake helpers of _core from plain Python: SVD basis, mix error, rigid fit."""

import numpy as np
import pytest


def _frames(core_rng, f, n, rank, noise=0.0):
    shapes = core_rng.normal(size=(rank, n, 3))
    w = core_rng.normal(size=(f, rank))
    d = np.einsum("fk,knc->fnc", w, shapes)
    return (d + noise * core_rng.normal(size=d.shape)).astype(np.float32)


@pytest.fixture
def rng():
    return np.random.default_rng(7)


def test_svd_basis_reconstructs_within_the_bound(core, rng):
    d = _frames(rng, 50, 120, 6, noise=1e-3)
    for bound in (0.5, 0.05, 0.005):
        r = core.svd_basis(d, bound, 64)
        k = r["rank"]
        assert r["basis"].shape == (k, 120, 3) and r["coeffs"].shape == (50, k)
        rec = np.einsum("fk,knc->fnc", r["coeffs"], r["basis"])
        err = np.linalg.norm(rec - d, axis=2)
        assert err.max() <= bound * (1 + 1e-6)
        assert err.max() == pytest.approx(r["max_error"], rel=1e-5, abs=1e-9)
        assert err.mean() == pytest.approx(r["mean_error"], rel=1e-5, abs=1e-9)
        assert r["bound_met"]
        assert r["max_error"] <= r["guaranteed_bound"] * (1 + 1e-6)  # sigma_{k+1} bounds any vertex
    assert core.svd_basis(d, 1e-9, 64)["rank"] > core.svd_basis(d, 0.5, 64)["rank"]


def test_svd_basis_accepts_flat_frames_and_rejects_bad_shapes(core, rng):
    d = _frames(rng, 10, 20, 2)
    a = core.svd_basis(d, 1e-4, 8)
    b = core.svd_basis(d.reshape(10, 60), 1e-4, 8)
    assert a["rank"] == b["rank"] == 2
    with pytest.raises(ValueError):
        core.svd_basis(np.zeros((3, 4), np.float32), 1e-3, 4)
    with pytest.raises(ValueError):
        core.svd_basis(np.zeros((0, 2, 3), np.float32), 1e-3, 4)
    with pytest.raises(ValueError):
        core.svd_basis(d, -1.0, 4)


def test_mix_error_matches_numpy(core, rng):
    f, n, k = 70, 40, 5
    neutral = rng.normal(size=(n, 3))
    basis = rng.normal(size=(k, n, 3))
    coeffs = rng.normal(size=(f, k))
    exact = neutral + np.einsum("fk,knc->fnc", coeffs, basis) + 0.01 * rng.normal(size=(f, n, 3))
    r = core.mix_error(exact, neutral, basis, coeffs)
    err = np.linalg.norm(exact - neutral - np.einsum("fk,knc->fnc", coeffs, basis), axis=2)
    assert r["max"] == pytest.approx(err.max())
    assert r["mean"] == pytest.approx(err.mean())
    np.testing.assert_allclose(r["frame_max"], err.max(axis=1))
    with pytest.raises(ValueError):
        core.mix_error(exact, neutral, basis, coeffs[:, :3])
    with pytest.raises(ValueError):
        core.mix_error(exact, neutral[:5], basis, coeffs)


def test_rigid_fit_recovers_the_motion_of_each_frame(core, rng):
    rest = rng.normal(size=(60, 3))
    angles = np.linspace(0, 1.2, 4)
    posed, rots = [], []
    for a in angles:
        c, s = np.cos(a), np.sin(a)
        r = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
        rots.append(r)
        posed.append(rest @ r.T + np.array([a, 2 * a, -a]))
    out = core.rigid_fit(rest, np.array(posed))
    np.testing.assert_allclose(out["rotations"], np.array(rots), atol=1e-10)
    np.testing.assert_allclose(out["translations"][:, 1], 2 * angles, atol=1e-10)
    assert out["max_residual"].max() < 1e-10
    with pytest.raises(ValueError):
        core.rigid_fit(rest, np.array(posed)[:, :10])
