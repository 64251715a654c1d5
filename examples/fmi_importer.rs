//! PlanetaryGear through the Rust `fmi` crate's FMI 2.0 importer.
//!
//! ```sh
//! cargo build --release && target/release/planetary-gear fmu  # target/fmu/PlanetaryGear.fmu
//! cargo run --release --example fmi_importer  # or: … -- path/to/PlanetaryGear.fmu
//! ```
//!
//! Imports the packaged FMU, instantiates it for Co-Simulation, selects the
//! `torque_input` load source (Integer code 3) and a higher damping ratio, drives the
//! carrier torque `T_in` with a step from 700 to 800 kN·m at t = 0.5 s, and prints
//! the sun-planet mesh force every 0.1 s for one second.

use std::path::PathBuf;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiImport, FmiInstance};

/// The value reference of the variable called `name` in the model description.
fn value_reference(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variables
        .variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("the FMU has no variable {name}"))
        .value_reference
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("target/fmu/PlanetaryGear.fmu"));
    let import = fmi::import::from_path::<Fmi2Import>(&path)?;
    let vr = |name| value_reference(&import, name);
    let mut gear = import.instantiate_cs("gear", false, false)?;

    FmiInstance::enter_initialization_mode(&mut gear, None, 0.0, Some(1.0))?;
    gear.set_integer(&[vr("load_source")], &[3])?; // 3 = torque_input
    gear.set_real(&[vr("zeta")], &[0.08])?;
    FmiInstance::exit_initialization_mode(&mut gear)?;

    let h = 1e-3;
    println!("   t [s]   T_in [kN·m]   F_sp1 [kN]   F_rp1 [kN]");
    for k in 0..1000 {
        let t = k as f64 * h;
        let torque = if t < 0.5 { 700e3 } else { 800e3 };
        gear.set_real(&[vr("T_in")], &[torque])?;
        gear.do_step(t, h, true)?;
        if (k + 1) % 100 == 0 {
            let mut force = [0.0; 2];
            gear.get_real(&[vr("F_sp1"), vr("F_rp1")], &mut force)?;
            println!(
                "{:8.3}   {:11.1}   {:10.1}   {:10.1}",
                t + h,
                torque / 1e3,
                force[0] / 1e3,
                force[1] / 1e3
            );
        }
    }
    FmiInstance::terminate(&mut gear)?;
    Ok(())
}
