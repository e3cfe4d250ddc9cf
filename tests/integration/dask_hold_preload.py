# SPDX-License-Identifier: BSD-3-Clause
"""dask-worker --preload for test_dask_cluster.py: once the file $OMNIPROF_TEST_ARM exists,
the worker's third OmniProf range task writes $OMNIPROF_TEST_HELD and then never starts,
so that the test kills the worker while it holds finished ranges and a running one."""
import os
import threading

from distributed import WorkerPlugin


class HoldThirdRange(WorkerPlugin):
    def __init__(self):
        self.started = 0

    def transition(self, key, start, finish, **kwargs):
        if finish != "executing" or not str(key).startswith("omniprof-range-"):
            return
        if not os.path.exists(os.environ["OMNIPROF_TEST_ARM"]):
            return
        self.started += 1
        if self.started == 3:
            with open(os.environ["OMNIPROF_TEST_HELD"], "w") as f:
                f.write(str(key))
            threading.Event().wait()  # until SIGKILL


def dask_setup(worker):
    worker.plugins["omniprof-hold-third-range"] = HoldThirdRange()
