import os
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SHARED = Path(os.environ.get("FAPMUSCLE_SHARED", ROOT.parent / "shared"))


@pytest.fixture(scope="session")
def core():
    from fapmuscle.core import _core

    return _core


@pytest.fixture(scope="session")
def shared_data():
    d = SHARED / "data"
    if not d.exists():
        pytest.skip(f"{d} is absent (tests read ../shared/data beside the checkout)")
    return d
