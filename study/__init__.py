"""Design loads of the planetary stage over the wind climate (IEC 61400-4, ISO 6336-6).

A study is many independent simulations of the packaged FMU, one task per
(variant, wind-speed bin, seed), distributed with dask.distributed. Each task
reduces its time series to load-duration distributions, rainflow counts and
damage sums per mesh; the client writes each task's result as it finishes and
aggregates them, in the order of the task keys, into Weibull-weighted lifetime
spectra and damage-equivalent loads.

Modules: ``config`` (the TOML study description), ``wind`` (pluggable wind
signals), ``fmu_run`` (one FMU run), ``rainflow`` (ASTM E1049-85), ``loads``
(LDD, rainflow matrix, DEL), ``task`` (one task's result), ``store`` (per-task
files, resume), ``aggregate`` (climate weighting), ``report`` (CSV and PNG),
``runner`` (Dask; ``quiet``, its local workers' log filter), ``cli`` (the
command).
"""
