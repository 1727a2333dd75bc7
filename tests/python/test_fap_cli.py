import json
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def run_info(*args):
    return subprocess.run([str(ROOT / "bin" / "fapmuscle"), "info", *map(str, args)],
                          capture_output=True, text=True, timeout=120)


def test_info_json(shared_data):
    r = run_info(shared_data / "fap" / "xface" / "joy.fap", "--json")
    assert r.returncode == 0, r.stderr
    d = json.loads(r.stdout)
    assert d["version"] == "2.1" and d["fps"] == 25 and d["frames"] == 108
    assert d["faps_used"][:3] == [3, 4, 5] and len(d["faps_used"]) == 42
    assert d["ranges"]["3"] == [-6, 315]
    assert d["viseme"]["frames"] == 0 and d["expression"]["frames"] == 0


def test_info_text_and_viseme_usage(shared_data):
    r = run_info(shared_data / "fap" / "greta" / "history" / "1-Welcome_1.fap")
    assert r.returncode == 0, r.stderr
    assert "25 fps, 1 frames" in r.stdout and "visemes: in 1 frames: 0 none x1" in r.stdout


def test_info_bad_file_exits_2_with_file_line_reason(tmp_path):
    p = tmp_path / "joy.fap"
    p.write_text("2.1 joy.fap 25 1\n" + " ".join(["0"] * 67) + "\n0\n")
    r = run_info(p)
    assert r.returncode == 2
    assert f"{p}:2: mask has 67 tokens, expected 68 or 69" in r.stderr
    r = run_info(tmp_path / "missing.fap")
    assert r.returncode == 2 and "missing.fap" in r.stderr
