"""A non-default value for every parameter of the FMU's model description, shared
by the fmpy and libcosim tests that set them all."""

# Values for every parameter (all causality="parameter" Reals and Integers), inside
# their ranges and valid together: the sequentially phased stage of the same size
# (z_r = z_s + 2 z_p, README "Load sharing"), load source 8 `shaft_coupled`, solver 3
# `rk4_guarded` (which reads rtol, max_step and rk4_step), distinct planet position
# errors and a ring-planet phase of a quarter mesh cycle (these start at 0); every
# other Integer one above its start, and the j-th other Real (j = 0, 1, …) its start
# times 1 + 0.002 (j + 1) (0.2 % to 7 %: distinct factors, so that a value the model
# ignored is not hidden by another one that scales with it).
CHOSEN = {"z_s": 22, "z_p": 38, "z_r": 98, "load_source": 8, "solver": 3,
          "gamma_rs": 0.25, "e_pos1": 10e-6, "e_pos2": -5e-6, "e_pos3": 2e-6}


def every_parameter(description):
    """name -> non-default value of every parameter of the model description."""
    values = {}
    j = 0
    for v in description.modelVariables:
        if v.causality != "parameter":
            continue
        assert v.type in ("Real", "Integer"), v.name
        if v.name in CHOSEN:
            x = CHOSEN[v.name]
        elif v.type == "Integer":
            x = int(v.start) + 1
        else:
            x = float(v.start) * (1 + 0.002 * (j + 1))
            j += 1
        assert float(v.min) <= x <= float(v.max), (v.name, x, v.min, v.max)
        assert x != float(v.start), v.name
        values[v.name] = x
    assert len(values) == 47
    return values
