# SPDX-License-Identifier: BSD-3-Clause
import os
import sys
from pathlib import Path

import pytest

if os.environ.get("OMNIPROF_PYTHONPATH"):
    sys.path.insert(0, os.environ["OMNIPROF_PYTHONPATH"])


@pytest.fixture(scope="session")
def clouds():
    """The folder tests/formats/make_clouds.sh filled (CTest fixture formats_clouds)."""
    return Path(os.environ["OMNIPROF_CLOUDS"])
