"""File readers and writers that need neither bpy nor the native module's rig."""
