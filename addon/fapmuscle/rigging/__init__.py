"""Rigging without bpy: a _core.FaceRig from mesh arrays, feature points, regions and settings."""

from .build import build_rig, check_inputs

__all__ = ["build_rig", "check_inputs"]
