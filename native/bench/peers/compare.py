"""The core, the numpy peer and the scipy peer on one frame configuration, side by side.

The frames: every muscle FAP at 10% and then 9% of its range, alternating like consecutive
frames of a lively track (the core warm-starts between them, and so do the peers), under
`comparison_settings`, the configuration all three compute exactly.
"""

import numpy as np

from fapmuscle.core import _core

from . import numpy_peer
from .numpy_peer import NumpyPeer
from .problem import FrameProblem, comparison_settings

FRACTIONS = (0.1, 0.09)
NUMPY_REPEATS = (3, 5)  # the numpy peer's frames take seconds on big heads: fewer of them
# The stated agreement, relative to the frame's largest displacement: the scipy peer solves the
# core's very system (rounding only); numpy's CG stops at INNER_TOLERANCE, a little off.
SCIPY_AGREEMENT = 1e-9
NUMPY_AGREEMENT = 2e-3


def scipy_peer_class():
    """ScipyPeer, or None where scipy is not installed (python3-scipy, scripts/setup.sh)."""
    try:
        from .scipy_peer import ScipyPeer
    except ImportError:
        return None
    return ScipyPeer


def run(head, timed, repeats):
    """The peers' figures for `head`; timed(fn, repeats) -> (median wall ms, median cpu ms)."""
    problem = FrameProblem(head, comparison_settings())
    rig = _core.FaceRig(head.skin_vertices, head.skin_polygons, head.feature_points,
                        regions=head.regions, parts=head.parts, settings=problem.settings)
    frames = [problem.muscle_faps(f) for f in FRACTIONS]
    out = {}
    rig.evaluate(frames[1])
    out["core_same_ms"], out["core_same_cpu_ms"] = timed(
        lambda i: rig.evaluate(frames[i % 2]), repeats)
    out["core_same_iterations"] = int(rig.last_report["iterations"])
    peers = {"numpy": NumpyPeer(problem)}
    scipy = scipy_peer_class()
    out["scipy_ms"] = None
    if scipy is not None:
        peers["scipy"] = scipy(problem)
    for name, peer in peers.items():
        peer.frame(frames[1], warm=False)
        k = repeats if name == "scipy" else max(NUMPY_REPEATS[0], min(repeats, NUMPY_REPEATS[1]))
        out[f"{name}_ms"], out[f"{name}_cpu_ms"] = timed(lambda i: peer.frame(frames[i % 2]), k)
        out[f"{name}_repeats"] = k
        out[f"{name}_iterations"] = int(peer.iterations)
    out["ratio"] = out["numpy_ms"] / out["core_same_ms"]
    out["ratio_cpu"] = out["numpy_cpu_ms"] / out["core_same_cpu_ms"]
    if scipy is not None:
        out["scipy_ratio"] = out["scipy_ms"] / out["core_same_ms"]
    out["agreement"] = agreement(problem, rig, peers, frames[0])
    return out


def agreement(problem, rig, peers, faps):
    """How close the peers are to the core on one frame, each solved cold from its targets."""
    core_t = np.asarray(problem.probe.evaluate(faps)["skin"])
    rig.evaluate(np.zeros(len(faps)))  # back to neutral, so that the next frame starts cold
    core_x = np.asarray(rig.evaluate(faps)["skin"]).copy()
    pinned = ~problem.free
    out = {
        "max_displacement": float(np.linalg.norm(core_x - problem.rest, axis=1).max()),
        "zone_factor_residual": float(problem.zone_factor_residual),
        "target_max_diff": float(np.abs(core_t - problem.targets(faps)).max()),
        "core_iterations": int(rig.last_report["iterations"]),
        "tolerance": {"scipy": SCIPY_AGREEMENT, "numpy": NUMPY_AGREEMENT},
    }
    for name, peer in peers.items():
        x = peer.frame(faps, warm=False)
        out[name] = {
            "skin_max_diff": float(np.abs(core_x - x).max()),
            "skin_rms_diff": float(np.sqrt(((core_x - x) ** 2).sum(axis=1).mean())),
            "pinned_max_diff": float(np.abs(core_x[pinned] - x[pinned]).max()),
            "iterations": int(peer.iterations),
        }
    return out
