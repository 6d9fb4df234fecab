//! Speed against accuracy: what each method and setting costs in wall-clock
//! time and what it gets wrong, for two scenes, against a converged
//! reference measured here too.
//!
//! Scenes (N = 1089, ν = 0.34, r = 0.9, H_dr = 1 s⁻¹, f_dr = 133 s⁻¹, the
//! paper's Fig. 3 system): homogeneous driving (δ = 0) and multiplicative
//! driving (δ = 1). Observables: the steady-state temperature `T_eq` and the
//! kurtosis `<v_x⁴>/<v_x²>²` of one velocity component (3 for a Gaussian),
//! the shape of the distribution.
//!
//! - **Reference**: the event-driven engine at the scene's own parameters
//!   with the TC model reduced to `t_c = 10⁻⁷ s` (it then touches about
//!   `2 t_c ω ≈ 10⁻⁵` of the collisions), averaged over several seeds and a
//!   long window. Its own standard error is reported.
//! - **Mean-field theory**, Eq. (4): no cost.
//! - **Event-driven** engine, one setting changed at a time from the
//!   paper's (N, f_dr, t_c, averaging time).
//! - **Soft disks** ([`run_soft`]): linear spring-dashpot, contact duration
//!   a fraction of the Enskog mean free time `1/ω(T_mf)`, several steps per
//!   contact, including one that is too coarse and must be caught.
//!
//! Costs: `cost_s_per_sim_s` is wall seconds per simulated second
//! (equilibration included); `cost_s_per_sample` is wall seconds per
//! statistically independent sample of `T_eq`, `window / n_eff` times the
//! former, with `n_eff = samples (naive error / block error)²` from block
//! averaging. Times are measured one run at a time on one core.

use serde::Serialize;

use crate::physics::params::{Params, Preset};

use super::run::{RunError, run};
use super::soft_run::{SoftRunError, SoftSettings, run_soft};

/// The two scenes of the comparison.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Scenario {
    /// Homogeneous driving, δ = 0.
    Homogeneous,
    /// Multiplicative driving, δ = 1.
    Multiplicative,
}

impl Scenario {
    /// Both scenes.
    pub const ALL: [Scenario; 2] = [Scenario::Homogeneous, Scenario::Multiplicative];

    /// Name in files.
    pub fn name(self) -> &'static str {
        match self {
            Scenario::Homogeneous => "homogeneous",
            Scenario::Multiplicative => "multiplicative",
        }
    }

    /// Readable title.
    pub fn title(self) -> &'static str {
        match self {
            Scenario::Homogeneous => "homogeneous driving (δ = 0, r = 0.9)",
            Scenario::Multiplicative => "multiplicative driving (δ = 1, r = 0.9)",
        }
    }

    /// The scene's parameters: the paper's Fig. 3 system at its δ, the
    /// `homogeneous` and `fig3` presets (the run's times are set by the
    /// budget).
    pub fn params(self) -> Params {
        let preset = match self {
            Scenario::Homogeneous => "homogeneous",
            Scenario::Multiplicative => "fig3",
        };
        Preset::find(preset).expect("preset").params()
    }
}

/// How much to run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Effort {
    /// Seeds of the reference.
    pub reference_seeds: u64,
    /// Averaging window of the reference, relaxation times.
    pub reference_window: f64,
    /// Averaging window of the event-driven settings, relaxation times.
    pub window: f64,
    /// Averaging window of the soft-disk settings, relaxation times.
    pub soft_window: f64,
    /// Disks (replaces 1089 everywhere; small systems to test the pipeline).
    pub n: Option<usize>,
}

impl Effort {
    /// About eight minutes on one core.
    pub const DEFAULT: Effort = Effort {
        reference_seeds: 4,
        reference_window: 200.0,
        window: 100.0,
        soft_window: 30.0,
        n: None,
    };
    /// Tiny and short: exercises every step in seconds; numbers are rough.
    pub const QUICK: Effort = Effort {
        reference_seeds: 2,
        reference_window: 40.0,
        window: 20.0,
        soft_window: 10.0,
        n: Some(256),
    };
}

/// Transient before the window, relaxation times.
const TRANSIENT: f64 = 5.0;
/// Samples per relaxation time.
const SAMPLES_PER_TAU: f64 = 5.0;
/// TC duration of the reference, s.
pub const REFERENCE_T_C: f64 = 1e-7;

/// One measurement, whatever the method.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Measurement {
    /// Wall-clock seconds.
    pub wall_s: f64,
    /// Simulated seconds, equilibration included.
    pub sim_s: f64,
    /// Length of the averaging window, s.
    pub window_s: f64,
    /// Steady-state temperature.
    pub t_eq: f64,
    /// Its standard error.
    pub t_eq_err: f64,
    /// Independent samples of `T_eq` in the window.
    pub independent_samples: f64,
    /// Kurtosis of `v_x`.
    pub kurtosis: f64,
    /// The transient discarded before `T_eq` (MSER over the window, the
    /// fixed transient its floor), s after switch-on.
    pub transient_s: f64,
    /// Whether the window passed its own stationarity test.
    pub stationary: bool,
}

impl Measurement {
    /// Wall seconds per simulated second.
    pub fn cost_per_sim_s(&self) -> f64 {
        self.wall_s / self.sim_s
    }

    /// Wall seconds per independent sample of `T_eq`.
    pub fn cost_per_sample(&self) -> f64 {
        self.cost_per_sim_s() * self.window_s / self.independent_samples.max(1.0)
    }
}

/// The converged reference of a scene.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Reference {
    /// Mean steady-state temperature over the seeds.
    pub t_eq: f64,
    /// Its standard error (spread of the seeds' means, or their block errors
    /// combined, whichever is larger).
    pub t_eq_err: f64,
    /// Mean kurtosis of `v_x` over the seeds.
    pub kurtosis: f64,
    /// Its standard error over the seeds.
    pub kurtosis_err: f64,
    /// Mean-field temperature, Eq. (4).
    pub t_mf: f64,
    /// Seeds.
    pub runs: u64,
    /// Seeds whose window passed its own stationarity test.
    pub stationary_runs: u64,
    /// Wall seconds spent on it.
    pub wall_s: f64,
}

/// One row of `tradeoff.csv`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// Scenario name.
    pub scene: &'static str,
    /// `mean-field`, `event-driven` or `soft-disk`.
    pub method: &'static str,
    /// The setting, readable.
    pub setting: String,
    /// Which knob the setting turns (`paper`, `N`, `f_dr`, `t_c`,
    /// `averaging`, `stiffness`), for grouping in the chart.
    pub knob: &'static str,
    /// The measurement, if the run finished.
    pub measurement: Option<Measurement>,
    /// `|T_eq / T_ref - 1|`.
    pub error_t_eq: f64,
    /// Standard error of `error_t_eq` (the run's and the reference's).
    pub error_t_eq_err: f64,
    /// `|kurtosis / kurtosis_ref - 1|`.
    pub error_shape: f64,
    /// Estimated standard error of `error_shape`: the reference's spread
    /// over seeds scaled to this run's window and N (statistical error
    /// falls as `1/sqrt(window N)`).
    pub error_shape_err: f64,
    /// `ok`, or why the run stopped.
    pub status: String,
}

/// Relaxation time `1/λ` of the scene's mean-field theory, s.
fn tau(p: &Params) -> f64 {
    1.0 / p
        .mean_field()
        .relaxation_rate()
        .expect("the scenes have a steady state")
}

/// `p` set up to average over `window` relaxation times after the transient.
fn timed(p: &Params, window: f64) -> Params {
    let tau = tau(p);
    Params {
        t_end: (TRANSIENT + window) * tau,
        transient: Some(TRANSIENT * tau),
        sample: Some(tau / SAMPLES_PER_TAU),
        ..p.clone()
    }
}

/// The event-driven measurement of `p`.
fn event_driven(p: &Params) -> Result<Measurement, RunError> {
    let out = run(p, &mut |_| {})?;
    let r = out.report;
    let b = r.window.blocking.expect("the window holds samples");
    let e = r.steady_state.expect("the scenes have a steady state");
    Ok(Measurement {
        wall_s: r.wall_s,
        sim_s: r.params.equilibration_time() + r.t_end,
        window_s: r.window.end - e.transient_s,
        t_eq: r.t_eq.expect("steady state"),
        t_eq_err: r.t_eq_err.expect("steady state"),
        independent_samples: independent(e.samples, b.naive_error, b.std_error),
        kurtosis: r.vx.map_or(f64::NAN, |m| m.kurtosis),
        transient_s: e.transient_s,
        stationary: e.stationary,
    })
}

/// Independent samples among `samples` correlated ones: `samples (naive /
/// blocked)²`, at most `samples` (a periodic signal such as the sawtooth
/// of rare kicks can make neighbouring interval averages anti-correlated).
fn independent(samples: usize, naive: f64, blocked: f64) -> f64 {
    let n = samples as f64;
    if blocked > 0.0 {
        (n * (naive / blocked).powi(2)).min(n)
    } else {
        n
    }
}

/// The soft-disk measurement of `p`.
fn soft(p: &Params, s: SoftSettings) -> Result<Measurement, SoftRunError> {
    let r = run_soft(p, s)?;
    let b = r.blocking.expect("the window holds samples");
    let e = r.evidence.expect("the scenes have a steady state");
    let steady = r.steady_state.expect("the scenes have a steady state");
    Ok(Measurement {
        wall_s: r.wall_s,
        sim_s: r.params.equilibration_time() + r.params.t_end,
        window_s: r.params.t_end - steady.transient_s,
        t_eq: e.blocking.mean,
        t_eq_err: e.std_error,
        independent_samples: independent(e.samples, b.naive_error, b.std_error),
        kurtosis: r.vx.map_or(f64::NAN, |m| m.kurtosis),
        transient_s: steady.transient_s,
        stationary: steady.stationary,
    })
}

/// A setting to measure.
#[derive(Clone, Debug)]
enum Setting {
    EventDriven {
        knob: &'static str,
        label: String,
        params: Params,
    },
    Soft {
        label: String,
        params: Params,
        settings: SoftSettings,
    },
}

/// Everything measured for one scene.
#[derive(Clone, Debug, Serialize)]
pub struct SceneResult {
    /// The scene.
    pub scene: Scenario,
    /// Its reference.
    pub reference: Reference,
    /// One row per method and setting.
    pub rows: Vec<Row>,
}

fn format_g(v: f64) -> String {
    if v != 0.0 && !(1e-3..1e5).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// The settings of `scene` under `budget`.
fn settings(scene: Scenario, budget: Effort) -> Vec<Setting> {
    let base = Params {
        n: budget.n.unwrap_or(1089),
        ..scene.params()
    };
    let base = Params {
        seed: 1000,
        ..timed(&base, budget.window)
    };
    let mut out = vec![Setting::EventDriven {
        knob: "paper",
        label: format!(
            "paper: N={}, f_dr={}/s, t_c={} s, {} tau",
            base.n,
            base.f_dr,
            format_g(base.t_c),
            budget.window
        ),
        params: base.clone(),
    }];
    let variants: [(&'static str, Vec<(String, Params)>); 3] = [
        (
            "N",
            [base.n / 4, base.n * 4]
                .map(|n| (format!("N={n}"), Params { n, ..base.clone() }))
                .to_vec(),
        ),
        (
            "f_dr",
            [0.01, 0.1, 10.0]
                .map(|k| {
                    let f_dr = base.f_dr * k;
                    let label = format!("f_dr={}/s", format_g(f_dr));
                    (
                        label,
                        Params {
                            f_dr,
                            ..base.clone()
                        },
                    )
                })
                .to_vec(),
        ),
        (
            "t_c",
            [0.0, 1e-6, 1e-4, 1e-3]
                .map(|t_c| {
                    (
                        format!("t_c={} s", format_g(t_c)),
                        Params {
                            t_c,
                            ..base.clone()
                        },
                    )
                })
                .to_vec(),
        ),
    ];
    for (knob, list) in variants {
        for (label, params) in list {
            out.push(Setting::EventDriven {
                knob,
                label,
                params,
            });
        }
    }
    for factor in [0.1, 0.3, 3.0] {
        let window = budget.window * factor;
        out.push(Setting::EventDriven {
            knob: "averaging",
            label: format!("averaging {} tau", format_g(window)),
            params: timed(&base, window),
        });
    }
    let soft_base = timed(&base, budget.soft_window);
    let mf = soft_base.mean_field();
    let t_free = 1.0 / mf.collision_frequency(mf.steady_temperature().expect("steady state"));
    for fraction in [0.3, 0.1, 0.03] {
        for steps in [1.0, 5.0, 15.0, 50.0] {
            out.push(Setting::Soft {
                label: format!("t_contact={fraction} t_free, {steps} steps/contact"),
                params: soft_base.clone(),
                settings: SoftSettings {
                    t_contact: fraction * t_free,
                    steps_per_contact: steps,
                },
            });
        }
    }
    out
}

/// Number of runs `measure_scene` makes (for progress displays).
pub fn runs_per_scene(budget: Effort) -> usize {
    budget.reference_seeds as usize + settings(Scenario::Homogeneous, budget).len()
}

/// Measures the reference and every setting of `scene`, one run at a time;
/// `progress` hears the label of each run before it starts.
pub fn measure_scene(
    scene: Scenario,
    budget: Effort,
    progress: &mut dyn FnMut(&str),
) -> Result<SceneResult, RunError> {
    let base = Params {
        n: budget.n.unwrap_or(1089),
        t_c: REFERENCE_T_C,
        ..scene.params()
    };
    let base = timed(&base, budget.reference_window);
    let mut refs = Vec::new();
    let mut wall = 0.0;
    for seed in 1..=budget.reference_seeds {
        progress(&format!("reference, seed {seed}"));
        let m = event_driven(&Params {
            seed,
            ..base.clone()
        })?;
        wall += m.wall_s;
        refs.push(m);
    }
    let k = refs.len() as f64;
    let mean = |f: &dyn Fn(&Measurement) -> f64| refs.iter().map(f).sum::<f64>() / k;
    let spread = |f: &dyn Fn(&Measurement) -> f64, m: f64| {
        if refs.len() > 1 {
            (refs.iter().map(|r| (f(r) - m).powi(2)).sum::<f64>() / (k - 1.0) / k).sqrt()
        } else {
            0.0
        }
    };
    let t_eq = mean(&|m| m.t_eq);
    let blocked = (refs.iter().map(|m| m.t_eq_err.powi(2)).sum::<f64>()).sqrt() / k;
    let kurtosis = mean(&|m| m.kurtosis);
    let t_mf = base
        .mean_field()
        .steady_temperature()
        .expect("steady state");
    let reference = Reference {
        t_eq,
        t_eq_err: spread(&|m| m.t_eq, t_eq).max(blocked),
        kurtosis,
        kurtosis_err: spread(&|m| m.kurtosis, kurtosis),
        t_mf,
        runs: budget.reference_seeds,
        stationary_runs: refs.iter().filter(|m| m.stationary).count() as u64,
        wall_s: wall,
    };
    let rel = |x: f64, x_ref: f64| (x / x_ref - 1.0).abs();
    let ref_exposure = budget.reference_seeds as f64 * budget.reference_window * base.n as f64;
    let shape_err = |m: &Measurement, n: usize| {
        let exposure = m.window_s / tau(&base) * n as f64;
        reference.kurtosis_err / reference.kurtosis * (ref_exposure / exposure).sqrt()
    };
    let row = |method, knob, setting: String, n: usize, m: Option<Measurement>, status: String| {
        let (e_t, e_err, e_s, e_s_err) = match m {
            Some(m) => (
                rel(m.t_eq, reference.t_eq),
                (m.t_eq / reference.t_eq)
                    * ((m.t_eq_err / m.t_eq).powi(2)
                        + (reference.t_eq_err / reference.t_eq).powi(2))
                    .sqrt(),
                rel(m.kurtosis, reference.kurtosis),
                shape_err(&m, n),
            ),
            None => (f64::NAN, f64::NAN, f64::NAN, f64::NAN),
        };
        Row {
            scene: scene.name(),
            method,
            setting,
            knob,
            measurement: m,
            error_t_eq: e_t,
            error_t_eq_err: e_err,
            error_shape: e_s,
            error_shape_err: e_s_err,
            status,
        }
    };
    let mut rows = vec![Row {
        error_t_eq: rel(t_mf, t_eq),
        error_t_eq_err: reference.t_eq_err / reference.t_eq * (t_mf / t_eq),
        // The theory assumes a Maxwellian: kurtosis 3.
        error_shape: rel(3.0, kurtosis),
        error_shape_err: reference.kurtosis_err / reference.kurtosis * 3.0 / kurtosis,
        ..row(
            "mean-field",
            "theory",
            "Eq. (4), Maxwellian".into(),
            0,
            None,
            "ok".into(),
        )
    }];
    for s in settings(scene, budget) {
        match s {
            Setting::EventDriven {
                knob,
                label,
                params,
            } => {
                progress(&format!("event-driven, {label}"));
                let n = params.n;
                match event_driven(&params) {
                    Ok(m) => rows.push(row("event-driven", knob, label, n, Some(m), "ok".into())),
                    Err(RunError::Engine(e)) => {
                        rows.push(row("event-driven", knob, label, n, None, e.to_string()))
                    }
                    Err(e) => return Err(e),
                }
            }
            Setting::Soft {
                label,
                params,
                settings,
            } => {
                progress(&format!("soft disks, {label}"));
                let n = params.n;
                match soft(&params, settings) {
                    Ok(m) => rows.push(row(
                        "soft-disk",
                        "stiffness",
                        label,
                        n,
                        Some(m),
                        "ok".into(),
                    )),
                    Err(e) => {
                        rows.push(row("soft-disk", "stiffness", label, n, None, e.to_string()))
                    }
                }
            }
        }
    }
    Ok(SceneResult {
        scene,
        reference,
        rows,
    })
}

/// The points of one panel that no other point beats on both cost and
/// error (the Pareto front), sorted by cost: `(cost, error, row index)`.
pub fn pareto_front(points: &[(f64, f64, usize)]) -> Vec<(f64, f64, usize)> {
    let mut p: Vec<_> = points
        .iter()
        .copied()
        .filter(|(c, e, _)| c.is_finite() && e.is_finite() && *c > 0.0)
        .collect();
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut front: Vec<(f64, f64, usize)> = Vec::new();
    for q in p {
        if front.last().is_none_or(|f| q.1 < f.1) {
            front.push(q);
        }
    }
    front
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pareto_front_keeps_only_undominated_points() {
        let pts = [
            (1.0, 0.5, 0),
            (2.0, 0.6, 1), // dominated by 0
            (3.0, 0.1, 2),
            (0.5, 0.9, 3),
            (4.0, 0.1, 4), // ties 2 on error at higher cost
            (f64::NAN, 0.0, 5),
        ];
        let f: Vec<usize> = pareto_front(&pts).iter().map(|p| p.2).collect();
        assert_eq!(f, vec![3, 0, 2]);
    }
}
