"""The fapmuscle checkout a verb reads its sample scenes and shared data from: $FAPMUSCLE_ROOT
(bin/fapmuscle sets it to the checkout it runs from), else the current directory. Never a guess
from where the package sits: an installed add-on has no checkout around it."""

import os
from pathlib import Path


def root():
    return Path(os.environ.get("FAPMUSCLE_ROOT") or Path.cwd())
