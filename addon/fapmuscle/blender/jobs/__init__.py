"""Jobs the command line runs inside headless Blender (see cli/blender_run.py)."""
