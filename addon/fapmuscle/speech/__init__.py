"""Speech: text to a viseme track (espeak-ng), and a recording aligned to its transcript
(pocketsphinx). No bpy; `_core` only where a track is built."""
