"""docs/images/speech_strip.png: a still strip of the demo's spoken line, one tile per viseme
change (the frame at the middle of the phoneme, cropped to the mouth), labelled with its phoneme,
from the frames that `bin/fapmuscle demo` rendered (out/speech_frames/, out/speech.json).

/usr/bin/python3 sample_scenes/speech_strip.py [--out-dir out] [--png docs/images/speech_strip.png]
(from the checkout: the defaults are relative to it)
"""

import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

TILES = 12
TILE_SIZE = 160  # px: twelve tiles make a strip as wide as the README's other images
# The lower face in the demo's 512 px frames (its own camera): w:h:x:y as fractions of the frame.
MOUTH_CROP = (0.5, 0.5, 0.25, 0.4)
FONT = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"


def pick(phonemes, fps, count):
    """(frame index, symbol) at the middle of each phoneme whose viseme differs from the last
    one picked; pauses left out; thinned evenly to `count`."""
    picked, last = [], None
    for p in phonemes:
        if p["viseme"] and p["viseme"] != last:
            picked.append((int(round((p["start"] + p["end"]) / 2 * fps)), p["symbol"]))
            last = p["viseme"]
    step = max(len(picked) / count, 1.0)
    return [picked[int(i * step)] for i in range(min(count, len(picked)))]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out-dir", default="out")
    ap.add_argument("--png", default=str(Path("docs") / "images" / "speech_strip.png"))
    args = ap.parse_args(argv)
    out = Path(args.out_dir)
    try:
        line = json.loads((out / "speech.json").read_text())
    except (OSError, ValueError) as exc:
        sys.exit(f"speech_strip: {out / 'speech.json'}: {exc} (run `make demo` first)")
    frames = sorted((out / "speech_frames").glob("*.png"))
    tiles = [(min(f, len(frames) - 1), s) for f, s in pick(line["phonemes"], line["fps"], TILES)]
    if not frames or not tiles or shutil.which("ffmpeg") is None:
        sys.exit("speech_strip: needs out/speech_frames/ (make demo) and ffmpeg")
    inputs, chains = [], []
    for i, (frame, symbol) in enumerate(tiles):
        inputs += ["-i", str(frames[frame])]
        label = symbol.replace("\\", "\\\\").replace("'", "\\'").replace(":", "\\:")
        w, h, x, y = MOUTH_CROP
        chains.append(f"[{i}]crop=iw*{w}:ih*{h}:iw*{x}:ih*{y},scale={TILE_SIZE}:-1,drawtext=fontfile={FONT}:text='{label}':"
                      f"fontcolor=white:fontsize=24:x=(w-tw)/2:y=h-th-10[t{i}]")
    stack = "".join(f"[t{i}]" for i in range(len(tiles))) + f"hstack=inputs={len(tiles)}"
    subprocess.run(["ffmpeg", "-y", "-loglevel", "error", *inputs, "-filter_complex",
                    ";".join(chains + [stack]), args.png], check=True)
    print(f"{args.png}: {len(tiles)} frames of \"{line['text']}\"")


if __name__ == "__main__":
    main()
