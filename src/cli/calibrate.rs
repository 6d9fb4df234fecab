//! `granular-gas calibrate`: the two measurements whose method is fixed on
//! data with a known answer before the gas is looked at: how often the
//! stationarity test errs, on synthetic series and on an elastic gas
//! ([`crate::analysis::stationarity::calibration`],
//! [`crate::experiment::calibration`]), and which fit of α recovers known
//! exponents best ([`crate::figures::alpha_method`]).

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use serde_json::json;

use super::Failure;
use crate::analysis::stationarity::calibration::{self, CalibrationRow, TAU_FRACTIONS};
use crate::analysis::stationarity::{DRIFT_Z, WINDOW_TAUS};
use crate::experiment::calibration::elastic_gas;
use crate::experiment::files::{check_writable, write_atomically, write_json};
use crate::figures::alpha_method::{self, MethodScore};

/// Flags of `granular-gas calibrate`.
#[derive(Args, Debug)]
pub struct CalibrateArgs {
    /// Folder for stationarity-calibration.csv and .json
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Synthetic series per row
    #[arg(long, default_value_t = 1000, value_name = "K")]
    series: usize,
    /// Samples per synthetic series
    #[arg(long, default_value_t = 4000, value_name = "N")]
    samples: usize,
    /// Windows the elastic gas's run is cut into (0: no elastic gas)
    #[arg(long, default_value_t = 200, value_name = "K")]
    windows: usize,
    /// Samples per window of the elastic gas
    #[arg(long, default_value_t = 1000, value_name = "N")]
    window_samples: usize,
    /// Sample interval of the elastic gas, s
    #[arg(long, default_value_t = 1e-4, value_name = "SECONDS")]
    sample: f64,
    /// Skip the α-method study
    #[arg(long)]
    no_alpha: bool,
    /// Ensembles per distribution of the α-method study
    #[arg(long, default_value_t = alpha_method::REPLICAS, value_name = "K")]
    alpha_replicas: usize,
}

/// The columns of `stationarity-calibration.csv`.
pub const CSV_HEADER: &str = "process,tau_over_length,tau_int_over_length,drift_se,series,\
flagged,too_short,drifting,unsettled";

fn csv_line(r: &CalibrationRow) -> String {
    format!(
        "{},{},{},{},{},{},{},{},{}",
        r.process,
        r.tau_over_length,
        r.tau_int_over_length,
        r.drift_se,
        r.series,
        r.flagged,
        r.too_short,
        r.drifting,
        r.unsettled
    )
}

/// The rows as a Markdown table: one line per process and correlation
/// time, the flagged share at each drift.
pub fn markdown(rows: &[CalibrationRow]) -> String {
    let mut s = String::from(
        "| process | τ / length | τ_int / length | false alarms (too short, drift, unsettled) | flagged at 1 SE | 3 SE | 5 SE |\n\
         | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n",
    );
    for group in rows.chunks(calibration::DRIFTS.len()) {
        let r0 = &group[0];
        let pct = |x: f64| format!("{:.1}%", 100.0 * x);
        let at = |k: f64| {
            group
                .iter()
                .find(|r| r.drift_se == k)
                .map_or("n/a".to_string(), |r| pct(r.flagged))
        };
        s += &format!(
            "| {} | {:.3} | {:.3} | {} ({}, {}, {}) | {} | {} | {} |\n",
            r0.process,
            r0.tau_over_length,
            r0.tau_int_over_length,
            pct(r0.flagged),
            pct(r0.too_short),
            pct(r0.drifting),
            pct(r0.unsettled),
            at(1.0),
            at(3.0),
            at(5.0)
        );
    }
    s
}

pub fn calibrate(a: &CalibrateArgs) -> Result<(), Failure> {
    if a.series < 10
        || a.samples < 100
        || (a.windows > 0 && (a.windows < 10 || a.window_samples < 100))
    {
        return Err(Failure::Input(format!(
            "calibrate needs --series ≥ 10 and --samples ≥ 100, and with an elastic gas \
             --windows ≥ 10 and --window-samples ≥ 100 (got {}, {}, {}, {})",
            a.series, a.samples, a.windows, a.window_samples
        )));
    }
    if !(a.sample.is_finite() && a.sample > 0.0) {
        return Err(Failure::Input(format!(
            "--sample {}: the sample interval must be a positive number of seconds",
            a.sample
        )));
    }
    let total = (a.windows * a.window_samples) as f64;
    if total > 1e7 {
        return Err(Failure::Input(format!(
            "--windows × --window-samples = {total}: at most 1e7 samples"
        )));
    }
    std::fs::create_dir_all(&a.out).map_err(|e| {
        Failure::Input(format!("cannot create the folder {}: {e}", a.out.display()))
    })?;
    let csv = a.out.join("stationarity-calibration.csv");
    check_writable(&csv)?;
    let started = Instant::now();
    eprintln!(
        "synthetic series: {} per row, {} samples each",
        a.series, a.samples
    );
    let mut rows = calibration::table(a.samples, a.series, &TAU_FRACTIONS);
    eprintln!(
        "synthetic series done in {:.0} s",
        started.elapsed().as_secs_f64()
    );
    let elastic = if a.windows > 0 {
        eprintln!(
            "elastic gas: N = 1089, {} windows of {} samples of {} s",
            a.windows, a.window_samples, a.sample
        );
        let e = elastic_gas(a.windows, a.window_samples, a.sample, &mut |_| {})
            .map_err(|e| Failure::Stopped(e.to_string()))?;
        rows.extend(e.rows.iter().copied());
        Some(e)
    } else {
        None
    };
    print!("{}", markdown(&rows));
    write_atomically(&csv, |w| {
        writeln!(w, "{CSV_HEADER}")?;
        for r in &rows {
            writeln!(w, "{}", csv_line(r))?;
        }
        Ok(())
    })?;
    let json_path = a.out.join("stationarity-calibration.json");
    let value = json!({
        "drift_z": DRIFT_Z,
        "window_taus": WINDOW_TAUS,
        "samples": a.samples,
        "series": a.series,
        "rows": rows,
        "elastic_gas": elastic,
    });
    write_json(&json_path, &value)?;
    eprintln!("wrote {} and {}", csv.display(), json_path.display());
    if !a.no_alpha {
        alpha_study(a)?;
    }
    eprintln!("done in {:.0} s", started.elapsed().as_secs_f64());
    Ok(())
}

/// The α-method study: every candidate's bias and scatter on every known
/// distribution, ranked; `alpha-method.{csv,json}`.
fn alpha_study(a: &CalibrateArgs) -> Result<(), Failure> {
    if !(2..=1000).contains(&a.alpha_replicas) {
        return Err(Failure::Input(format!(
            "--alpha-replicas {}: in [2, 1000]",
            a.alpha_replicas
        )));
    }
    eprintln!(
        "α methods: {} candidates, {} distributions, {} ensembles of each of {:?} velocities",
        alpha_method::candidates().len(),
        alpha_method::TRUTHS.len(),
        a.alpha_replicas,
        alpha_method::SAMPLES
    );
    let mut scores = alpha_method::study(&alpha_method::SAMPLES, a.alpha_replicas);
    let best = alpha_method::best(&scores).method;
    scores.sort_by(|x, y| x.score.total_cmp(&y.score));
    println!();
    println!("{}", alpha_markdown(&scores, 8));
    println!(
        "chosen (least worst-case error over the stretched exponentials; within {}× of it, \
         count-weighted, the widest range, the finest bins, the least count): {}; \
         declared for the figures: {}{}",
        alpha_method::TIE,
        best.label(),
        alpha_method::DECLARED.label(),
        if best == alpha_method::DECLARED {
            " (the same)"
        } else {
            " (DIFFERENT: the declaration is out of date)"
        }
    );
    let csv = a.out.join("alpha-method.csv");
    write_atomically(&csv, |w| {
        writeln!(
            w,
            "rank,method,weighting,v_max,bin_width,min_count,score,truth,alpha_true,samples,bias,sd,failed"
        )?;
        for (k, s) in scores.iter().enumerate() {
            for r in &s.recoveries {
                let m = &s.method;
                writeln!(
                    w,
                    "{},\"{}\",{},{},{},{},{},\"{}\",{},{},{},{},{}",
                    k + 1,
                    s.label,
                    match m.weighting {
                        crate::analysis::fit::Weighting::Unweighted => "unweighted",
                        crate::analysis::fit::Weighting::Counts => "count-weighted",
                    },
                    m.v_max,
                    m.bin_width(),
                    m.min_count,
                    s.score,
                    r.truth.label(),
                    r.truth.alpha(),
                    r.samples,
                    r.bias,
                    r.sd,
                    r.failed
                )?;
            }
        }
        Ok(())
    })?;
    let json_path = a.out.join("alpha-method.json");
    let value = json!({
        "samples": alpha_method::SAMPLES,
        "replicas": a.alpha_replicas,
        "criterion": "least worst-case sqrt(bias² + sd²) over the five stretched exponentials (the mixtures reported, not scored)",
        "best": best,
        "declared": alpha_method::DECLARED,
        "ranked": scores,
    });
    write_json(&json_path, &value)?;
    eprintln!("wrote {} and {}", csv.display(), json_path.display());
    Ok(())
}

/// The `top` best methods as a Markdown table: bias (scatter) per
/// distribution.
pub fn alpha_markdown(ranked: &[MethodScore], top: usize) -> String {
    // the larger ensembles' columns: the smaller ones are in the CSV
    let size = *alpha_method::SAMPLES.last().expect("sizes");
    let mut s = String::from("| method | worst error |");
    for t in alpha_method::TRUTHS {
        s += &format!(
            " {} {} |",
            match t {
                alpha_method::Truth::Stretched { .. } => "α",
                alpha_method::Truth::Mixture { .. } => "mixture α",
            },
            t.alpha()
        );
    }
    s += "\n| --- | ---: |";
    for _ in alpha_method::TRUTHS {
        s += " ---: |";
    }
    s += "\n";
    for m in ranked.iter().take(top) {
        s += &format!("| {} | {:.3} |", m.label, m.score);
        for r in m.recoveries.iter().filter(|r| r.samples == size) {
            s += &format!(" {:+.3} ({:.3}) |", r.bias, r.sd);
        }
        s += "\n";
    }
    s
}
