# SPDX-License-Identifier: BSD-3-Clause
"""OmniProf: sensor model, extraction, reconstruction and I/O for the catadioptric laser
profilometer. Units are SI (metres) unless a name says pixels.

The compiled API lives in omniprof._omniprof and is re-exported here unchanged;
omniprof.distributed (Dask) is imported on demand.
"""
from . import _omniprof
from ._omniprof import *  # noqa: F401,F403

__version__ = _omniprof.__version__


def _adopt_classes():
    # Classes report `omniprof` as their module, as before the package existed, so that
    # help(), repr() and pickle name them by the path users import.
    for obj in vars(_omniprof).values():
        if isinstance(obj, type) and obj.__module__ == _omniprof.__name__:
            obj.__module__ = __name__


_adopt_classes()
del _adopt_classes
