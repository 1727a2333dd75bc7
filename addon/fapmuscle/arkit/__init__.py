"""ARKit face capture (no bpy): the 52 ARKit blendshapes as FAP values (`table`), and Live Link
Face / Face Cap CSV recordings read into weights per frame (`capture`, `timeline`)."""
