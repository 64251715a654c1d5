"""A worker plugin of the local cluster (``study.runner``): a task that fails is not
logged by the worker with its traceback, once per try; the command reports the
failure in one line naming the task. Other worker logs (memory, restarts) stay.
Imported only when a local cluster starts (it imports ``distributed``)."""

import logging

from distributed.diagnostics.plugin import WorkerPlugin


def _not_a_failed_task(record):
    return not str(record.msg).startswith("Compute Failed")


class QuietTaskFailures(WorkerPlugin):
    name = "study-quiet-task-failures"

    def setup(self, worker):
        logging.getLogger("distributed.worker").addFilter(_not_a_failed_task)
