import os
import shutil
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def require_binary(name):
    """An external engine a test needs: under CI (CI set) its absence fails the test, elsewhere
    it skips it."""
    path = shutil.which(name)
    if path is None:
        msg = f"{name} is not installed (the README's setup command installs it)"
        if os.environ.get("CI"):
            pytest.fail(msg)
        pytest.skip(msg)
    return path
