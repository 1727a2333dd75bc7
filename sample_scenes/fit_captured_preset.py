"""Fit the built-in 'captured' preset on ICT-FaceKit's nine dev shapes and write its numbers to
addon/fapmuscle/calibration/fitted_presets.json, the one place they live; with --loo, check it
by leave-one-out first (fitted on eight, the ninth scored with the fitted and the default
constants) and store that table beside it.

    PYTHONPATH=addon python3 sample_scenes/fit_captured_preset.py [--data DIR] [--loo]"""

import argparse
import json
from pathlib import Path

from fapmuscle.calibration import Calibration, ict_model
from fapmuscle.calibration.fitted_presets import FILE
from fapmuscle.calibration.held_out import leave_one_out

NAME = "captured"
DIGITS = 4
DATA = Path(__file__).resolve().parents[1].parent / "shared" / "data" / "faces" / "ict"


def _rounded(regions):
    return {r: {k: round(v, DIGITS) for k, v in vals.items()} for r, vals in regions.items()}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--data", type=Path, default=DATA)
    p.add_argument("--loo", action="store_true", help="also run leave-one-out (nine more fits)")
    args = p.parse_args()
    model, targets = ict_model(args.data)
    cal = Calibration(model, targets)
    last = None
    for frac, what in cal.run():
        if what != last:
            print(f"{100 * frac:3.0f}% {what}", flush=True)
            last = what
    rep = cal.result
    entry = {"fitted_on": "ICT-FaceKit expressions_dev.npz: " + ", ".join(n for n, _ in targets),
             "regions": _rounded({r: {k: v for k, v in vals.items() if f"{r}.{k}" in rep["fitted"]}
                                  for r, vals in rep["regions"].items()}),
             "errors": {t["name"]: {k: round(t[k], DIGITS) for k in
                                    ("before", "faps_fitted", "after", "coded_after")}
                        for t in rep["targets"]},
             "seconds": rep["seconds"]}
    entry["regions"] = {r: v for r, v in entry["regions"].items() if v}
    if args.loo:
        entry["leave_one_out"] = [
            {"name": row["name"], "defaults": _rounded({"e": row["defaults"]})["e"],
             "fitted": _rounded({"e": row["fitted"]})["e"]}
            for row in leave_one_out(model, targets)]
    table = json.loads(FILE.read_text()) if FILE.exists() else {}
    table[NAME] = entry
    FILE.write_text(json.dumps(table, indent=1, sort_keys=True) + "\n")
    print(f"wrote {FILE}")


if __name__ == "__main__":
    main()
