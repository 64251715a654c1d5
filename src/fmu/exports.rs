//! The exported FMI 2.0 functions of the FMU (the complete common and Co-Simulation
//! sets, 34 symbols, and nothing else), generated for [`PlanetaryGear`]; the contract
//! of each is documented in `fmi2_export::calls`.

use super::PlanetaryGear;

fmi2_export::export_fmi2!(PlanetaryGear);
