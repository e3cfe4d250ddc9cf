# SPDX-License-Identifier: BSD-3-Clause
import os
import sys

import pytest

# The build tree's module directory is given by CTest; a plain `pytest` run needs PYTHONPATH.
if os.environ.get("OMNIPROF_PYTHONPATH"):
    sys.path.insert(0, os.environ["OMNIPROF_PYTHONPATH"])


@pytest.fixture
def tmp_dir(tmp_path):
    return tmp_path
