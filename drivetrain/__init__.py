"""The closed-loop drivetrain co-simulation: the project's five FMUs (Wind, Rotor,
PlanetaryGear with load source 8 ``shaft_coupled``, Generator, Controller) wired by an
OSP system structure and run by OSP libcosim (libcosimpy), with a second master (a
Gauss-Seidel loop over fmpy) for comparison. See docs/DRIVETRAIN.md."""
