"""One run of the packaged FMU in fmpy: load source ``wind_input`` driven by a wind
signal, communication step = output interval ``h``, outputs read after every step.

The wind ``v(t_k)`` at each communication point ``t_k = k h`` (linear interpolation
of the signal, clipped to [v_cut_in, v_cut_out] so that the turbine stays in power
production, IEC 61400-1 DLC 1.2: the FMU's quasi-static turbine curve would
otherwise stop and restart it within a gust, a start/stop event that belongs to
other load cases) is set before the step from ``t_k`` and held over it, as the
FMU holds its inputs. The sample after that step stands for the interval
``(t_k, t_k + h]``, so ``n = T/h`` samples cover the run exactly once.

The extracted FMU is cached per process by the SHA-256 of its bytes, so a worker
extracts it once however many tasks it runs. It goes into the Dask worker's own
folder, which Dask removes with the worker (and purges, should a worker have been
killed, when the next one starts); outside a worker into a temporary folder removed
when the process exits.
"""

import atexit
import hashlib
import os
import shutil
import tempfile

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import fmi2Real, fmi2ValueReference

from pycli import fmpy_host
from study import wind

OUTPUTS = ("F_sp1", "F_sp2", "F_sp3", "F_rp1", "F_rp2", "F_rp3", "T_c", "f_mesh",
           "omega_c", "K_gamma_sp", "K_gamma_rp", "v")
WIND_INPUT = 2  # load_source item wind_input

_extracted = {}


def check_parameters(fmu_path, study):
    """Refuses, before anything runs, a study parameter the FMU does not have or a
    value outside its declared range (naming variant, parameter, value, range)."""
    variables = {v.name: v for v in read_model_description(fmu_path).modelVariables}
    tables = [("fmu.parameters", study.parameters)]
    tables += [(f"variant {name}", dict(params)) for name, params in study.variants]
    for where, table in tables:
        for name, value in table.items():
            v = variables.get(name)
            if v is None or v.causality != "parameter":
                raise ValueError(f"invalid {where}.{name}: the FMU has no such parameter")
            lo = float(v.min) if v.min is not None else -np.inf
            hi = float(v.max) if v.max is not None else np.inf
            integer = v.type == "Integer"
            if not lo <= value <= hi or (integer and value != int(value)):
                kind = "integer" if integer else "number"
                raise ValueError(f"invalid {where}.{name} = {value!r}: allowed {kind} in "
                                 f"range [{v.min}, {v.max}]")


def _scratch_folder():
    """A new folder that goes with this process (see the module documentation)."""
    try:
        from distributed import get_worker

        return tempfile.mkdtemp(prefix="planetary-gear-study-",
                                dir=get_worker().local_directory)
    except (ImportError, ValueError):  # not in a Dask worker
        directory = tempfile.mkdtemp(prefix="planetary-gear-study-")
        atexit.register(shutil.rmtree, directory, ignore_errors=True)
        return directory


def _unpacked(fmu_bytes):
    key = hashlib.sha256(fmu_bytes).hexdigest()
    if key not in _extracted:
        directory = _scratch_folder()
        path = os.path.join(directory, "PlanetaryGear.fmu")
        with open(path, "wb") as f:
            f.write(fmu_bytes)
        md = read_model_description(path)
        _extracted[key] = (md, extract(path, unzipdir=os.path.join(directory, "fmu")))
    return _extracted[key]


def check_variants(fmu_path, study):
    """Refuses, before anything runs, a variant whose runs would not be what the
    study describes or that the FMU refuses as a whole (a ``ValueError`` naming the
    variant): wind bins outside its [v_cut_in, v_cut_out] (its runs would be clipped
    to them, see ``simulate``), or parameters the FMU refuses at initialisation (a
    combination, e.g. tooth numbers that are not coaxial: inside the cluster every
    task would fail without the FMU's reason). Each variant's FMU is initialised
    once, in a temporary folder."""
    md = read_model_description(fmu_path)
    variables = {v.name: v for v in md.modelVariables}
    bins = study.bins()
    with tempfile.TemporaryDirectory(prefix="planetary-gear-study-check-") as scratch:
        unzipped = extract(fmu_path, unzipdir=scratch)
        for variant, (name, _) in enumerate(study.variants):
            parameters = study.parameters_of(variant)
            cut_in, cut_out = _cut_in_out(variables, parameters)
            if study.v_min < cut_in:
                raise ValueError(f"invalid wind.v_min = {study.v_min!r} with v_cut_in = "
                                 f"{cut_in!r} (variant {name}): allowed wind.v_min >= "
                                 f"v_cut_in (the runs stay in power production: a bin "
                                 f"below cut-in would run at v_cut_in)")
            if study.v_max > cut_out:
                raise ValueError(f"invalid wind.v_max = {study.v_max!r} with v_cut_out = "
                                 f"{cut_out!r} (variant {name}): allowed wind.v_max <= "
                                 f"v_cut_out (the runs stay in power production: a bin "
                                 f"above cut-out would run at v_cut_out)")
            messages = []
            # (An FMU that cannot be loaded or instantiated fails here, not as a
            # refusal of the parameters.)
            callbacks = fmpy_host.error_logger(messages)
            fmu = fmpy_host.instantiated(md, unzipped, "study", callbacks)
            try:
                try:
                    _initialise(fmu, variables, parameters, bins[0][2], study.duration)
                except Exception as e:  # fmpy's FMICallException: the FMU said why
                    why = messages[-1] if messages else " ".join(str(e).split())
                    raise ValueError(f"invalid variant {name}: the FMU refuses its "
                                     f"parameters {dict(parameters)}: {why}") from None
                fmu.terminate()
            finally:
                fmu.freeInstance()


def _cut_in_out(variables, parameters):
    given = dict(parameters)
    return tuple(float(given.get(name, variables[name].start))
                 for name in ("v_cut_in", "v_cut_out"))


def _initialise(fmu, variables, parameters, v_wind, stop_time):
    """Initialises the instance ``fmu``: source ``wind_input``, ``parameters`` set,
    the wind ``v_wind`` at the start."""
    fmu.setupExperiment(startTime=0.0, stopTime=stop_time)
    fmu.setInteger([variables["load_source"].valueReference], [WIND_INPUT])
    for name, value in parameters:
        v = variables.get(name)
        if v is None or v.causality != "parameter":
            raise ValueError(f"the FMU has no parameter `{name}`")
        if v.type == "Real":
            fmu.setReal([v.valueReference], [float(value)])
        else:
            fmu.setInteger([v.valueReference], [int(value)])
    fmu.enterInitializationMode()
    fmu.setReal([variables["v_wind"].valueReference], [float(v_wind)])
    fmu.exitInitializationMode()


def simulate(fmu_bytes, study, parameters, v_mean, seed):
    """Outputs (dict of arrays, one sample per step) of one run."""
    md, unzipped = _unpacked(fmu_bytes)
    variables = {v.name: v for v in md.modelVariables}
    h = study.output_interval
    n = int(round(study.duration / h))
    dt, samples = wind.signal(study, v_mean, seed)
    # Power production throughout (IEC 61400-1 DLC 1.2): gusts above cut-out and
    # lulls below cut-in do not stop and restart the quasi-static turbine curve.
    v_in = np.clip(wind.at(dt, samples, h * np.arange(n)), *_cut_in_out(variables, parameters))
    fmu = fmpy_host.instantiated(md, unzipped, "study")
    try:
        _initialise(fmu, variables, parameters, v_in[0], n * h)
        out_vr = (fmi2ValueReference * len(OUTPUTS))(
            *[variables[name].valueReference for name in OUTPUTS])
        in_vr = (fmi2ValueReference * 1)(variables["v_wind"].valueReference)
        value = (fmi2Real * 1)()
        row = (fmi2Real * len(OUTPUTS))()
        result = np.empty((len(OUTPUTS), n))  # one row per output: no copy at the end
        set_real, get_real, do_step = fmu.fmi2SetReal, fmu.fmi2GetReal, fmu.fmi2DoStep
        c, m = fmu.component, len(OUTPUTS)
        for k in range(n):
            value[0] = v_in[k]
            set_real(c, in_vr, 1, value)
            do_step(c, k * h, h, 1)
            get_real(c, out_vr, m, row)
            result[:, k] = row
        fmu.terminate()
    finally:
        fmu.freeInstance()
    return dict(zip(OUTPUTS, result))
