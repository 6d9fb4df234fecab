//! No stable state for δ ≥ 3/2 (the paper, after Eq. 4), simulated: the
//! gas of Fig. 3 (N = 1089, ν = 0.34, r = 0.9) driven at δ = 3/2 and δ = 2
//! from chosen starting temperatures, each run followed until it passes the
//! runaway limit (10⁴ T(0)) or 2 s, beside Eq. (3) with the paper's closure
//! and with a Maxwellian's heating (`Γ(1 + δ) H_dr T^δ`).
//!
//! At δ = 3/2 Eq. (3) is `d(T^{-1/2})/dt = (G_r A − c H_dr)/2` (`c` = 1 for
//! the closure, Γ(5/2) = 1.33 for a Maxwellian): `T^{-1/2}` moves on a
//! straight line, down to zero in a finite time where `c H_dr > G_r A`,
//! up for ever where less. The fitted slope, as `y = −2 (dT^{-1/2}/dt) /
//! (G_r A) = c H_dr/(G_r A) − 1`, measures the heating the gas really gets
//! relative to its loss; its zero is the driving where the runaway starts.
//! At δ = 2 the fixed point `T* = (G_r A / H_dr)²` repels: from above it
//! the gas heats without bound in a finite time, from below it cools; a
//! Maxwellian's heating moves `T*` down by `c² = 4`.

use std::fmt::Write as _;

use serde_json::json;

use super::distribution::mean_err;
use super::ensemble::RunRecord;
use super::output::number;
use super::plan::{Budget, Point, base, point};
use super::plot::{COLORS, Panel, Series};
use super::{Figure, Reduced};
use crate::physics::Params;
use crate::physics::settings::RUNAWAY_FACTOR;
use crate::physics::theory::MeanField;
use crate::physics::theory::maxwellian_heating_factor;

/// δ = 3/2: the driving rates, in units of `G_r A` (the closure's
/// threshold is 1, a Maxwellian's 1/Γ(5/2) = 0.75).
pub const MARGINAL_DRIVING: [f64; 5] = [0.3, 0.45, 0.6, 0.8, 1.1];
/// The factors are drawn as means over blocks of this many samples.
const FACTOR_BLOCK: usize = 20;
/// δ = 2: the starting temperatures, in units of `T*` (a Maxwellian's
/// `T*` is 1/4).
pub const STARTS: [f64; 3] = [2.0, 0.5, 0.125];
/// T(0) at δ = 3/2 and T* at δ = 2 (paper's units): about 150 collisions
/// per disk and second, the heating 1.4% of T per kick.
pub const TEMPERATURE_SCALE: f64 = 0.01;
/// Kicks per second: many per collision time, so that Eq. (3)'s
/// continuous heating is what the gas gets.
pub const F_DR: f64 = 1000.0;
/// How long a run that does not run away lasts, s.
pub const T_END: f64 = 2.0;
/// Sample interval, s.
pub const SAMPLE: f64 = 1e-3;

/// The runaway figure.
pub struct Runaway;

/// The gas: Fig. 3's, kicked 1000 times a second.
fn gas() -> Params {
    Params {
        r: 0.9,
        f_dr: F_DR,
        t_end: T_END,
        sample: Some(SAMPLE),
        ..base(1089)
    }
}

/// `G_r A` of the gas, s⁻¹.
fn loss_rate(p: &Params) -> f64 {
    let mf = p.mean_field();
    mf.g_r * mf.a
}

impl Figure for Runaway {
    fn name(&self) -> &'static str {
        "runaway"
    }

    fn points(&self, b: Budget) -> Vec<Point> {
        let g = gas();
        let ga = loss_rate(&g);
        let marginal = MARGINAL_DRIVING.iter().map(|&k| {
            let p = Params {
                delta: 1.5,
                h_dr: k * ga,
                t0: Some(TEMPERATURE_SCALE),
                ..g.clone()
            };
            point(format!("delta=1.5 H_dr={k} G_r A"), p, b)
        });
        let beyond = STARTS.iter().map(|&k| {
            let p = Params {
                delta: 2.0,
                h_dr: ga / TEMPERATURE_SCALE.sqrt(),
                t0: Some(k * TEMPERATURE_SCALE),
                ..g.clone()
            };
            point(format!("delta=2 T0={k} T*"), p, b)
        });
        marginal.chain(beyond).collect()
    }

    fn reduce(&self, runs: &[(&Point, Vec<&RunRecord>)]) -> Result<Reduced, String> {
        let mut csv = String::from(
            "delta,h_dr_over_GrA,t0_over_tstar,t0,runs,ran_away,runaway_time_mean_s,\
             runaway_time_err_s,eq3_runaway_time_s,eq3_maxwellian_runaway_time_s,\
             heating_factor_late,loss_factor_late,late_from_s,late_to_s\n",
        );
        let mut rows = Vec::new();
        let (mut marginal, mut beyond) = (Vec::new(), Vec::new());
        let (mut heating, mut losses) = (Vec::new(), Vec::new());
        for (k, (p, recs)) in runs.iter().enumerate() {
            let q = &p.params;
            let mf = q.mean_field();
            let c = maxwellian_heating_factor(q.delta);
            let maxwell = mf.with_heating_factor(c);
            let ga = mf.g_r * mf.a;
            let t0 = q.t0.ok_or("runaway: every point sets T(0)")?;
            let limit = RUNAWAY_FACTOR * t0;
            let to_limit =
                |m: &MeanField| Some(m.blow_up_time(t0)? - m.blow_up_time(limit).unwrap_or(0.0));
            let (eq3_time, maxwell_time) = (to_limit(&mf), to_limit(&maxwell));
            let times: Vec<f64> = recs.iter().filter_map(|r| r.runaway_at_s).collect();
            let ran_away = times.len();

            let (time_mean, time_err) = if ran_away == recs.len() && ran_away > 0 {
                mean_err(&times)
            } else {
                (f64::NAN, f64::NAN)
            };
            let t_star = mf.unstable_temperature();
            let h_over = q.h_dr / ga;
            let color = COLORS[k % MARGINAL_DRIVING.len()];
            let factor = mean_over_runs(
                recs,
                |r, j| Some(r.heating_factor[j]),
                |r| r.heating_factor.len(),
            );
            let loss = mean_over_runs(recs, |r, j| r.loss_factor[j], |r| r.loss_factor.len());
            let (heating_late, late_from, late_to) = late(&factor);
            let (loss_late, _, _) = late(&loss);
            let named = format!("{ran_away} of {} past 10⁴ T(0) by 2 s", recs.len());
            if q.delta == 1.5 {
                let f = |t: f64| (t / t0).powf(-0.5);
                marginal.push(Series::line(
                    format!("H_dr = {h_over} G_r A ({named})"),
                    mean_trace(recs, f, false),
                    color,
                ));
                marginal.push(Series::dashed("", curve(&mf, t0, limit, f), color));
                marginal.push(Series::dotted("", curve(&maxwell, t0, limit, f), color));
                heating.push(Series::line(
                    format!("H_dr = {h_over} G_r A"),
                    block_means(&factor),
                    color,
                ));
                losses.push(Series::line(
                    format!("H_dr = {h_over} G_r A"),
                    block_means(&loss),
                    color,
                ));
            } else {
                let ts = t_star.ok_or("runaway: δ = 2 has a T*")?;
                let f = |t: f64| t / ts;
                beyond.push(Series::line(
                    format!("T(0) = {} T* ({named})", round3(t0 / ts)),
                    mean_trace(recs, |t| (t / ts).ln(), true),
                    color,
                ));
                beyond.push(Series::dashed("", curve(&mf, t0, limit, f), color));
                beyond.push(Series::dotted("", curve(&maxwell, t0, limit, f), color));
            }
            let t0_over_tstar = t_star.map_or(f64::NAN, |ts| t0 / ts);
            let opt = |v: Option<f64>| v.unwrap_or(f64::NAN);
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                q.delta,
                h_over,
                t0_over_tstar,
                t0,
                recs.len(),
                ran_away,
                time_mean,
                time_err,
                opt(eq3_time),
                opt(maxwell_time),
                heating_late,
                loss_late,
                late_from,
                late_to
            );
            rows.push(json!({
                "delta": q.delta, "h_dr": q.h_dr, "h_dr_over_g_r_a": h_over, "t0": t0,
                "t_star": t_star, "t0_over_t_star": t_star.map(|ts| t0 / ts),
                "runs": recs.len(), "ran_away": ran_away,
                "runaway_times_s": times, "runaway_time_mean_s": number(time_mean),
                "runaway_time_err_s": number(time_err),
                "eq3_runaway_time_s": eq3_time, "eq3_maxwellian_runaway_time_s": maxwell_time,
                "heating_factor_maxwellian": c,
                "heating_factor_at_0": factor.first().map(|p| p.1),
                "heating_factor_late": number(heating_late),
                "loss_factor_late": number(loss_late),
                "late_window_s": [number(late_from), number(late_to)],
                "final_t_over_t0": recs.iter().filter(|r| r.runaway_at_s.is_none())
                    .filter_map(|r| r.trace.last().map(|q| q[1] / t0)).collect::<Vec<_>>(),
            }));
        }
        let style = || {
            vec![
                Series::dashed("Eq. 3, the paper's closure", Vec::new(), COLORS[6]),
                Series::dotted(
                    "Eq. 3, a Maxwellian's heating Γ(1+δ)",
                    Vec::new(),
                    COLORS[6],
                ),
            ]
        };
        marginal.extend(style());
        beyond.extend(style());
        let c = maxwellian_heating_factor(1.5);
        heating.push(Series::dashed(
            "the paper's closure: 1",
            vec![(0.0, 1.0), (T_END, 1.0)],
            COLORS[6],
        ));
        heating.push(Series::dotted(
            "a Maxwellian: Γ(5/2) = 1.33",
            vec![(0.0, c), (T_END, c)],
            COLORS[6],
        ));
        losses.push(Series::dashed(
            "Eq. 3 (a Maxwellian, Enskog's g): 1",
            vec![(0.0, 1.0), (T_END, 1.0)],
            COLORS[6],
        ));
        let panel = |title, x_label, y_label, log_y, series| {
            Panel::new(title, (x_label, y_label), (false, log_y), series)
        };
        Ok(Reduced {
            csv,
            json: json!({
                "figure": self.name(),
                "gas": "N = 1089, ν = 0.34, r = 0.9, f_dr = 1000 /s, T(0) from an elastic equilibration",
                "runaway_limit": "10^4 T(0): a run ends there (ran away) or at 2 s",
                "heating_factor": "<|v|^(2δ)> / <|v|^2>^δ at each sample: the factor on Eq. 3's heating H_dr T^δ (closure 1, Maxwellian Γ(1+δ))",
                "loss_factor": "energy dissipated by collisions per second, in units of T, over G_r A T^(3/2) (Eq. 3's loss, exact for a Maxwellian with Enskog's g(ν))",
                "late": "mean over the last quarter of the samples every run of the point has",
                "points": rows,
            }),
            panels: vec![
                panel(
                    "(a) δ = 3/2 from T(0) = 0.01: T^(-1/2), mean of the runs",
                    "t (s)",
                    "(T / T(0))^(-1/2)",
                    false,
                    marginal,
                ),
                panel(
                    "(b) δ = 2, H_dr = 10 G_r A: T, geometric mean of the runs",
                    "t (s)",
                    "T / T*",
                    true,
                    beyond,
                ),
                panel(
                    "(c) δ = 3/2: heating factor <|v|^3> / <|v|²>^(3/2), 20 ms means",
                    "t (s)",
                    "heating factor",
                    false,
                    heating,
                ),
                panel(
                    "(d) δ = 3/2: loss factor, dissipation / (G_r A T^(3/2)), 20 ms means",
                    "t (s)",
                    "loss factor",
                    false,
                    losses,
                ),
            ],
        })
    }
}

/// Means of `v` over successive blocks of [`FACTOR_BLOCK`] points, at
/// each block's mean time.
fn block_means(v: &[(f64, f64)]) -> Vec<(f64, f64)> {
    v.chunks(FACTOR_BLOCK)
        .map(|c| {
            let n = c.len() as f64;
            (
                c.iter().map(|p| p.0).sum::<f64>() / n,
                c.iter().map(|p| p.1).sum::<f64>() / n,
            )
        })
        .collect()
}

/// The mean of the last quarter of `v`'s values, and the times it spans.
fn late(v: &[(f64, f64)]) -> (f64, f64, f64) {
    let tail = &v[v.len() * 3 / 4..];
    let (m, _) = mean_err(&tail.iter().map(|p| p.1).collect::<Vec<_>>());
    (
        m,
        tail.first().map_or(f64::NAN, |p| p.0),
        tail.last().map_or(f64::NAN, |p| p.0),
    )
}

/// `x` to three decimals (for labels: 2, not 1.9999999999999996).
fn round3(x: f64) -> f64 {
    format!("{x:.3}").parse().unwrap_or(x)
}

/// The mean over `recs` of `f(T)` at each sample while every run still
/// has it (the runs share their sample times; the point where one ran
/// away is not a sample), exponentiated where `geometric` (`f` = ln).
fn mean_trace(recs: &[&RunRecord], f: impl Fn(f64) -> f64, geometric: bool) -> Vec<(f64, f64)> {
    let samples = |r: &RunRecord| {
        let n = r.trace.len();
        if r.runaway_at_s.is_some() { n - 1 } else { n }
    };
    let common = recs.iter().map(|r| samples(r)).min().unwrap_or(0);
    (0..common)
        .map(|j| {
            let m = recs.iter().map(|r| f(r.trace[j][1])).sum::<f64>() / recs.len() as f64;
            (recs[0].trace[j][0], if geometric { m.exp() } else { m })
        })
        .collect()
}

/// The mean over `recs` of `value(run, j)` at each sample `j` while every
/// run still has it (`len(run)` samples), leaving out the missing values.
fn mean_over_runs(
    recs: &[&RunRecord],
    value: impl Fn(&RunRecord, usize) -> Option<f64>,
    len: impl Fn(&RunRecord) -> usize,
) -> Vec<(f64, f64)> {
    let common = recs.iter().map(|r| len(r)).min().unwrap_or(0);
    (0..common)
        .filter_map(|j| {
            let v: Vec<f64> = recs.iter().filter_map(|r| value(r, j)).collect();
            (!v.is_empty()).then(|| (recs[0].trace[j][0], v.iter().sum::<f64>() / v.len() as f64))
        })
        .collect()
}

/// Eq. (3) of `mf` from `t0` at every sample until `T_END` or until it
/// passes `limit`, as `f(T)`.
fn curve(mf: &MeanField, t0: f64, limit: f64, f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    let n = (T_END / SAMPLE).round() as usize;
    let times: Vec<f64> = (0..=n).map(|j| j as f64 * SAMPLE).collect();
    mf.solve(t0, &times)
        .into_iter()
        .zip(times)
        .take_while(|(t, _)| t.is_finite() && *t <= limit)
        .map(|(t, time)| (time, f(t)))
        .collect()
}
