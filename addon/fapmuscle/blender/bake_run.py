"""One bake, as a generator of progress fractions so that a modal operator can run it a slice at
a time (and Esc can stop it) while headless jobs run it to the end. Nothing in the scene changes
until bake_write.write() at the very end."""

import sys
import time

import numpy as np

from ..errors import FapmuscleError
from ..fap_names import zeros
from . import bake_basis, bake_exact, bake_parts, bake_source, rig_store

DEFAULTS = dict(mode="AUTO", frame_start=None, frame_end=None, tolerance=2e-4, max_shapes=128,
                parts=True)
MAX_SHAPES_LIMIT = 512  # the most shape keys a bake offers (the panel's range, the fix's ceiling)
# AUTO (the default) keeps the FAP basis when its linear mix stays within the tolerance of the
# exact solve at every frame, and bakes exact otherwise: the bake plays back what the preview
# shows either way.
MODES = ("AUTO", "BASIS", "EXACT")
# Why 2e-4 of the head diagonal: the skin solve itself stops at a step of 1e-4 of the mesh and is
# warm-started, so the same frame reached from different histories differs by several 1e-4; a
# tighter bake bound would store solver noise in extra shapes.


class Phases:
    """Wall and CPU seconds per phase of a bake (the machine may be shared: CPU tells the cost)."""

    def __init__(self):
        self.wall, self.cpu = {}, {}
        self._name = None

    def start(self, name):
        self.stop()
        self._name, self._t, self._c = name, time.perf_counter(), time.process_time()

    def stop(self):
        if self._name is not None:
            n = self._name
            self.wall[n] = self.wall.get(n, 0.0) + time.perf_counter() - self._t
            self.cpu[n] = self.cpu.get(n, 0.0) + time.process_time() - self._c
            self._name = None

    def report(self):
        return {n: dict(wall=round(self.wall[n], 3), cpu=round(self.cpu[n], 3)) for n in self.wall}


class BakeResult:
    """What bake_write writes: the skin's KeySet, {part: (Object, KeySet, stats)}, the frames, and
    the report's numbers (errors relative to the head's bounding-box diagonal)."""

    def __init__(self, **kw):
        self.__dict__.update(kw)


class Bake:
    def __init__(self, obj, scene, **settings):
        unknown = set(settings) - set(DEFAULTS)
        if unknown:
            raise FapmuscleError(f"unknown bake settings: {', '.join(sorted(unknown))}")
        self.settings = dict(DEFAULTS, **settings)
        self.settings["mode"] = self.settings["mode"].upper()
        if self.settings["mode"] not in MODES:
            raise FapmuscleError(f"bake mode '{self.settings['mode']}': use auto, basis or exact")
        if not self.settings["tolerance"] > 0:
            raise FapmuscleError("the bake tolerance must be > 0 (relative to the head size)")
        if not rig_store.is_rigged(obj):
            raise FapmuscleError(f"'{obj.name}' has no FAP Muscle rig: build one first")
        if bake_source.nothing_to_bake(obj):
            raise FapmuscleError(f"nothing to bake on '{obj.name}': no FAP is keyed. Import a "
                                 "track (FAP Animation > Import .fap) or key the preview "
                                 "sliders first")
        self.obj, self.scene = obj, scene
        self.result = None
        self.frames_done = self.frames_total = 0
        self._solve_t0 = None

    def progress(self):
        """(frames solved, frames to solve, seconds left or None) for a status line."""
        done, total = self.frames_done, self.frames_total
        if not done or self._solve_t0 is None:
            return done, total, None
        return done, total, (time.perf_counter() - self._solve_t0) / done * (total - done)

    def run(self, chunk=16):
        """Yields progress 0..1; self.result holds the BakeResult at the end."""
        t0 = time.perf_counter()
        ph = self.phases = Phases()
        s, obj = self.settings, self.obj
        ph.start("rig")
        rig = rig_store.face_rig(obj)
        ph.start("sample")
        start, end = bake_source.bake_range(obj, self.scene, s["frame_start"], s["frame_end"])
        frames = np.arange(start, end + 1)
        n = self.frames_total = len(frames)
        src = bake_source.sample_faps(obj, frames)
        values, viseme, expression = src["values"], src["viseme"], src["expression"]
        rows = bake_basis.plan(rig, values, src["mask"], viseme, expression)
        neutral = rig_store.local_to_face(obj, rig_store.neutral_positions(obj))
        diag = float(np.linalg.norm(neutral.max(axis=0) - neutral.min(axis=0)))
        bound = s["tolerance"] * diag
        yield 0.02

        # The skin solve is warm-started from the previous evaluation: start every bake from the
        # neutral face (an all-zero frame resets it exactly) so that it does not depend on history.
        outputs = set(rig.evaluate(zeros()))
        parts = bake_parts.collect(obj, outputs, bound, s["max_shapes"]) if s["parts"] else {}
        basis, exact_wanted = s["mode"] in ("AUTO", "BASIS"), s["mode"] in ("AUTO", "EXACT")
        ph.start("shapes")
        if basis:
            skin = bake_basis.shapes(rig, neutral, rows, diag, n)
            err_max, err_sum = 0.0, 0.0
            frame_max = np.zeros(n)
        solved = np.empty((min(chunk, n),) + neutral.shape)
        solved_parts = {name: np.empty((len(solved),) + p.shapes.neutral.shape)
                        for name, p in parts.items()}
        if exact_wanted:
            exact_skin = bake_exact.ExactShapes(neutral, bound, s["max_shapes"])
        yield 0.1

        rig.evaluate(zeros())
        self._solve_t0 = time.perf_counter()
        folded = []  # frames that keep folded polygons after the rig's fold relaxation
        saturated = []  # frames whose FAPs stopped short where more would fold the skin
        for a in range(0, n, chunk):
            b = min(n, a + chunk)
            ph.start("solve")
            for f in range(a, b):
                pos = rig.evaluate(values[f], viseme[f], expression[f])
                if rig.last_report["folds_left"]:
                    folded.append(int(frames[f]))
                if rig.last_report["saturated_faps"]:
                    saturated.append(int(frames[f]))
                solved[f - a] = pos["skin"]
                for name, buf in solved_parts.items():
                    buf[f - a] = pos[name]
            ph.start("exact_basis")  # built as the frames come: no frame is kept
            if exact_wanted:
                exact_skin.put(solved[: b - a])
            for name, part in parts.items():
                part.put(solved_parts[name][: b - a])
            ph.start("mix_error")
            if basis:
                e = bake_basis.mix_error(solved[: b - a], neutral, skin, slice(a, b))
                err_max = max(err_max, e["max"])
                err_sum += e["sum"]
                frame_max[a:b] = e["frame_max"]
            ph.stop()
            self.frames_done = b
            yield 0.1 + 0.8 * b / n

        ph.start("exact_basis")
        basis_error = err_max / diag if basis else None
        mode = s["mode"]
        if mode == "AUTO":
            mode = "BASIS" if err_max <= bound else "EXACT"
        if mode == "BASIS":
            stats = dict(max_error=err_max, mean_error=err_sum / (n * len(neutral)),
                         bound=None, bound_met=err_max <= bound)
        else:
            skin, stats = exact_skin.keys()
            frame_max = None
        part_keys = bake_parts.keysets(parts)
        ph.stop()
        yield 0.98

        self.result = BakeResult(
            mode=mode, requested_mode=s["mode"], basis_error=basis_error, frames=frames, fps=bake_source.scene_fps(self.scene), skin=skin,
            parts=part_keys, diag=diag, stats=stats, frame_max=frame_max,
            tolerance=s["tolerance"], unsupported=_unsupported(rig, values, src["mask"]),
            folded_frames=folded, saturated_frames=saturated,
            compute_seconds=time.perf_counter() - t0, phases=ph)
        yield 1.0

    def run_all(self):
        for _ in self.run():
            pass
        return self.result


def _unsupported(rig, values, mask):
    """{FAP number: reason} of the FAPs the track uses that this rig cannot show."""
    used = set(int(i) + 1 for i in np.nonzero((values != 0).any(axis=0))[0])
    if mask[:, 0].any():
        used.add(1)
    if mask[:, 1].any():
        used.add(2)
    table = getattr(rig, "unsupported_faps", None) or {}
    return {int(k): str(v) for k, v in table.items() if int(k) in used}


def finish(obj, result, t0):
    """Write the result (all or nothing), store and return the report."""
    from . import bake_write

    result.phases.start("write")
    shape_keys, fcurves, keys = bake_write.write(obj, result)
    result.phases.stop()
    d = result.diag or 1.0
    st = result.stats
    rep = dict(
        object=obj.name, mode=result.mode.lower(), frames=int(len(result.frames)),
        frame_start=int(result.frames[0]), frame_end=int(result.frames[-1]), fps=result.fps,
        shape_keys=shape_keys, fcurves=fcurves, keys=keys,
        seconds=round(time.perf_counter() - t0, 3),
        max_error=st["max_error"] / d, mean_error=st["mean_error"] / d, head_diagonal=d,
        bound=None if result.mode == "BASIS" else result.tolerance, bound_met=st["bound_met"],
        tolerance=result.tolerance,
        unsupported_faps={str(k): v for k, v in sorted(result.unsupported.items())},
        folded_frames=list(result.folded_frames),
        saturated_frames=list(result.saturated_frames),
        parts={name: dict(object=ob.name, shape_keys=len(ks.names),
                          max_error=pst["max_error"] / d, bound_met=pst["bound_met"],
                          rigid_residual=pst.get("rigid_residual", 0.0) / d)
               for name, (ob, ks, pst) in result.parts.items()},
        phases=result.phases.report(),
        requested_mode=result.requested_mode.lower(),
        basis_error=result.basis_error,
        keys_stamp=bake_source.keys_stamp(obj),
        peak_memory_mb=peak_memory_mb(),
    )
    judged = dict(result.stats, parts={n: pst for n, (_, _, pst) in result.parts.items()})
    rep["warning"] = warning(rep, judged)
    rep["fix"] = fix(rep, judged)
    bake_write.store_record(obj, rep)
    return rep


def bake(obj, scene, **settings):
    """Run a bake to the end and write it: the report dict."""
    t0 = time.perf_counter()
    result = Bake(obj, scene, **settings).run_all()
    return finish(obj, result, t0)


def warning(rep, stats):
    """What the user should know of the baked playback, and the fix: it departs from the preview
    by more than the tolerance, or it moves nothing; None when all is well."""
    tol = 100 * rep["tolerance"]
    if rep["shape_keys"] == 0:
        return (f"every FAP stays at 0 in frames {rep['frame_start']}..{rep['frame_end']}, so the "
                "bake moves nothing: key a FAP to a value, or bake the frames the track covers")
    if rep["mode"] == "basis" and rep["max_error"] > rep["tolerance"]:
        return (f"the FAP basis departs from the exact solve by up to {100 * rep['max_error']:.3f}% "
                f"of the head, over the tolerance {tol:.3f}%: playback is not what the preview "
                "shows. Bake in Auto or Exact mode")
    short = shortfalls(rep, stats)
    if short:
        more = fix(rep, stats).get("max_shapes")
        what = ", ".join(f"{name} keeps {100 * err:.3f}% at {rank} shapes"
                         for name, err, rank, _ in short)
        if more:
            todo = f"raise Max shapes to {more} and bake again"
        elif any(capped for *_, capped in short):
            todo = "raise the tolerance: Max shapes is at its limit"
        else:
            todo = "raise the tolerance: it is finer than the solved frames' float precision"
        return f"the exact bake misses the tolerance {tol:.3f}% of the head ({what}): {todo}"
    return None


def shortfalls(rep, stats):
    """[(mesh, error relative to the head, shapes, capped)] of the exactly baked meshes (the
    skin, unless it kept the FAP basis, and each part) that missed the bound."""
    d = rep["head_diagonal"] or 1.0
    out = []
    if rep["mode"] != "basis" and not stats["bound_met"]:
        out.append(("the skin", rep["max_error"], stats["rank"], stats.get("capped", False)))
    for name, part in sorted(stats.get("parts", {}).items()):
        if not part["bound_met"]:
            out.append((name, part["max_error"] / d, part["rank"], part["capped"]))
    return out


def fix(rep, stats):
    """What a re-bake should change when the playback departs from the preview, as bake
    settings: {} when nothing would help (or nothing is wrong)."""
    if rep["mode"] == "basis" and rep["max_error"] > rep["tolerance"]:
        return dict(mode="EXACT")
    short = shortfalls(rep, stats)
    capped = [s for s in short if s[3]]
    limit = stats.get("max_shapes") or max((s[2] for s in capped), default=0)
    if capped and limit < MAX_SHAPES_LIMIT:
        return dict(mode="EXACT", max_shapes=min(MAX_SHAPES_LIMIT, 2 * max(limit, 1)))
    return {}


def progress_text(done, total, seconds_left):
    """Frames solved and time left, for the status bar and the command line."""
    text = f"Baking FAP animation: {done}/{total} frames"
    if seconds_left is not None:
        text += f", about {seconds_left:.0f} s left"
    return text


def peak_memory_mb():
    """This process's peak resident memory so far, in MB (None where the OS does not say)."""
    try:
        import resource
    except ImportError:  # Windows
        return None
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return round(peak / (1 << 20 if sys.platform == "darwin" else 1 << 10), 1)  # bytes / KiB


def summary(rep):
    """One line for the user."""
    s = (f"baked {rep['frames']} frames ({rep['mode']}): {rep['shape_keys']} shape keys, "
         f"{rep['keys']} keys in {rep['seconds']:.1f} s; largest vertex error "
         f"{100 * rep['max_error']:.3f}% of the head (mean {100 * rep['mean_error']:.4f}%)")
    if rep["bound"] is not None:
        s += f", bound {100 * rep['bound']:.3f}%" + ("" if rep["bound_met"] else " NOT met")
    if rep["requested_mode"] == "auto" and rep["mode"] == "exact":
        s += (f"; exact, as the FAP basis would depart up to {100 * rep['basis_error']:.3f}% "
              "from the solve")
    if rep["warning"]:
        s += f"; WARNING: {rep['warning']}"
    if rep["unsupported_faps"]:
        s += f"; {len(rep['unsupported_faps'])} FAPs this rig cannot show"
    if rep.get("folded_frames"):
        s += (f"; {len(rep['folded_frames'])} frames keep folded polygons (first: frame "
              f"{rep['folded_frames'][0]}; FAP values beyond what the face can make)")
    if rep.get("saturated_frames"):
        s += (f"; {len(rep['saturated_frames'])} frames saturated (first: frame "
              f"{rep['saturated_frames'][0]}; FAPs stopped short where more would fold the skin)")
    return s
