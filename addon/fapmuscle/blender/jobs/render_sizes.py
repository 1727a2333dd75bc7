"""The render job's sizes and samples, bpy-free so the command line shows the same defaults.
Stills: small tiles, enough samples for the sheet; the animation: 512 px at every frame of the
track (its own rate), few samples; both cleaned by render_setup.clean_noise."""

STILL_SIZE, STILL_SAMPLES = 256, 16
ANIM_SIZE, ANIM_SAMPLES = 512, 4
