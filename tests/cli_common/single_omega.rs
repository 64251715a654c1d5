//! A bifurcation run at one Ω, as the analysis tests use it.

use std::path::Path;

use clap::Parser;
use planetary_gear::cli::bifurcation::{self, BifurcationArgs};

use super::{out_dir, read_csv, OutDir};

#[derive(Parser)]
struct Wrap {
    #[command(flatten)]
    args: BifurcationArgs,
}

/// The summary (header, its one row) of `bifurcation` at the single Ω `omega`
/// without the convergence check, with the further arguments `extra` (each
/// `--set` and its value, flags); `name` names the output folder.
pub fn bifurcation_at(name: &str, omega: f64, extra: &[&str]) -> (Vec<String>, Vec<String>) {
    summary_in(&run_at(name, omega, extra))
}

/// [`bifurcation_at`] and the Poincaré section's `X` of every sampled period.
#[allow(dead_code)] // (not every test crate that includes this module calls it)
pub fn bifurcation_and_section_at(
    name: &str,
    omega: f64,
    extra: &[&str],
) -> ((Vec<String>, Vec<String>), Vec<f64>) {
    let dir = run_at(name, omega, extra);
    let (section_header, section_rows) = read_csv(&dir.join("bifurcation.csv"));
    let x = section_header.iter().position(|h| h == "X [1]").unwrap();
    let section = section_rows.iter().map(|r| r[x].parse().unwrap()).collect();
    (summary_in(&dir), section)
}

/// Runs `bifurcation` as [`bifurcation_at`] describes; returns its output folder
/// (removed when dropped).
fn run_at(name: &str, omega: f64, extra: &[&str]) -> OutDir {
    let dir = out_dir(name);
    let w = omega.to_string();
    let mut argv = vec![
        "test",
        "--out",
        dir.to_str().unwrap(),
        "--omega-min",
        &w,
        "--omega-max",
        &w,
        "--points",
        "1",
        "--check-periods",
        "0",
    ];
    argv.extend(extra);
    bifurcation::run(&Wrap::parse_from(argv).args).unwrap();
    dir
}

/// The summary's header and its one row in the output folder `dir`.
fn summary_in(dir: &Path) -> (Vec<String>, Vec<String>) {
    let (header, mut rows) = read_csv(&dir.join("bifurcation_summary.csv"));
    (header, rows.remove(0))
}
