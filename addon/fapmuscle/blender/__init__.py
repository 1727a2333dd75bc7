"""Everything that uses bpy lives in this sub-package."""
