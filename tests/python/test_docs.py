import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_fap_table_doc_is_generated_from_the_table():
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "gen_fap_table_doc.py"), "--check"],
                       capture_output=True, text=True,
                       env={**os.environ, "PYTHONPATH": str(ROOT / "addon")})
    assert r.returncode == 0, r.stderr
