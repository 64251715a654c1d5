//! `operating-point V [V ...]`: the static operating point of the turbine at each
//! steady wind speed V \[m/s\], one JSON object per line (SI units, angles in rad),
//! for the drivetrain system's initial values and steady-wind checks.

use std::io::Write;
use std::process::ExitCode;

use turbine_steady::Turbine;

fn main() -> ExitCode {
    let turbine = Turbine::default();
    let mut winds = Vec::new();
    for arg in std::env::args().skip(1) {
        match arg.parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => winds.push(v),
            _ => {
                let _ = writeln!(
                    std::io::stderr(),
                    "operating-point: `{arg}` is not a wind speed > 0 in m/s"
                );
                return ExitCode::FAILURE;
            }
        }
    }
    if winds.is_empty() {
        let _ = writeln!(
            std::io::stderr(),
            "usage: operating-point V [V ...]   (steady wind speeds in m/s)"
        );
        return ExitCode::FAILURE;
    }
    // (Not `println!`, which panics on a closed or full standard output.)
    let mut out = std::io::stdout().lock();
    for v in winds {
        let p = turbine.operating_point(v);
        let written = writeln!(
            out,
            "{{\"wind\": {:?}, \"rotor_speed\": {:?}, \"generator_speed\": {:?}, \
             \"pitch\": {:?}, \"generator_torque\": {:?}, \"aero_torque\": {:?}, \
             \"aero_power\": {:?}, \"electrical_power\": {:?}, \"tip_speed_ratio\": {:?}, \
             \"cp\": {:?}, \"region\": \"{:?}\", \"gearbox_ratio\": {:?}}}",
            p.wind,
            p.rotor_speed,
            p.generator_speed,
            p.pitch,
            p.generator_torque,
            p.aero_torque,
            p.aero_power,
            p.electrical_power,
            p.tip_speed_ratio,
            p.cp,
            p.region,
            turbine.data.gearbox_ratio,
        );
        if let Err(e) = written.and_then(|()| out.flush()) {
            let _ = writeln!(std::io::stderr(), "operating-point: cannot write: {e}");
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
