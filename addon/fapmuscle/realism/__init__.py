"""The realism benchmark (no bpy): the rig posed by FAP values coded from captured expression
shapes, against the captures, beside a thin-plate warp of the same coded point motions.
`run_benchmark(data_dir)` is the whole of it; `bin/fapmuscle realism` prints it."""

from .benchmark import run_benchmark, relative_error

__all__ = ["run_benchmark", "relative_error"]
