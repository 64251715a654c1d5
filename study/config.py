"""The study description: a small TOML file (see ``examples/study.toml``), its
defaults and its validation.

Defaults and their sources:

- wind-speed bins from cut-in 3 m/s to cut-out 25 m/s (the FMU's ``v_cut_in``,
  ``v_cut_out``), 2 m/s wide, 6 seeds per bin, 600 s per run (the IEC 61400-1
  10-minute series);
- wind: IEC 61400-1 normal turbulence model with the Kaimal spectrum, class B
  (I_ref = 0.14), see ``study.wind``;
- climate: the Weibull distribution of the FMU's defaults (k = 4.5065,
  c = 13.1485 m/s, the source paper's E(v) = 12 m/s, D(v) = 9 m²/s²), 20 years
  (not a design climate of IEC 61400-1, whose Rayleigh distributions a study
  sets as k = 2: `docs/STUDY.md`, "Over the climate");
- output interval 0.5 ms (2 kHz): 59 samples per mesh cycle at rated speed
  (f_mesh = 33.8 Hz), 12 per period of the 5th stiffness harmonic (169 Hz), and a
  Nyquist frequency (1 kHz) above the highest natural frequency (856 Hz);
- Wöhler exponents on the mesh force 6.6 (pitting: contact stress ∝ √F, and the
  ISO 6336-2 life factor of case-hardened steel Z_N = (5e7/N)^0.0756, slope
  1/0.0756 = 13.2 on stress) and 8.7 (tooth-root bending: ISO 6336-3
  Y_NT = (3e6/N)^0.115, slope 8.7, stress ∝ F); ISO 6336-6 and IEC 61400-4 use
  these curves with Palmgren–Miner. Reference cycle count 1e7 (between the knees
  3e6 and 5e7; DELs at another N_ref scale by (N_ref/N)^(1/m));
- force bins 5 kN from −100 kN to 800 kN, torque bins 10 kN·m from −100 kN·m to
  1.2 MN·m, rainflow ranges 5 kN up to 600 kN and means 10 kN from −100 kN to 800 kN.

Every refused value names its key, its value and the allowed range. Caps that keep
a task's memory bounded (a description beyond them fails inside every task, after
its simulation, or exhausts the worker's memory):

- ``MAX_SAMPLES`` output samples per run (``run.duration / run.output_interval``):
  7.2 million, an hour at 0.5 ms (the default is 1.2 million). A run holds 12
  output series of this length (691 MB at the cap). The wind signal has
  ``run.duration / wind.dt`` samples, at most as many (``wind.dt`` ≥
  ``run.output_interval``) and at least ``MIN_WIND_SAMPLES`` = 3 (the Kaimal
  synthesis needs one component below the Nyquist frequency); both counts are whole
  numbers (the run is one period of the wind);
- ``MAX_BINS`` bins per axis (``(high - low) / width`` of each bin key): 100 000,
  and ``MAX_CELLS`` cells per rainflow matrix (range bins × mean bins:
  ``range_bins`` × ``mean_bins`` for the meshes, ``torque_range_bins`` ×
  ``torque_bins`` for the carrier torque): 1 million, 8 MB per matrix, 7 per task
  result and per (variant, wind bin) in the aggregation (10 800 and 15 600 by
  default).

The study's digest (``Study.digest``) covers the description, the SHA-256 of the
FMU file it runs (``fmu_sha256``) and the study package's code (``code_sha256``): a
task result is reused, and the results of an output folder belong together, only
for the same description, the same FMU build and the same study code.
"""

import functools
import hashlib
import json
import math
import pkgutil
import re
import tomllib
from dataclasses import asdict, dataclass, field

WIND_MODELS = ("kaimal", "constant")
NAME = re.compile(r"[A-Za-z0-9_-][A-Za-z0-9._-]*")  # a study name: one folder, not hidden
TURBULENCE_CLASSES = {"A": 0.16, "B": 0.14, "C": 0.12}  # IEC 61400-1 ed. 3, I_ref
MAX_SAMPLES = 7_200_000  # output samples per run: an hour at 0.5 ms
MIN_WIND_SAMPLES = 3  # wind samples per run: one Kaimal component below Nyquist
MAX_BINS = 100_000  # bins per axis of an LDD or a rainflow matrix
MAX_CELLS = 1_000_000  # range bins × mean bins of a rainflow matrix
BIN_KEYS = ("force_bins", "torque_bins", "range_bins", "mean_bins", "torque_range_bins")
RAINFLOW_AXES = (("range_bins", "mean_bins"), ("torque_range_bins", "torque_bins"))


class StudyError(ValueError):
    """An invalid study description."""


@dataclass(frozen=True)
class Study:
    name: str = "study"
    v_min: float = 3.0
    v_max: float = 25.0
    bin_width: float = 2.0
    seeds: int = 6
    base_seed: int = 1
    duration: float = 600.0
    output_interval: float = 5e-4
    wind_model: str = "kaimal"
    turbulence_class: str = "B"
    wind_dt: float = 0.05
    weibull_k: float = 4.5065
    weibull_c: float = 13.1485
    lifetime_years: float = 20.0
    wohler_exponents: tuple = (6.6, 8.7)
    reference_cycles: float = 1e7
    force_bins: tuple = (-100e3, 800e3, 5e3)
    torque_bins: tuple = (-100e3, 1.2e6, 10e3)
    range_bins: tuple = (0.0, 600e3, 5e3)
    mean_bins: tuple = (-100e3, 800e3, 10e3)
    torque_range_bins: tuple = (0.0, 1.2e6, 10e3)
    parameters: dict = field(default_factory=dict)
    variants: tuple = (("base", ()),)

    def bins(self):
        """Wind-speed bins as (low, high, centre)."""
        n = int(round((self.v_max - self.v_min) / self.bin_width))
        out = []
        for b in range(n):
            lo = self.v_min + b * self.bin_width
            hi = self.v_max if b == n - 1 else lo + self.bin_width
            out.append((lo, hi, 0.5 * (lo + hi)))
        return out

    def parameters_of(self, variant):
        """FMU parameters of variant number ``variant``: the study's, then the
        variant's, sorted by name."""
        merged = dict(self.parameters)
        merged.update(dict(self.variants[variant][1]))
        return sorted(merged.items())

    def digest(self, fmu_sha256):
        """A hash of everything that determines the results: the description, the
        FMU, given by the SHA-256 (hex) of its file (``fmu_sha256``), and the study
        package's own code (``code_sha256``). A task result written under another
        description, by another FMU build or by other study code is not reused."""
        text = json.dumps({"study": asdict(self), "fmu_sha256": fmu_sha256,
                           "code_sha256": code_sha256()}, sort_keys=True, default=list)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


@functools.cache
def code_sha256():
    """The SHA-256 (hex) of the study package's sources, module by module in the
    order of their names (read through the package's loader, so the same on a
    worker that imports the package from the archive the client uploaded)."""
    import study
    h = hashlib.sha256()
    for name in sorted(["__init__"] + [m.name for m in pkgutil.iter_modules(study.__path__)]):
        h.update(name.encode() + b"\0")
        h.update(pkgutil.get_data("study", f"{name}.py"))
    return h.hexdigest()


def fmu_sha256(path, chunk=1 << 20):
    """The SHA-256 (hex) of the file ``path``, read in chunks of ``chunk`` bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        while block := f.read(chunk):
            h.update(block)
    return h.hexdigest()


def _number(section, key, value, low, high, integer=False, open_low=False):
    kind = int if integer else (int, float)
    ok = isinstance(value, kind) and not isinstance(value, bool)
    if ok:
        ok = (value > low if open_low else value >= low) and value <= high
    if not ok:
        bracket = "(" if open_low else "["
        what = "integer" if integer else "number"
        raise StudyError(f"invalid {section}.{key} = {value!r}: allowed {what} in "
                         f"{bracket}{low}, {high}]")
    return value


def _bins(section, key, value):
    """``[low, high, width]`` as a tuple of floats and its number of bins, as
    ``loads.edges`` makes them."""
    name = f"{section}.{key} = {value!r}"
    if (not isinstance(value, list) or len(value) != 3
            or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                       for v in value)):
        raise StudyError(f"invalid {name}: allowed [low, high, width], three numbers")
    low, high, width = (float(v) for v in value)
    if not all(math.isfinite(v) for v in (low, high, width)):
        raise StudyError(f"invalid {name}: allowed finite numbers (no inf or nan)")
    if not low < high:
        raise StudyError(f"invalid {name}: allowed low < high")
    if not width > 0:
        raise StudyError(f"invalid {name}: allowed width > 0")
    ratio = (high - low) / width
    count = math.ceil(ratio - 1e-9) if ratio <= MAX_BINS + 1 else math.inf
    if not 1 <= count <= MAX_BINS:
        raise StudyError(f"invalid {name}: allowed 1 to {MAX_BINS} bins "
                         f"((high - low) / width), here {ratio:.10g}")
    if not (low < low + width and low + width * (count - 1) < low + width * count):
        raise StudyError(f"invalid {name}: allowed a width the numbers resolve (bin edges "
                         f"low + k·width all distinct)")
    return (low, high, width), count


def _table(doc, key):
    """The table ``doc[key]`` (empty if absent), refusing any other type."""
    value = doc.get(key, {})
    if not isinstance(value, dict):
        raise StudyError(f"invalid {key} = {value!r}: allowed a table ([{key}])")
    return value


def _known(section, table, keys):
    for key in table:
        if key not in keys:
            name = f"{section}.{key}" if section else key
            raise StudyError(f"unknown key {name}: allowed {', '.join(sorted(keys))}")


def parse(text):
    """The study described by TOML ``text``."""
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise StudyError(f"study description is not valid TOML: {e}") from e
    _known("", doc, {"name", "wind", "run", "climate", "results", "fmu", "variants"})
    d = Study()
    kw = {}
    if "name" in doc:
        name = doc["name"]
        if not isinstance(name, str) or not NAME.fullmatch(name):
            raise StudyError(f"invalid name = {name!r}: allowed letters, digits, '_', '-' "
                             f"and '.', not starting with '.' (it names the output folder "
                             f"out/study/<name>)")
        kw["name"] = name
    wind = _table(doc, "wind")
    _known("wind", wind, {"v_min", "v_max", "bin_width", "seeds", "base_seed", "model",
                          "turbulence_class", "dt"})
    kw["v_min"] = float(_number("wind", "v_min", wind.get("v_min", d.v_min), 0.0, 50.0))
    kw["v_max"] = float(_number("wind", "v_max", wind.get("v_max", d.v_max), kw["v_min"],
                                50.0, open_low=True))
    kw["bin_width"] = float(_number("wind", "bin_width", wind.get("bin_width", d.bin_width),
                                    0.0, kw["v_max"] - kw["v_min"], open_low=True))
    kw["seeds"] = _number("wind", "seeds", wind.get("seeds", d.seeds), 1, 10_000, integer=True)
    kw["base_seed"] = _number("wind", "base_seed", wind.get("base_seed", d.base_seed), 0,
                              2**63 - 1, integer=True)
    model = wind.get("model", d.wind_model)
    if not isinstance(model, str) or model not in WIND_MODELS:
        raise StudyError(f"invalid wind.model = {model!r}: allowed {', '.join(WIND_MODELS)}")
    kw["wind_model"] = model
    tclass = wind.get("turbulence_class", d.turbulence_class)
    if not isinstance(tclass, str) or tclass not in TURBULENCE_CLASSES:
        raise StudyError(f"invalid wind.turbulence_class = {tclass!r}: allowed A, B, C")
    kw["turbulence_class"] = tclass
    kw["wind_dt"] = float(_number("wind", "dt", wind.get("dt", d.wind_dt), 0.0, 10.0,
                                  open_low=True))
    run = _table(doc, "run")
    _known("run", run, {"duration", "output_interval"})
    kw["duration"] = float(_number("run", "duration", run.get("duration", d.duration), 0.0,
                                   36_000.0, open_low=True))
    kw["output_interval"] = float(_number("run", "output_interval",
                                          run.get("output_interval", d.output_interval),
                                          0.0, 0.1, open_low=True))
    duration, interval, wind_dt = kw["duration"], kw["output_interval"], kw["wind_dt"]
    both = (f"run.duration = {duration!r} with run.output_interval = {interval!r}")
    if interval > duration:
        raise StudyError(f"invalid {both}: allowed run.output_interval <= run.duration")
    steps = duration / interval
    if not steps < MAX_SAMPLES + 0.5:
        raise StudyError(f"invalid {both}: allowed at most {MAX_SAMPLES} samples per run "
                         f"(run.duration / run.output_interval), here {steps:.10g}")
    if abs(steps - round(steps)) > 1e-9 * steps:
        raise StudyError(f"invalid {both}: allowed a whole number of output intervals "
                         f"(run.duration / run.output_interval), here {steps:.10g}")
    if wind_dt < interval:
        raise StudyError(f"invalid wind.dt = {wind_dt}: allowed >= run.output_interval "
                         f"= {interval}")
    samples = duration / wind_dt  # at most steps, so within MAX_SAMPLES
    if samples < MIN_WIND_SAMPLES * (1 - 1e-9):
        raise StudyError(f"invalid wind.dt = {wind_dt!r} with run.duration = {duration!r}: "
                         f"allowed at least {MIN_WIND_SAMPLES} wind samples per run "
                         f"(run.duration / wind.dt), here {samples:.10g}")
    if abs(samples - round(samples)) > 1e-9 * samples:
        raise StudyError(f"invalid wind.dt = {wind_dt!r} with run.duration = {duration!r}: "
                         f"allowed a whole number of wind samples per run (run.duration / "
                         f"wind.dt), here {samples:.10g}")
    climate = _table(doc, "climate")
    _known("climate", climate, {"weibull_k", "weibull_c", "lifetime_years"})
    kw["weibull_k"] = float(_number("climate", "weibull_k",
                                    climate.get("weibull_k", d.weibull_k), 0.0, 20.0,
                                    open_low=True))
    kw["weibull_c"] = float(_number("climate", "weibull_c",
                                    climate.get("weibull_c", d.weibull_c), 0.0, 50.0,
                                    open_low=True))
    kw["lifetime_years"] = float(_number("climate", "lifetime_years",
                                         climate.get("lifetime_years", d.lifetime_years),
                                         0.0, 100.0, open_low=True))
    res = _table(doc, "results")
    _known("results", res, {"wohler_exponents", "reference_cycles", "force_bins",
                            "torque_bins", "range_bins", "mean_bins", "torque_range_bins"})
    exps = res.get("wohler_exponents", list(d.wohler_exponents))
    if not isinstance(exps, list) or not exps:
        raise StudyError(f"invalid results.wohler_exponents = {exps!r}: allowed a non-empty "
                         f"list of numbers in (0, 50]")
    kw["wohler_exponents"] = tuple(float(_number("results", "wohler_exponents", m, 0.0, 50.0,
                                                 open_low=True)) for m in exps)
    kw["reference_cycles"] = float(_number("results", "reference_cycles",
                                           res.get("reference_cycles", d.reference_cycles),
                                           0.0, 1e15, open_low=True))
    counts = {}
    for key in BIN_KEYS:
        kw[key], counts[key] = _bins("results", key, res[key] if key in res
                                     else list(getattr(d, key)))
    for ranges, means in RAINFLOW_AXES:
        cells = counts[ranges] * counts[means]
        if cells > MAX_CELLS:
            raise StudyError(f"invalid results.{ranges} = {list(kw[ranges])!r} with "
                             f"results.{means} = {list(kw[means])!r}: allowed at most "
                             f"{MAX_CELLS} rainflow cells (range bins × mean bins), here "
                             f"{counts[ranges]} × {counts[means]} = {cells}")
    fmu = _table(doc, "fmu")
    _known("fmu", fmu, {"parameters"})
    kw["parameters"] = _parameters("fmu.parameters", fmu.get("parameters", {}))
    variants = doc.get("variants", [])
    if not isinstance(variants, list):
        raise StudyError(f"invalid variants = {variants!r}: allowed an array of tables "
                         f"([[variants]])")
    if variants:
        out, names = [], set()
        for j, v in enumerate(variants):
            if not isinstance(v, dict):
                raise StudyError(f"invalid variants[{j}] = {v!r}: allowed a table with "
                                 f"name and parameters ([[variants]])")
            _known(f"variants[{j}]", v, {"name", "parameters"})
            name = v.get("name")
            if not isinstance(name, str) or not name.isidentifier() or name in names:
                raise StudyError(f"invalid variants[{j}].name = {name!r}: allowed a unique "
                                 f"identifier")
            names.add(name)
            params = _parameters(f"variants[{j}].parameters", v.get("parameters", {}))
            out.append((name, tuple(sorted(params.items()))))
        kw["variants"] = tuple(out)
    study = Study(**kw)
    if not study.bins():
        raise StudyError("the wind-speed range holds no bin")
    return study


def _parameters(section, table):
    if not isinstance(table, dict):
        raise StudyError(f"invalid {section}: allowed a table of FMU parameters")
    for key, value in table.items():
        if key in ("load_source", "v_wind"):
            raise StudyError(f"invalid {section}.{key}: the study drives the FMU through "
                             f"load_source wind_input and sets v_wind itself")
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise StudyError(f"invalid {section}.{key} = {value!r}: allowed a number")
    return dict(sorted(table.items()))


def load(path):
    """The study described in the TOML file ``path``."""
    with open(path, "rb") as f:
        data = f.read()
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise StudyError(f"study description {path} is not UTF-8 text (byte {e.start}: "
                         f"{e.reason})") from e
    return parse(text)
