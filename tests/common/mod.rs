//! Helpers shared by the integration tests.
#![allow(dead_code)]

use granular_gas::experiment::run::{RunOutput, run};
use granular_gas::physics::{Params, Preset};

/// The parameters of a named preset.
pub fn preset(name: &str) -> Params {
    Preset::find(name)
        .unwrap_or_else(|| panic!("no preset {name}"))
        .params()
}

/// Runs `params` to the end, panicking on any error.
pub fn run_ok(params: &Params) -> RunOutput {
    run(params, &mut |_| {}).unwrap_or_else(|e| panic!("run failed: {e}"))
}

/// Henderson's contact value g(ν) = (1 - 7ν/16)/(1 - ν)², written out here
/// independently of the library's theory module.
pub fn henderson(nu: f64) -> f64 {
    (1.0 - 7.0 * nu / 16.0) / (1.0 - nu).powi(2)
}

/// `G_r = 8 a n sqrt(π T_r / m) g(ν)` of Eq. (3), s⁻¹, from the parameters.
pub fn g_r(p: &Params) -> f64 {
    let side = (p.n as f64 * std::f64::consts::PI * p.a * p.a / p.nu).sqrt();
    let n = p.n as f64 / (side * side);
    let t_r = p.m * p.v_r * p.v_r;
    8.0 * p.a * n * (std::f64::consts::PI * t_r / p.m).sqrt() * henderson(p.nu)
}

/// Mean-field steady temperature, Eq. (4).
pub fn t_mf(p: &Params) -> f64 {
    let a = (1.0 - p.r * p.r) / 4.0;
    (p.h_dr / (g_r(p) * a)).powf(2.0 / (3.0 - 2.0 * p.delta))
}

/// `python3` with the project-local `target/python` (where tests/run.sh
/// installs ASE and Pillow) ahead of any outer `PYTHONPATH`.
pub fn python3() -> std::process::Command {
    let local = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .expect("the target directory")
        .join("python");
    let mut path = std::ffi::OsString::from(&local);
    if let Some(outer) = std::env::var_os("PYTHONPATH") {
        path.push(":");
        path.push(outer);
    }
    let mut c = std::process::Command::new("python3");
    c.env("PYTHONPATH", path);
    c
}
