"""Fit the built-in 'captured' preset on ICT-FaceKit's nine dev shapes and write its numbers to
addon/fapmuscle/calibration/fitted_presets.json, the one place they live; with --loo, check the
fit by leave-one-out too (fitted on eight, the ninth scored with the fitted and the default
constants) and store that table beside it. The fits run in --jobs processes, and the file is
written again as each ends. The shipped preset is the fit with trade-offs allowed (the guarded
fit on all nine changes no constant); docs/model.md has the leave-one-out of both.

    PYTHONPATH=addon python3 sample_scenes/fit_captured_preset.py --allow-trade [--data DIR]
    PYTHONPATH=addon python3 sample_scenes/fit_captured_preset.py --loo  # the guarded fit"""

import argparse
import json
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

NAME = "captured"
DIGITS = 4
DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "faces" / "ict"


def _rounded(d):
    return {k: _rounded(v) if isinstance(v, dict) else round(v, DIGITS) for k, v in d.items()}


def _task(data, left_out, guard):
    """The fit on all shapes (left_out None), or one leave-one-out fold."""
    from fapmuscle.calibration import Calibration, ict_model
    from fapmuscle.calibration.held_out import fold
    from fapmuscle.calibration.least_squares import drive

    model, targets = ict_model(data)
    if left_out is not None:
        row = fold(model, targets, left_out, guard)
        print(f"{row['name']} left out ({row['seconds']:.0f} s): defaults {row['defaults']}, "
              f"fitted {row['fitted']}", flush=True)
        return row
    cal = Calibration(model, targets, guard=guard)
    drive(iter(cal.run()))
    print(f"fitted on all nine ({cal.result['seconds']:.0f} s)", flush=True)
    return cal.result


def _entry(rep):
    regions = {r: _rounded({k: v for k, v in vals.items() if f"{r}.{k}" in rep["fitted"]})
               for r, vals in rep["regions"].items()}
    return {"fitted_on": "ICT-FaceKit expressions_dev.npz: "
                         + ", ".join(t["name"] for t in rep["targets"]),
            "regions": {r: v for r, v in regions.items() if v},
            "errors": {t["name"]: _rounded({k: t[k] for k in
                                            ("before", "faps_fitted", "after", "coded_after")})
                       for t in rep["targets"]},
            "seconds": rep["seconds"], "guard": rep["guard"]}


def _write(entry):
    """The table with this preset's entry, written as each fit ends (folds in their order)."""
    from fapmuscle.calibration.fitted_presets import FILE

    table = json.loads(FILE.read_text()) if FILE.exists() else {}
    table[NAME] = entry
    FILE.write_text(json.dumps(table, indent=1, sort_keys=True) + "\n")
    return FILE


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--data", type=Path, default=DATA)
    p.add_argument("--loo", action="store_true", help="also run leave-one-out (nine more fits)")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--allow-trade", action="store_true",
                   help="fit the total, letting some shapes get worse (Calibration guard off)")
    args = p.parse_args()
    tasks = [None] + (list(range(9)) if args.loo else [])
    entry, folds = None, {}
    with ProcessPoolExecutor(args.jobs) as pool:
        futures = {pool.submit(_task, args.data, t, not args.allow_trade): t for t in tasks}
        for done in as_completed(futures):
            t, result = futures[done], done.result()
            if t is None:
                entry = {**_entry(result), "leave_one_out": []}
            else:
                folds[t] = {"name": result["name"], "defaults": _rounded(result["defaults"]),
                            "fitted": _rounded(result["fitted"]), "seconds": result["seconds"]}
            if entry is not None:
                entry["leave_one_out"] = [folds[i] for i in sorted(folds)]
                print(f"wrote {_write(entry)}", flush=True)


if __name__ == "__main__":
    main()
