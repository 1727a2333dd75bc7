"""`info` on bytes that are no text, and on values no FAP can mean: exit 2 with FILE:LINE:."""
import random
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MASK_FAP4 = " ".join("1" if i == 3 else "0" for i in range(68))


def run_info(path):
    return subprocess.run([str(ROOT / "bin" / "fapmuscle"), "info", str(path)],
                          capture_output=True, text=True, timeout=120)


def test_random_bytes_exit_2_with_file_line(tmp_path):
    rng = random.Random(15)
    for k in range(12):
        p = tmp_path / f"noise{k}.fap"
        p.write_bytes(bytes(rng.randrange(256) for _ in range(2000)))
        r = run_info(p)
        assert r.returncode == 2, r.stderr
        assert "Traceback" not in r.stderr and f"{p}:1: " in r.stderr


def test_undecodable_name_is_escaped(tmp_path):
    p = tmp_path / "name.fap"
    p.write_bytes(b"2.1 n\xff 25 1\n" + MASK_FAP4.encode() + b"\n0 10\n")
    r = run_info(p)
    assert r.returncode == 0, r.stderr
    assert "name 'n\\xFF'" in r.stdout


def test_value_far_past_every_range_is_refused(tmp_path):
    for value in ("1e300", "-70000"):
        p = tmp_path / "big.fap"
        p.write_text(f"2.1 t 25 1\n{MASK_FAP4}\n0 {value}\n")
        r = run_info(p)
        assert r.returncode == 2, r.stdout
        assert f"{p}:3: value 1 (FAP 4 lower_t_midlip) is" in r.stderr
