"""What the Python commands (``python -m study``, ``python -m drivetrain``) share:
``pycli.interrupts``, their handling of Ctrl-C and SIGTERM, and ``pycli.fmpy_host``,
the FMU error logger and instantiation of their fmpy hosts."""
