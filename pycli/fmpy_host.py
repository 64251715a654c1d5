"""What the Python commands' fmpy hosts share: callbacks whose logger collects the
FMU's error messages, and an instance created without losing the working
directory."""

import os


def error_logger(messages):
    """fmpy callbacks whose logger appends the FMU's error messages (status
    fmi2Error or fmi2Fatal) to ``messages``. The caller keeps the returned object
    alive as long as the instance that uses it."""
    from ctypes import byref

    from fmpy.fmi1 import calloc, free
    from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                           fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
    from fmpy.logging import addLoggerProxy

    def log(component, instance, status, category, message):
        if status >= 3:  # fmi2Error, fmi2Fatal
            messages.append(message.decode("utf-8", "replace"))

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(log)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(callbacks))
    return callbacks


def instantiated(md, unzipped, instance_name, callbacks=None):
    """An instance of the FMU of model description ``md`` unpacked in ``unzipped``.
    (fmpy loads the library from within its folder and, if loading fails, does not
    return to the working directory it came from: it is restored here.)"""
    from fmpy.fmi2 import FMU2Slave

    cwd = os.getcwd()
    try:
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                        modelIdentifier=md.coSimulation.modelIdentifier,
                        instanceName=instance_name)
    finally:
        os.chdir(cwd)
    fmu.instantiate(callbacks=callbacks)
    return fmu
