//! From run records to each figure's CSV (data with errors), JSON
//! (parameters and fitted values) and PNG.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64Mcg;
use serde_json::json;

use super::ensemble::RunRecord;
use super::plan::{FigurePlan, Point};
use super::plot::{COLORS, Chart, Series, draw};
use crate::analysis::fit::{StretchedExponential, Weighting, fit_stretched_exponential};
use crate::experiment::files;

/// Bins of the pooled, normalised distribution over ±[`RANGE`].
pub const BINS: usize = 160;
/// Half-width of the pooled distribution, in units of the rms `v_x`.
pub const RANGE: f64 = 8.0;
/// Bins with fewer counts are left out of the fits.
pub const MIN_COUNT: u64 = 10;
/// Bootstrap resamples of the runs for the error of α.
pub const BOOTSTRAP: usize = 200;

/// Γ(x) for x > 0 (Lanczos, g = 7, 9 terms; relative error ~1e-15).
pub fn gamma(x: f64) -> f64 {
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        return std::f64::consts::PI / ((std::f64::consts::PI * x).sin() * gamma(1.0 - x));
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (k, c) in C.iter().enumerate().skip(1) {
        a += c / (x + k as f64);
    }
    (2.0 * std::f64::consts::PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
}

/// A value with its uncertainty in the paper's style: `1.05(9)`.
pub fn paper_style(value: f64, error: f64) -> String {
    if !(error.is_finite() && error > 0.0) {
        return format!("{value:.3}");
    }
    let mut decimals = (-error.log10()).ceil().max(0.0) as usize;
    let mut digits = (error * 10f64.powi(decimals as i32)).round() as u64;
    if digits >= 10 && decimals > 0 {
        // 0.096 rounds to 0.10: one digit fewer
        decimals -= 1;
        digits = (error * 10f64.powi(decimals as i32)).round() as u64;
    }
    format!("{value:.decimals$}({digits})")
}

/// The normalised distribution of `v_x / rms` pooled over runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Pooled {
    /// Bin centres.
    pub centers: Vec<f64>,
    /// Counts (rebinned, so fractional).
    pub counts: Vec<f64>,
}

impl Pooled {
    /// Densities normalised over all counts.
    pub fn density(&self) -> Vec<f64> {
        let total: f64 = self.counts.iter().sum();
        let width = 2.0 * RANGE / BINS as f64;
        self.counts
            .iter()
            .map(|c| c / (total * width).max(1e-300))
            .collect()
    }

    /// Fit of the pooled distribution.
    pub fn fit(&self, weighting: Weighting) -> Option<StretchedExponential> {
        let counts: Vec<u64> = self.counts.iter().map(|c| c.round() as u64).collect();
        fit_stretched_exponential(
            &self.centers,
            &self.density(),
            &counts,
            0.0,
            MIN_COUNT,
            weighting,
        )
    }
}

/// Pools the window histograms of `records`, each scaled by its own rms
/// `v_x` (proportional re-binning of overlapping bins).
pub fn pool(records: &[&RunRecord]) -> Pooled {
    let width = 2.0 * RANGE / BINS as f64;
    let centers: Vec<f64> = (0..BINS)
        .map(|k| -RANGE + (k as f64 + 0.5) * width)
        .collect();
    let mut counts = vec![0.0; BINS];
    for r in records {
        let Some(var) = r.var_vx else { continue };
        if r.hist.is_empty() || var <= 0.0 {
            continue;
        }
        let sd = var.sqrt();
        let w = (r.hist_hi - r.hist_lo) / r.hist.len() as f64;
        for (k, &c) in r.hist.iter().enumerate() {
            if c == 0 {
                continue;
            }
            let a = (r.hist_lo + k as f64 * w) / sd;
            let b = a + w / sd;
            let first = (((a + RANGE) / width).floor().max(0.0)) as usize;
            let last = ((((b + RANGE) / width).ceil()) as usize).min(BINS);
            for (j, slot) in counts.iter_mut().enumerate().take(last).skip(first) {
                let lo = -RANGE + j as f64 * width;
                let overlap = (b.min(lo + width) - a.max(lo)).max(0.0);
                *slot += c as f64 * overlap / (b - a);
            }
        }
    }
    Pooled { centers, counts }
}

/// α of both weightings with bootstrap errors over runs.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct AlphaFit {
    /// Unweighted fit of ln f (tails count): value, bootstrap error.
    pub unweighted: (f64, f64),
    /// Count-weighted fit (core rules): value, bootstrap error.
    pub weighted: (f64, f64),
    /// The unweighted fit's parameters.
    pub fit: StretchedExponential,
    /// Bootstrap errors of the unweighted fit's `f_0` and `B`.
    pub f0_b_err: (f64, f64),
    /// Kurtosis of v_x, mean over runs.
    pub kurtosis: f64,
}

/// Fits the pooled distribution of `records` and bootstraps over runs.
pub fn alpha(records: &[&RunRecord], seed: u64) -> Option<AlphaFit> {
    let pooled = pool(records);
    let fit = pooled.fit(Weighting::Unweighted)?;
    let weighted = pooled.fit(Weighting::Counts)?;
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let (mut au, mut aw, mut f0s, mut bs) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    if records.len() > 1 {
        for _ in 0..BOOTSTRAP {
            let sample: Vec<&RunRecord> = (0..records.len())
                .map(|_| records[rng.random_range(0..records.len())])
                .collect();
            let p = pool(&sample);
            if let (Some(u), Some(w)) = (p.fit(Weighting::Unweighted), p.fit(Weighting::Counts)) {
                au.push(u.alpha);
                aw.push(w.alpha);
                f0s.push(u.f0);
                bs.push(u.b);
            }
        }
    }
    let sd = |v: &[f64]| {
        if v.len() < 2 {
            return f64::NAN;
        }
        let m = v.iter().sum::<f64>() / v.len() as f64;
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64).sqrt()
    };
    let k: Vec<f64> = records.iter().filter_map(|r| r.kurtosis).collect();
    Some(AlphaFit {
        unweighted: (fit.alpha, sd(&au)),
        weighted: (weighted.alpha, sd(&aw)),
        fit,
        f0_b_err: (sd(&f0s), sd(&bs)),
        kurtosis: k.iter().sum::<f64>() / k.len().max(1) as f64,
    })
}

/// Points `(x, y, error)` of one curve, grouped by the curve's parameter.
type Groups<K> = Vec<(K, Vec<(f64, f64, f64)>)>;
/// As [`Groups`], with the mean-field value as a fourth number.
type GroupsWithTheory = Vec<(f64, Vec<(f64, f64, f64, f64)>)>;

fn mean_err(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return (m, f64::NAN);
    }
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

fn write_text(path: &Path, text: &str) -> Result<(), String> {
    files::write_atomically(path, |w| w.write_all(text.as_bytes())).map_err(|e| e.to_string())
}

fn value(label: &str, key: &str) -> f64 {
    label
        .split(',')
        .find_map(|kv| kv.strip_prefix(key)?.strip_prefix('=')?.parse().ok())
        .unwrap_or(f64::NAN)
}

/// Writes `DIR/NAME.{csv,json,png}` for `plan` from `records` (by key).
pub fn write_figure(
    dir: &Path,
    plan: &FigurePlan,
    records: &HashMap<String, Vec<RunRecord>>,
) -> Result<serde_json::Value, String> {
    let of = |p: &Point| -> Vec<&RunRecord> {
        records
            .get(&p.key())
            .map(|v| v.iter().collect())
            .unwrap_or_default()
    };
    let name = plan.name;
    let mut csv = String::new();
    let mut series = Vec::new();
    let chart;
    let json;
    match name {
        "fig2" => {
            csv.push_str("delta,r,runs,t_ratio,t_ratio_err,t_ratio_maxwellian_closure\n");
            let mut by_delta: Groups<f64> = Vec::new();
            let mut points_json = Vec::new();
            for p in &plan.points {
                let (delta, r) = (value(&p.label, "delta"), value(&p.label, "r"));
                let ratios: Vec<f64> = of(p)
                    .iter()
                    .filter_map(|x| Some(x.t_eq? / x.t_mf?))
                    .collect();
                let (m, e) = mean_err(&ratios);
                let closure = gamma(1.0 + delta).powf(2.0 / (3.0 - 2.0 * delta));
                let _ = writeln!(csv, "{delta},{r},{},{m},{e},{closure}", ratios.len());
                points_json.push(json!({"delta": delta, "r": r, "runs": ratios.len(), "t_ratio": m, "t_ratio_err": e}));
                match by_delta.iter_mut().find(|(d, _)| *d == delta) {
                    Some((_, v)) => v.push((r, m, e)),
                    None => by_delta.push((delta, vec![(r, m, e)])),
                }
            }
            for (k, (delta, pts)) in by_delta.iter().enumerate() {
                let c = COLORS[k % COLORS.len()];
                series.push(Series::data(
                    format!("δ = {delta}"),
                    pts.iter().map(|p| (p.0, p.1)).collect(),
                    pts.iter()
                        .map(|p| if p.2.is_finite() { p.2 } else { 0.0 })
                        .collect(),
                    c,
                ));
                let closure = gamma(1.0 + delta).powf(2.0 / (3.0 - 2.0 * delta));
                if (closure - 1.0).abs() > 1e-9 {
                    series.push(Series::dashed(
                        format!("δ = {delta}: Maxwellian closure"),
                        vec![(0.3, closure), (1.0, closure)],
                        c,
                    ));
                }
            }
            series.push(Series::line(
                "mean field (Eq. 4)",
                vec![(0.3, 1.0), (1.0, 1.0)],
                COLORS[6],
            ));
            chart = Chart {
                title: "T_eq / T_mf against r (N = 1089)",
                x_label: "restitution r",
                y_label: "T_eq / T_mf",
                log_y: false,
                legend_left: false,
            };
            json = json!({"figure": name, "points": points_json,
                "maxwellian_closure": "T_mf with the heating times Γ(1+δ): ratio Γ(1+δ)^(2/(3-2δ))"});
        }
        "fig3" | "alpha-r02" => {
            csv.push_str("label,n,r,delta,runs,alpha,alpha_err,alpha_weighted,alpha_weighted_err,f0,b,kurtosis,bins_fitted\n");
            let mut pts_json = Vec::new();
            let mut by_n: Groups<usize> = Vec::new();
            let mut weighted_by_n: Vec<(usize, Vec<(f64, f64)>)> = Vec::new();
            for (k, p) in plan.points.iter().enumerate() {
                let recs = of(p);
                let Some(a) = alpha(&recs, 1000 + k as u64) else {
                    continue;
                };
                let prm = &p.params;
                let _ = writeln!(
                    csv,
                    "{},{},{},{},{},{},{},{},{},{},{},{},{}",
                    p.label,
                    prm.n,
                    prm.r,
                    prm.delta,
                    recs.len(),
                    a.unweighted.0,
                    a.unweighted.1,
                    a.weighted.0,
                    a.weighted.1,
                    a.fit.f0,
                    a.fit.b,
                    a.kurtosis,
                    a.fit.bins
                );
                pts_json.push(json!({
                    "label": p.label, "n": prm.n, "r": prm.r, "delta": prm.delta, "runs": recs.len(),
                    "alpha_unweighted": paper_style(a.unweighted.0, a.unweighted.1),
                    "alpha_count_weighted": paper_style(a.weighted.0, a.weighted.1),
                    "fit": a.fit, "kurtosis": a.kurtosis,
                    "prediction_large_velocity": (3.0 - 2.0 * prm.delta) / 2.0,
                }));
                let x = if name == "fig3" { prm.r } else { prm.delta };
                match by_n.iter_mut().find(|(n, _)| *n == prm.n) {
                    Some((_, v)) => v.push((x, a.unweighted.0, a.unweighted.1)),
                    None => by_n.push((prm.n, vec![(x, a.unweighted.0, a.unweighted.1)])),
                }
                match weighted_by_n.iter_mut().find(|(n, _)| *n == prm.n) {
                    Some((_, v)) => v.push((x, a.weighted.0)),
                    None => weighted_by_n.push((prm.n, vec![(x, a.weighted.0)])),
                }
            }
            for (k, (n, pts)) in by_n.iter().enumerate() {
                let weighted = &weighted_by_n[k].1;
                series.push(Series {
                    name: format!("N = {n} (count-weighted fit)"),
                    points: weighted.clone(),
                    errors: None,
                    line: false,
                    dashed: false,
                    color: COLORS[k + 3],
                });
                series.push(Series::data(
                    format!("N = {n} (unweighted fit)"),
                    pts.iter().map(|p| (p.0, p.1)).collect(),
                    pts.iter()
                        .map(|p| if p.2.is_finite() { p.2 } else { 0.0 })
                        .collect(),
                    COLORS[k],
                ));
            }
            // the paper's values (PHYSICS-NOTES.md)
            let paper: Vec<(f64, f64, f64)> = if name == "alpha-r02" {
                vec![(-0.5, 2.10, 0.09), (-0.25, 1.90, 0.09), (0.5, 1.10, 0.07)]
            } else {
                vec![(0.9, 1.05, 0.09), (0.95, 1.02, 0.06)]
            };
            series.push(Series::data(
                if name == "alpha-r02" {
                    "paper"
                } else {
                    "paper (N = 1089 at 0.9, 11025 at 0.95)"
                },
                paper.iter().map(|p| (p.0, p.1)).collect(),
                paper.iter().map(|p| p.2).collect(),
                COLORS[6],
            ));
            if name == "alpha-r02" {
                series.push(Series::dashed(
                    "large-velocity theory (3 - 2δ)/2",
                    vec![(-0.5, 2.0), (0.5, 1.0)],
                    COLORS[6],
                ));
                chart = Chart {
                    title: "α at r = 0.2, N = 1089",
                    x_label: "δ",
                    y_label: "α",
                    log_y: false,
                    legend_left: false,
                };
            } else {
                series.push(Series::dashed(
                    "Gaussian α = 2",
                    vec![(0.3, 2.0), (1.0, 2.0)],
                    COLORS[6],
                ));
                chart = Chart {
                    title: "α of f(v_x) against r (δ = 1)",
                    legend_left: true,
                    x_label: "restitution r",
                    y_label: "α",
                    log_y: false,
                };
            }
            json = json!({"figure": name, "points": pts_json,
                "fit": {"model": "f0 exp(-B |v_x - <v_x>|^alpha), v_x in units of its rms per run",
                        "range": format!("bins with at least {MIN_COUNT} counts within ±{RANGE}"),
                        "binning": format!("{BINS} bins of width {}", 2.0 * RANGE / BINS as f64),
                        "error": format!("bootstrap over runs, {BOOTSTRAP} resamples"),
                        "plotted": "unweighted least squares of ln f"}});
        }
        "fig3-inset" => {
            let p = &plan.points[0];
            let recs = of(p);
            let pooled = pool(&recs);
            let dens = pooled.density();
            let a = alpha(&recs, 7).ok_or("fig3-inset: too few data to fit")?;
            csv.push_str("v_over_rms,count,density,fit_unweighted,gaussian\n");
            let gauss = |v: f64| (-0.5 * v * v).exp() / (2.0 * std::f64::consts::PI).sqrt();
            let mut data = Vec::new();
            for ((&v, &c), &d) in pooled.centers.iter().zip(&pooled.counts).zip(&dens) {
                let _ = writeln!(csv, "{v},{c},{d},{},{}", a.fit.at(v), gauss(v));
                if c >= 1.0 {
                    data.push((v, d));
                }
            }
            let grid: Vec<f64> = (0..=320).map(|k| -8.0 + 0.05 * k as f64).collect();
            series.push(Series {
                line: false,
                errors: None,
                dashed: false,
                name: "f(v_x), pooled runs".into(),
                points: data,
                color: COLORS[0],
            });
            series.push(Series::line(
                format!("fit α = {}", paper_style(a.unweighted.0, a.unweighted.1)),
                grid.iter()
                    .map(|&v| (v, a.fit.at(v)))
                    .filter(|p| p.1 > 1e-7)
                    .collect(),
                COLORS[1],
            ));
            series.push(Series::dashed(
                "Gaussian of the same width",
                grid.iter()
                    .map(|&v| (v, gauss(v)))
                    .filter(|p| p.1 > 1e-7)
                    .collect(),
                COLORS[6],
            ));
            chart = Chart {
                title: "f(v_x) at N = 1089, r = 0.9, δ = 1",
                x_label: "v_x / rms",
                y_label: "f",
                log_y: true,
                legend_left: false,
            };
            json = json!({"figure": name, "runs": recs.len(), "alpha": a, "alpha_paper_style": paper_style(a.unweighted.0, a.unweighted.1),
                "alpha_weighted_paper_style": paper_style(a.weighted.0, a.weighted.1), "paper": "1.05(9)"});
        }
        "relaxation" => {
            csv.push_str("r,t,T_over_Tmf_mean,T_over_Tmf_err,mean_field\n");
            let mut rates = Vec::new();
            for (k, p) in plan.points.iter().enumerate() {
                let recs = of(p);
                let mf = p.params.mean_field();
                let t_mf = mf
                    .steady_temperature()
                    .ok_or("relaxation: no steady state")?;
                let Some(first) = recs.first() else { continue };
                let times: Vec<f64> = first.trace.iter().map(|q| q[0]).collect();
                let mut mean = vec![0.0; times.len()];
                let mut sq = vec![0.0; times.len()];
                for r in &recs {
                    for (j, q) in r.trace.iter().enumerate().take(times.len()) {
                        mean[j] += q[1] / t_mf / recs.len() as f64;
                        sq[j] += (q[1] / t_mf).powi(2) / recs.len() as f64;
                    }
                }
                let ode = mf.solve(p.params.t0.unwrap_or(t_mf), &times);
                let mut pts = Vec::new();
                for j in 0..times.len() {
                    let err =
                        ((sq[j] - mean[j] * mean[j]).max(0.0) / recs.len().max(2) as f64).sqrt();
                    let _ = writeln!(
                        csv,
                        "{},{},{},{},{}",
                        p.params.r,
                        times[j],
                        mean[j],
                        err,
                        ode[j] / t_mf
                    );
                    pts.push((times[j], mean[j]));
                }
                // rate of y = T^{-1/2}: y_eq - y ∝ exp(-λ t), least squares over t < 5 s
                let y: Vec<f64> = mean.iter().map(|m| m.powf(-0.5)).collect();
                let late: Vec<f64> = times
                    .iter()
                    .zip(&y)
                    .filter(|(t, _)| **t >= 6.0)
                    .map(|(_, y)| *y)
                    .collect();
                let y_eq = late.iter().sum::<f64>() / late.len().max(1) as f64;
                let cost = |lam: f64| -> f64 {
                    times
                        .iter()
                        .zip(&y)
                        .filter(|(t, _)| **t < 5.0)
                        .map(|(t, yv)| (yv - (y_eq - (y_eq - y[0]) * (-lam * t).exp())).powi(2))
                        .sum()
                };
                let (mut lo, mut hi) = (0.01, 10.0);
                for _ in 0..200 {
                    let m1 = lo + (hi - lo) / 3.0;
                    let m2 = hi - (hi - lo) / 3.0;
                    if cost(m1) < cost(m2) {
                        hi = m2
                    } else {
                        lo = m1
                    }
                }
                rates.push(json!({"r": p.params.r, "runs": recs.len(), "fitted_rate": 0.5 * (lo + hi),
                    "mean_field_rate": mf.relaxation_rate(), "t_eq_over_t_mf_late": late.iter().map(|v| v.powi(-2)).sum::<f64>() / late.len().max(1) as f64}));
                let c = COLORS[k % COLORS.len()];
                series.push(Series::line(
                    format!("r = {}, mean of {} runs", p.params.r, recs.len()),
                    pts,
                    c,
                ));
                series.push(Series::dashed(
                    format!("Eq. 3, r = {}", p.params.r),
                    times
                        .iter()
                        .zip(&ode)
                        .map(|(&t, &o)| (t, o / t_mf))
                        .collect(),
                    c,
                ));
            }
            chart = Chart {
                title: "Relaxation of T(t) from 4 T_mf at δ = 1",
                x_label: "t (s)",
                y_label: "T / T_mf",
                log_y: true,
                legend_left: false,
            };
            json = json!({"figure": name, "rates": rates, "mean_field": "rate (3/2 - δ) G_r A sqrt(T_mf) = H_dr/2 at δ = 1, for every r"});
        }
        "nu-scaling" => {
            csv.push_str("delta,nu,runs,t_eq,t_eq_err,t_mf\n");
            let mut by_delta: GroupsWithTheory = Vec::new();
            for p in &plan.points {
                let (delta, nu) = (value(&p.label, "delta"), value(&p.label, "nu"));
                let t: Vec<f64> = of(p).iter().filter_map(|x| x.t_eq).collect();
                let (m, e) = mean_err(&t);
                let t_mf = p
                    .params
                    .mean_field()
                    .steady_temperature()
                    .unwrap_or(f64::NAN);
                let _ = writeln!(csv, "{delta},{nu},{},{m},{e},{t_mf}", t.len());
                match by_delta.iter_mut().find(|(d, _)| *d == delta) {
                    Some((_, v)) => v.push((nu, m, e, t_mf)),
                    None => by_delta.push((delta, vec![(nu, m, e, t_mf)])),
                }
            }
            for (k, (delta, pts)) in by_delta.iter().enumerate() {
                let c = COLORS[k];
                series.push(Series::data(
                    format!("δ = {delta}: T_eq"),
                    pts.iter().map(|p| (p.0, p.1)).collect(),
                    pts.iter()
                        .map(|p| if p.2.is_finite() { p.2 } else { 0.0 })
                        .collect(),
                    c,
                ));
                series.push(Series::dashed(
                    format!("δ = {delta}: T_mf ∝ [ν g(ν)]^(-2/(3-2δ))"),
                    pts.iter().map(|p| (p.0, p.3)).collect(),
                    c,
                ));
            }
            chart = Chart {
                title: "T_eq against area fraction (r = 0.9, N = 1089)",
                x_label: "ν",
                y_label: "T_eq",
                log_y: true,
                legend_left: false,
            };
            json = json!({"figure": name, "csv": format!("{name}.csv")});
        }
        other => return Err(format!("unknown figure {other}")),
    }
    write_text(&dir.join(format!("{name}.csv")), &csv)?;
    let mut json = json;
    json["runs_total"] = plan
        .points
        .iter()
        .map(|p| of(p).len())
        .sum::<usize>()
        .into();
    json["parameters"] = plan
        .points
        .iter()
        .map(|p| json!({"label": p.label, "params": p.params}))
        .collect::<Vec<_>>()
        .into();
    write_text(
        &dir.join(format!("{name}.json")),
        &serde_json::to_string_pretty(&json).expect("json"),
    )?;
    draw(&dir.join(format!("{name}.png")), &chart, &series)?;
    Ok(json)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gamma_and_paper_style() {
        assert!((gamma(0.5) - std::f64::consts::PI.sqrt()).abs() < 1e-13);
        assert!((gamma(1.0) - 1.0).abs() < 1e-14);
        assert!((gamma(2.0) - 1.0).abs() < 1e-14);
        assert!((gamma(1.5) - 0.5 * std::f64::consts::PI.sqrt()).abs() < 1e-14);
        assert_eq!(paper_style(1.0512, 0.09), "1.05(9)");
        assert_eq!(paper_style(2.1, 0.09), "2.10(9)");
        assert_eq!(paper_style(1.02, 0.06), "1.02(6)");
        assert_eq!(paper_style(1.0512, 0.096), "1.1(1)");
    }
}
