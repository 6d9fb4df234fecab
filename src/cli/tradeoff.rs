//! `granular-gas tradeoff`: cost against error for the mean-field theory,
//! the event-driven engine over its settings and a soft-disk integrator,
//! against a converged reference (see [`crate::experiment::tradeoff`]).

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use super::Failure;
use crate::experiment::files::{check_writable, write_atomically, write_json};
use crate::experiment::run::RunError;
use crate::experiment::tradeoff::{self, Effort, Row, Scenario, SceneResult};
use crate::figures::tradeoff_chart;

/// Flags of `granular-gas tradeoff`.
#[derive(Args, Debug)]
pub struct TradeoffArgs {
    /// Folder for tradeoff.csv, tradeoff.json and tradeoff.png
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Only this scene (homogeneous, multiplicative)
    #[arg(long, value_name = "NAME")]
    scene: Option<String>,
    /// 256 disks and short windows: checks the pipeline in about a minute;
    /// the errors are then mostly statistical
    #[arg(long)]
    quick: bool,
}

/// A CSV field, quoted when it holds a comma or a quote.
fn field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\"").replace('\n', " "))
    } else {
        s.to_string()
    }
}

fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:e}")
    } else {
        "nan".into()
    }
}

/// The columns of `tradeoff.csv`.
pub const CSV_HEADER: &str = "scene,method,setting,cost_s_per_sim_s,cost_s_per_sample,error_t_eq,\
error_shape,error_t_eq_err,error_shape_err,t_eq,t_eq_err,kurtosis,wall_s,sim_s,transient_s,stationary,status";

fn csv_line(r: &Row) -> String {
    let (transient, stationary) = match r.measurement {
        Some(m) => (num(m.transient_s), m.stationary.to_string()),
        None => ("nan".into(), String::new()),
    };
    let (cost, per_sample, t_eq, t_eq_err, kurt, wall, sim) = match r.measurement {
        Some(m) => (
            m.cost_per_sim_s(),
            m.cost_per_sample(),
            m.t_eq,
            m.t_eq_err,
            m.kurtosis,
            m.wall_s,
            m.sim_s,
        ),
        None if r.method == "mean-field" => (0.0, 0.0, f64::NAN, f64::NAN, 3.0, 0.0, 0.0),
        None => (
            f64::NAN,
            f64::NAN,
            f64::NAN,
            f64::NAN,
            f64::NAN,
            f64::NAN,
            f64::NAN,
        ),
    };
    [
        field(r.scene),
        field(r.method),
        field(&r.setting),
        num(cost),
        num(per_sample),
        num(r.error_t_eq),
        num(r.error_shape),
        num(r.error_t_eq_err),
        num(r.error_shape_err),
        num(t_eq),
        num(t_eq_err),
        num(kurt),
        num(wall),
        num(sim),
        transient,
        stationary,
        field(&r.status),
    ]
    .join(",")
}

fn print_scene(s: &SceneResult) {
    let r = &s.reference;
    println!("\n{}", s.scene.title());
    println!(
        "  reference (event-driven, t_c = {:e} s, {} seeds, {} judged stationary, {:.1} s): \
         T_eq = {:.5e} ± {:.1e}, kurtosis = {:.3} ± {:.3}; T_mf = {:.5e}",
        tradeoff::REFERENCE_T_C,
        r.runs,
        r.stationary_runs,
        r.wall_s,
        r.t_eq,
        r.t_eq_err,
        r.kurtosis,
        r.kurtosis_err,
        r.t_mf
    );
    println!(
        "  {:<13} {:<52} {:>11} {:>11} {:>9} {:>9}",
        "method", "setting", "s/sim s", "s/sample", "err T_eq", "err kurt"
    );
    for row in &s.rows {
        match row.measurement {
            Some(m) => println!(
                "  {:<13} {:<52} {:>11.3e} {:>11.3e} {:>9.4} {:>9.4}",
                row.method,
                row.setting,
                m.cost_per_sim_s(),
                m.cost_per_sample(),
                row.error_t_eq,
                row.error_shape
            ),
            None if row.status == "ok" => println!(
                "  {:<13} {:<52} {:>11} {:>11} {:>9.4} {:>9.4}",
                row.method, row.setting, 0, 0, row.error_t_eq, row.error_shape
            ),
            None => println!(
                "  {:<13} {:<52} failed: {}",
                row.method, row.setting, row.status
            ),
        }
    }
}

pub fn tradeoff(a: &TradeoffArgs) -> Result<(), Failure> {
    let scenes: Vec<Scenario> = match a.scene.as_deref() {
        None => Scenario::ALL.to_vec(),
        Some(name) => vec![
            Scenario::ALL
                .into_iter()
                .find(|s| s.name() == name)
                .ok_or_else(|| {
                    Failure::Input(format!(
                        "unknown scene {name:?}; the scenes are: homogeneous, multiplicative"
                    ))
                })?,
        ],
    };
    let budget = if a.quick {
        Effort::QUICK
    } else {
        Effort::DEFAULT
    };
    std::fs::create_dir_all(&a.out).map_err(|e| {
        Failure::Input(format!("cannot create the folder {}: {e}", a.out.display()))
    })?;
    check_writable(&a.out.join("tradeoff.csv"))?;
    let started = Instant::now();
    let total = tradeoff::runs_per_scene(budget) * scenes.len();
    let mut done = 0;
    let mut results = Vec::new();
    for scene in scenes {
        let result = tradeoff::measure_scene(scene, budget, &mut |label| {
            done += 1;
            eprintln!(
                "[{done}/{total}, {:.0} s] {}: {label}",
                started.elapsed().as_secs_f64(),
                scene.name()
            );
        })
        .map_err(|e| match e {
            RunError::Engine(_) => Failure::Stopped(format!("the reference run stopped: {e}")),
            other => Failure::Input(other.to_string()),
        })?;
        print_scene(&result);
        results.push(result);
    }
    let csv = a.out.join("tradeoff.csv");
    write_atomically(&csv, |w| {
        writeln!(w, "{CSV_HEADER}")?;
        for s in &results {
            for r in &s.rows {
                writeln!(w, "{}", csv_line(r))?;
            }
        }
        Ok(())
    })?;
    let json = a.out.join("tradeoff.json");
    write_json(&json, &results)?;
    let png = a.out.join("tradeoff.png");
    tradeoff_chart::draw(&png, &results).map_err(Failure::Input)?;
    eprintln!(
        "wrote {}, {} and {} in {:.0} s",
        csv.display(),
        json.display(),
        png.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
