"""The study's load spectra against independent references: rainflow counting
against the ``rainflow`` package (an independent ASTM E1049-85 implementation) and
the standard's own example, the DEL of a pure sine, the Kaimal wind signal against
the normal turbulence model's σ and the closed-form Kaimal spectrum, the LDD of a real FMU run against the
simulated time, and the refusal of invalid study descriptions."""

import math

import numpy as np
import pytest
import rainflow as reference

from study import config, loads, task, wind
from study import rainflow


def as_multiset(ranges, means, counts):
    return sorted(zip(np.round(ranges, 12), np.round(means, 12), counts))


@pytest.mark.parametrize("seed", range(20))
def test_rainflow_matches_the_rainflow_package_on_random_sequences(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 3000))
    # Mixed signals: white noise, random walks, and repeated values (plateaus).
    x = [rng.normal(size=n), np.cumsum(rng.normal(size=n)),
         np.round(rng.normal(size=n) * 3)][seed % 3]
    ours = as_multiset(*rainflow.cycles(x))
    theirs = as_multiset(*np.array([(r, m, c) for r, m, c, *_ in reference.extract_cycles(x)]
                                   ).reshape(-1, 3).T)
    assert ours == theirs


def test_rainflow_of_the_astm_e1049_example():
    # ASTM E1049-85 (reapproved 2017), Fig. 6 and its table of counts: load
    # sequence -2, 1, -3, 5, -1, 3, -4, 4, -2 gives ranges 3 (0.5 cycle), 4 (1.5),
    # 6 (0.5), 8 (1.0), 9 (0.5).
    ranges, _, counts = rainflow.cycles([-2, 1, -3, 5, -1, 3, -4, 4, -2])
    table = {}
    for r, c in zip(ranges, counts):
        table[r] = table.get(r, 0.0) + c
    assert table == {3.0: 0.5, 4.0: 1.5, 6.0: 0.5, 8.0: 1.0, 9.0: 0.5}


@pytest.mark.parametrize("exponent", [3.0, 6.6, 8.7])
def test_del_of_a_pure_sine_equals_its_range(exponent):
    amplitude, periods, per_period = 123.4e3, 50, 64
    t = np.arange(periods * per_period + 1) / per_period
    x = 2e5 + amplitude * np.cos(2 * np.pi * t)
    ranges, _, counts = rainflow.cycles(x)
    assert math.isclose(counts.sum(), periods, rel_tol=1e-12)
    damage = loads.damage_sums(ranges, counts, [exponent])[0]
    got = loads.damage_equivalent_load(damage, exponent, periods)
    assert math.isclose(got, 2 * amplitude, rel_tol=1e-12)


@pytest.mark.parametrize("exponent", [3.0, 6.6, 8.7])
def test_load_cycle_del_is_the_power_mean_over_the_tooth_engagements(exponent):
    # Two load levels, 300 kN for 3 s and 100 kN for 1 s at 30 mesh cycles per
    # second, then 1 s in the gap (force 0) and 1 s on the back flank (−50 kN), and
    # 1 s of backward rotation at standstill: Miner over 120 cycles at 300 kN and 30
    # at 100 kN; the gap, the back flank and the backward cycles do no damage to the
    # drive flank, and only forward rotation counts cycles.
    dt = 1e-3
    t = np.arange(7000) * dt
    force = np.select([t < 3, t < 4, t < 5, t < 6], [300e3, 100e3, 0.0, -50e3], 200e3)
    rate = np.where(t < 6, 30.0, -2.0)
    damage, cycles = loads.load_cycle_damage_sums(force, rate, dt, [exponent])
    assert math.isclose(cycles, 30.0 * 6, rel_tol=1e-9)
    expected = 90.0 * 300e3**exponent + 30.0 * 100e3**exponent
    assert math.isclose(damage[0], expected, rel_tol=1e-9)
    # Over its own cycles, the m-th power mean; at N_ref the constant force of the
    # same damage in N_ref cycles.
    own = loads.damage_equivalent_load(damage[0], exponent, cycles)
    assert math.isclose(own, (expected / 180.0) ** (1 / exponent), rel_tol=1e-9)
    assert 100e3 < own < 300e3
    at_reference = loads.damage_equivalent_load(damage[0], exponent, 1e7)
    assert math.isclose(at_reference, own * (180.0 / 1e7) ** (1 / exponent), rel_tol=1e-9)
    assert loads.damage_equivalent_load(0.0, exponent, 0.0) == 0.0


def test_turning_points_drop_plateaus_and_monotone_runs():
    x = [0, 1, 1, 2, 2, 1, 0, 0, 3]
    assert rainflow.turning_points(x).tolist() == [0, 2, 0, 3]


def test_kaimal_signal_has_the_bin_mean_and_the_standard_deviation_of_the_ntm():
    # IEC 61400-1 ed. 3 normal turbulence model, class B (the default): σ1 =
    # I_ref (0.75 V + 5.6), I_ref = 0.14. Over one period of the series (the run) the
    # variance of a sum of full cosines is the sum of their variances whatever the
    # phases, so every run holds σ1 to round-off (no speed is clipped at 0 here).
    study = config.Study(duration=600.0, wind_dt=0.05)
    for v_mean in (4.0, 6.0, 12.0, 20.0, 24.0):
        dt, v = wind.signal(study, v_mean, [1, 0, 0, 7])
        assert dt == 0.05 and v.size == 12001 and v[0] == v[-1]
        assert np.min(v) > 0.0
        assert abs(np.mean(v[:-1]) - v_mean) < 1e-12 * v_mean
        sigma_ntm = 0.14 * (0.75 * v_mean + 5.6)
        assert math.isclose(np.std(v[:-1]), sigma_ntm, rel_tol=1e-9), (v_mean, np.std(v))
    # Deterministic and seed-dependent.
    a = wind.signal(study, 12.0, [1, 0, 0, 7])[1]
    assert np.array_equal(a, wind.signal(study, 12.0, [1, 0, 0, 7])[1])
    assert not np.array_equal(a, wind.signal(study, 12.0, [1, 0, 0, 8])[1])


@pytest.mark.parametrize("v_mean", [5.0, 12.0, 22.0])
def test_kaimal_signal_has_the_shape_of_the_kaimal_spectrum(v_mean):
    # The periodogram of the run at f_j = j/T is γ S(f_j) with one constant γ for
    # every j (the band's scale to σ1), S the closed-form Kaimal spectrum
    # 4σ²(L/V)/(1 + 6fL/V)^(5/3), L = 8.1·42 m: a wrong exponent, length scale or
    # frequency axis changes the ratio across the 5999 frequencies.
    study = config.Study(duration=600.0, wind_dt=0.05)
    dt, v = wind.signal(study, v_mean, [2, 0, 0, 3])
    m = v.size - 1
    power = np.abs(np.fft.rfft(v[:-1] - v_mean)) ** 2 * 2.0 / m**2  # a_j² per component
    f = np.arange(power.size) / (m * dt)
    length = 8.1 * 42.0
    kaimal = 4.0 * (length / v_mean) / (1.0 + 6.0 * f * length / v_mean) ** (5.0 / 3.0)
    ratio = power[1:-1] / (2.0 * kaimal[1:-1] / (m * dt))
    assert np.max(np.abs(ratio / np.mean(ratio) - 1.0)) < 1e-9
    assert power[0] < 1e-20 and power[-1] < 1e-20  # no mean offset, no Nyquist term


def test_ldd_of_an_fmu_run_sums_to_the_simulated_time(fmu_path):
    study = config.parse("""
        [wind]
        v_min = 9.0
        v_max = 11.0
        seeds = 1
        [run]
        duration = 1.0
        [fmu.parameters]
        e_pos1 = 30e-6
    """)
    with open(fmu_path, "rb") as f:
        result = task.compute(task.tasks(study)[0], study, f.read())
    assert result["duration"] == 1.0
    # The result is stamped with the digest of the description and this FMU file.
    assert result["digest"] == study.digest(config.fmu_sha256(fmu_path))
    for signal in task.SIGNALS:
        assert math.isclose(result[f"{signal}/time"].sum(), 1.0, rel_tol=1e-12), signal
        assert result[f"{signal}/time"][[0, -1]].sum() == 0.0, "no load outside the bins"
    # Load cycles: mesh cycles ∫ f_mesh dt ≈ 33.8 Hz · 1 s near rated speed (10 m/s).
    cycles = result["F_sp1/cycles"].sum()
    assert 25.0 < cycles < 34.0, cycles
    assert math.isclose(result["T_c/cycles"].sum(), cycles / 99, rel_tol=1e-12)
    # The tooth's load cycles are the mesh cycles (the carrier turns forward all
    # the time), and their equivalent force, a power mean (over the cycles, which
    # come at an almost constant rate), lies between the mean force and its maximum
    # and grows with the exponent.
    assert study.wohler_exponents == (6.6, 8.7)
    for signal in task.MESHES:
        assert math.isclose(result[f"{signal}/load_cycles"],
                            result[f"{signal}/cycles"].sum(), rel_tol=1e-12)
        per_cycle = [loads.damage_equivalent_load(d, m, result[f"{signal}/load_cycles"])
                     for m, d in zip(study.wohler_exponents,
                                     result[f"{signal}/load_cycle_damage"])]
        assert result[f"{signal}/mean"] < per_cycle[0] < per_cycle[1] < result[f"{signal}/max"]
    # With planet 1's pin ahead the load sharing is unequal all the time.
    assert result["K_gamma_sp/max"] > 1.05
    assert math.isclose(result["K_gamma_sp/time"].sum(), 1.0, rel_tol=1e-12)


@pytest.mark.parametrize("text, message", [
    ("[wind]\nseeds = 0", "invalid wind.seeds = 0: allowed integer in [1, 10000]"),
    ("[wind]\nbin_width = -2.0", "invalid wind.bin_width = -2.0"),
    ("[wind]\nmodel = 'gusty'", "invalid wind.model = 'gusty': allowed kaimal, constant"),
    ("[run]\nduration = 0", "invalid run.duration = 0: allowed number in (0.0, 36000.0]"),
    ("[run]\nduration = 1.0001", "invalid run.duration = 1.0001 with run.output_interval = "
                                 "0.0005: allowed a whole number of output intervals "
                                 "(run.duration / run.output_interval), here 2000.2"),
    ("[results]\nwohler_exponents = []", "invalid results.wohler_exponents"),
    ("[fmu.parameters]\nload_source = 1", "load_source wind_input"),
    ("[colour]\nx = 1", "unknown key colour"),
    # A section given as a scalar or an array: named, no TypeError or AttributeError.
    ("wind = 5", "invalid wind = 5: allowed a table"),
    ("run = 'long'", "invalid run = 'long': allowed a table"),
    ("climate = [1]", "invalid climate = [1]: allowed a table"),
    ("results = 1.5", "invalid results = 1.5: allowed a table"),
    ("fmu = 3", "invalid fmu = 3: allowed a table"),
    ("fmu = {parameters = 3}", "invalid fmu.parameters: allowed a table"),
    ("variants = [1]", "invalid variants[0] = 1: allowed a table"),
    ("variants = 5", "invalid variants = 5: allowed an array of tables"),
    ("[variants]\nname = 'a'", "invalid variants = {'name': 'a'}: allowed an array"),
    ("[[variants]]\nname = 'a'\nparameters = 2", "invalid variants[0].parameters"),
    ("[wind]\nturbulence_class = ['A']", "invalid wind.turbulence_class = ['A']"),
    ("[wind]\nmodel = ['kaimal']", "invalid wind.model = ['kaimal']"),
    # The name is one folder under out/study/.
    ("name = '../../x'", "invalid name = '../../x': allowed letters, digits"),
    ("name = '/tmp/x'", "invalid name = '/tmp/x'"),
    ("name = 'a/b'", "invalid name = 'a/b'"),
    ("name = '.hidden'", "not starting with '.'"),
    ("name = '..'", "invalid name = '..'"),
    ("name = ''", "invalid name = ''"),
    ("name = 'a b'", "invalid name = 'a b'"),
    ("name = 3", "invalid name = 3"),
    # Samples per run: refused before a task allocates its output series.
    ("[run]\nduration = 36000\noutput_interval = 1e-9",
     "invalid run.duration = 36000.0 with run.output_interval = 1e-09: allowed at most "
     "7200000 samples per run (run.duration / run.output_interval), here 3.6e+13"),
    ("[run]\nduration = 3600.0005",
     "invalid run.duration = 3600.0005 with run.output_interval = 0.0005: allowed at most "
     "7200000 samples per run (run.duration / run.output_interval), here 7200001"),
    ("[run]\nduration = 36000\noutput_interval = 5e-324", "samples per run "
     "(run.duration / run.output_interval), here inf"),
    ("[run]\nduration = 0.05\noutput_interval = 0.1",
     "invalid run.duration = 0.05 with run.output_interval = 0.1: allowed "
     "run.output_interval <= run.duration"),
    ("[run]\nduration = 0.1\n[wind]\ndt = 0.05",
     "invalid wind.dt = 0.05 with run.duration = 0.1: allowed at least 3 wind samples per "
     "run (run.duration / wind.dt), here 2"),
    ("[run]\nduration = 0.1\noutput_interval = 0.1\n[wind]\ndt = 0.1",
     "invalid wind.dt = 0.1 with run.duration = 0.1: allowed at least 3 wind samples"),
    ("[run]\nduration = 1.0\n[wind]\ndt = 0.07",
     "invalid wind.dt = 0.07 with run.duration = 1.0: allowed a whole number of wind "
     "samples per run (run.duration / wind.dt), here 14.28571429"),
    # Bins: refused before every task fails on them after its simulation.
    ("[results]\nforce_bins = [0.0, inf, 5e3]",
     "invalid results.force_bins = [0.0, inf, 5000.0]: allowed finite numbers"),
    ("[results]\ntorque_bins = [nan, 1e6, 1e4]",
     "invalid results.torque_bins = [nan, 1000000.0, 10000.0]: allowed finite numbers"),
    ("[results]\nrange_bins = [0.0, 600e3, inf]",
     "invalid results.range_bins = [0.0, 600000.0, inf]: allowed finite numbers"),
    ("[results]\nmean_bins = [5.0, 5.0, 1.0]",
     "invalid results.mean_bins = [5.0, 5.0, 1.0]: allowed low < high"),
    ("[results]\nforce_bins = [10.0, -10.0, 1.0]",
     "invalid results.force_bins = [10.0, -10.0, 1.0]: allowed low < high"),
    ("[results]\ntorque_bins = [0.0, 1e6, 0]",
     "invalid results.torque_bins = [0.0, 1000000.0, 0]: allowed width > 0"),
    ("[results]\ntorque_range_bins = [0.0, 1e6, -1.0]",
     "invalid results.torque_range_bins = [0.0, 1000000.0, -1.0]: allowed width > 0"),
    ("[results]\nrange_bins = [0.0, 600e3, 1e-9]",
     "invalid results.range_bins = [0.0, 600000.0, 1e-09]: allowed 1 to 100000 bins "
     "((high - low) / width), here 6e+14"),
    ("[results]\nforce_bins = [0.0, 100001, 1.0]",
     "invalid results.force_bins = [0.0, 100001, 1.0]: allowed 1 to 100000 bins "
     "((high - low) / width), here 100001"),
    ("[results]\nmean_bins = [-1e308, 1e308, 1.0]",
     "invalid results.mean_bins = [-1e+308, 1e+308, 1.0]: allowed 1 to 100000 bins "
     "((high - low) / width), here inf"),
    ("[results]\ntorque_range_bins = [0.0, 1e-300, 1.0]",
     "invalid results.torque_range_bins = [0.0, 1e-300, 1.0]: allowed 1 to 100000 bins"),
    ("[results]\nforce_bins = [1e20, 1.000000000000001e20, 1.0]",
     "invalid results.force_bins = [1e+20, 1.000000000000001e+20, 1.0]: allowed a width "
     "the numbers resolve"),
    ("[results]\nforce_bins = [0.0, 1.0, true]",
     "invalid results.force_bins = [0.0, 1.0, True]: allowed [low, high, width], three "
     "numbers"),
    ("[results]\nmean_bins = [0.0, 1.0]",
     "invalid results.mean_bins = [0.0, 1.0]: allowed [low, high, width], three numbers"),
    ("[results]\nrange_bins = [0.0, 600e3, 100.0]\nmean_bins = [0.0, 900e3, 100.0]",
     "invalid results.range_bins = [0.0, 600000.0, 100.0] with results.mean_bins = "
     "[0.0, 900000.0, 100.0]: allowed at most 1000000 rainflow cells (range bins × mean "
     "bins), here 6000 × 9000 = 54000000"),
    ("[results]\ntorque_range_bins = [0.0, 1.2e6, 100.0]",
     "invalid results.torque_range_bins = [0.0, 1200000.0, 100.0] with "
     "results.torque_bins = [-100000.0, 1200000.0, 10000.0]: allowed at most 1000000 "
     "rainflow cells (range bins × mean bins), here 12000 × 130 = 1560000"),
])
def test_invalid_study_descriptions_are_refused_naming_key_value_and_range(text, message):
    with pytest.raises(config.StudyError, match=None) as e:
        config.parse(text)
    assert message in str(e.value)


@pytest.mark.parametrize("text, samples", [
    ("", 1_200_000),  # the default: 600 s at 0.5 ms
    ("[run]\nduration = 3600.0", config.MAX_SAMPLES),  # an hour at 0.5 ms: the cap
    ("[run]\nduration = 36000.0\noutput_interval = 0.1\n[wind]\ndt = 0.1", 360_000),
    ("[run]\nduration = 0.15\n[wind]\ndt = 0.05", 300),  # 3 wind samples
])
def test_run_lengths_up_to_the_sample_cap_are_accepted(text, samples):
    study = config.parse(text)
    assert round(study.duration / study.output_interval) == samples
    assert wind.signal(study, 10.0, [1, 0, 0, 0])[1].size >= config.MIN_WIND_SAMPLES


def test_the_fewest_wind_samples_allowed_give_a_finite_kaimal_signal():
    # 2 samples per run leave only the Nyquist term, which the synthesis drops:
    # its variance is 0 and the scaled signal nan. 3 is the least the parser allows.
    with np.errstate(divide="ignore", invalid="ignore"):
        two = wind.signal(config.Study(duration=0.1, wind_dt=0.05), 10.0, [1, 0, 0, 0])[1]
    assert np.all(np.isnan(two))
    study = config.parse("[run]\nduration = 0.15\n[wind]\ndt = 0.05")
    v = wind.signal(study, 10.0, [1, 0, 0, 0])[1]
    assert v.size == 4 and np.all(np.isfinite(v))
    assert np.std(v[:-1]) == pytest.approx(wind.turbulence_sigma(study, 10.0), rel=1e-9)


@pytest.mark.parametrize("text, force_bins, force_cells, torque_cells", [
    ("", 180, 120 * 90, 120 * 130),  # the defaults
    ("[results]\nforce_bins = [0.0, 1e5, 1.0]", 100_000, 120 * 90, 120 * 130),  # bin cap
    ("[results]\nrange_bins = [0.0, 1e6, 1e3]\nmean_bins = [0.0, 1e6, 1e3]", 180,
     1_000_000, 120 * 130),  # cell cap
    ("[results]\ntorque_range_bins = [0.0, 1e6, 1e4]\ntorque_bins = [0.0, 1e6, 1e2]", 180,
     120 * 90, 1_000_000),
])
def test_bins_up_to_the_caps_are_accepted_and_are_the_tasks_edges(text, force_bins,
                                                                  force_cells, torque_cells):
    study = config.parse(text)
    force, torque = task.signal_bins(study, "F_sp1"), task.signal_bins(study, "T_c")
    for b in (force, torque):
        for axis in ("load", "range", "mean"):
            assert np.all(np.diff(b[axis]) > 0)
    assert len(force["load"]) - 1 == force_bins
    assert (len(force["range"]) - 1) * (len(force["mean"]) - 1) == force_cells
    assert (len(torque["range"]) - 1) * (len(torque["mean"]) - 1) == torque_cells


@pytest.mark.parametrize("name", ["study", "turbine-B_2024.v2", "_x", "-x", "7"])
def test_identifier_like_names_are_accepted(name):
    assert config.parse(f"name = '{name}'").name == name


def test_a_description_that_is_not_utf8_is_refused_naming_the_file(tmp_path):
    path = tmp_path / "latin1.toml"
    path.write_bytes('name = "Windpark Süd"\n'.encode("latin-1"))
    with pytest.raises(config.StudyError) as e:
        config.load(path)
    assert f"study description {path} is not UTF-8 text" in str(e.value)


@pytest.mark.parametrize("parameters, message", [
    ("e_pos1 = 2e-3", "invalid fmu.parameters.e_pos1 = 0.002: allowed number in range [-1e-3, 1e-3]"),
    ("gears = 3", "invalid fmu.parameters.gears: the FMU has no such parameter"),
    ("harmonics = 2.5", "invalid fmu.parameters.harmonics = 2.5: allowed integer"),
])
def test_fmu_parameters_are_checked_against_the_model_description(fmu_path, parameters,
                                                                   message):
    from study import fmu_run
    study = config.parse(f"[fmu.parameters]\n{parameters}\n")
    with pytest.raises(ValueError) as e:
        fmu_run.check_parameters(fmu_path, study)
    assert message in str(e.value)


def test_gusts_above_cut_out_keep_the_turbine_in_power_production(fmu_path):
    study = config.parse("[wind]\nv_min = 22.0\nv_max = 24.0\nseeds = 1\n[run]\nduration = 20.0")
    from study import fmu_run
    _, samples = wind.signal(study, 23.0, [study.base_seed, 0, 0, 0])
    assert samples[: int(20 / study.wind_dt) + 1].max() > 25.0, "the series has such gusts"
    with open(fmu_path, "rb") as f:
        series = fmu_run.simulate(f.read(), study, [], 23.0, [study.base_seed, 0, 0, 0])
    assert series["v"].max() == 25.0
    # Region 3 throughout: the carrier torque stays at T_rated = P_rated / omega_rated.
    assert np.all(np.abs(series["T_c"] / (1.5e6 / 2.1428) - 1) < 1e-12)
