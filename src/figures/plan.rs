//! What each figure needs: its points (parameter sets) and how many
//! independent runs each gets, for the default budget and for `--full`.
//! A run is addressed by its point's key and its replica number, so the
//! same runs serve several figures (the Fig. 3 inset reuses Fig. 3's runs)
//! and any ensemble can be split into shards.

use crate::physics::{Params, Preset};

/// Ensemble sizes, and how far a steady-state run may extend itself.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Budget {
    /// Runs per point at N = 1089.
    pub small: usize,
    /// Runs per point at N = 11025.
    pub large: usize,
    /// Tiny systems and short runs, to test the pipeline (numbers meaningless).
    pub smoke: bool,
    /// The cap of a steady-state run that extends until its test passes
    /// ([`steady_run`]), in multiples of its planned `t_end`, at N < 10⁴.
    pub cap_factor: f64,
    /// The same at N ≥ 10⁴.
    pub cap_factor_large: f64,
    /// The least cap of any steady-state run at N < 10⁴, s: a small gas is
    /// cheap (0.02-0.2 s of wall time per simulated second at N = 1089),
    /// and a run planned at 2 s may need a minute to show it is steady.
    pub least_cap_s: f64,
    /// The cap of the δ = 1 runs at N ≥ 10⁴, which condense over hundreds
    /// of seconds, s (at least their planned length); `None`: condensing
    /// gases are not followed to their steady state (the default budget,
    /// where no such run became steady within 150 s and the 14 runs to
    /// 150 s were 28 of its CPU minutes): those runs are not extended, and
    /// are drawn and listed as not steady where they fail their test, and
    /// the coarsened states of `cluster-shape` (350 s, up to a quarter of
    /// an hour of CPU per run) are not run.
    pub condensing_cap_s: Option<f64>,
}

impl Budget {
    /// The default: 8 runs per point at N = 1089 (each extending itself up
    /// to 10 times its planned length, and at least to 100 s), 2 at
    /// N = 11025 (up to 3 times; the condensing δ = 1 runs not extended).
    pub const DEFAULT: Budget = Budget {
        small: 8,
        large: 2,
        smoke: false,
        cap_factor: 10.0,
        cap_factor_large: 3.0,
        least_cap_s: 100.0,
        condensing_cap_s: None,
    };
    /// The paper's statistics: ~10³ runs per r at N = 1089, 2 × 10² at N = 11025.
    pub const FULL: Budget = Budget {
        small: 1000,
        large: 200,
        smoke: false,
        cap_factor: 10.0,
        cap_factor_large: 10.0,
        least_cap_s: 100.0,
        condensing_cap_s: Some(500.0),
    };

    /// `--runs K`: K runs per point everywhere, each steady-state run
    /// extending itself up to 10 times its planned length, the condensing
    /// δ = 1 runs at N = 11025 to at least 500 s.
    pub fn uniform(k: usize) -> Budget {
        Budget {
            small: k,
            large: k,
            ..Budget::FULL
        }
    }

    /// One run per point of 400 disks for a few seconds: exercises every
    /// step of the pipeline in seconds.
    pub const SMOKE: Budget = Budget {
        small: 1,
        large: 1,
        smoke: true,
        cap_factor: 2.0,
        cap_factor_large: 2.0,
        least_cap_s: 0.0,
        condensing_cap_s: None,
    };
}

/// One parameter set of a figure.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// What the point is, readable (for tables and charts; the figures
    /// read the values from `params`).
    pub label: String,
    /// The run's parameters (seed set per replica).
    pub params: Params,
    /// Independent runs.
    pub runs: usize,
}

impl Point {
    /// A stable key naming the parameter set (folder of its runs): every
    /// parameter but the seed, those at their defaults left out (a
    /// transient equal to the default rule's included), so that two points
    /// share runs only when their runs are the same.
    pub fn key(&self) -> String {
        let p = &self.params;
        let mut key = format!(
            "n{}-nu{}-r{}-d{}-h{}-f{}-tc{}-t0{}-te{}",
            p.n,
            p.nu,
            p.r,
            p.delta,
            p.h_dr,
            p.f_dr,
            p.t_c,
            p.t0.map_or("mf".to_string(), |t| format!("{t:e}")),
            p.t_end
        );
        let defaults = Params::default();
        let by_rule = Params {
            transient: None,
            ..p.clone()
        }
        .transient_time();
        let extras = [
            ("a", (p.a != defaults.a).then_some(p.a)),
            ("m", (p.m != defaults.m).then_some(p.m)),
            ("vr", (p.v_r != defaults.v_r).then_some(p.v_r)),
            ("vf", (p.v_floor != defaults.v_floor).then_some(p.v_floor)),
            ("teq", p.t_equil),
            ("dt", p.sample),
            ("tmax", p.t_max),
            (
                "tr",
                p.transient
                    .filter(|&t| (t - by_rule).abs() > 1e-12 * t.abs().max(1.0)),
            ),
        ];
        for (name, value) in extras {
            if let Some(v) = value {
                key.push_str(&format!("-{name}{v}"));
            }
        }
        // The method when it is not the events of every stored run so far
        // (a large fluid's default, or asked for).
        let method = p.equilibration_method();
        if p.equilibration.is_some() || method != crate::physics::params::Equilibration::Events {
            key.push_str(&format!("-eq{method}"));
        }
        key
    }
}

/// A figure and its points.
#[derive(Clone, Debug, PartialEq)]
pub struct FigurePlan {
    /// Name (file stem of its outputs).
    pub name: &'static str,
    /// Its points.
    pub points: Vec<Point>,
}

/// A steady-state measurement: planned as 5 mean-field relaxation times
/// of transient and 20 of averaging (within 2 and 200 s), and extended
/// until its window passes its stationarity test (settled, no drift, at
/// least 50 integrated autocorrelation times: [`Params::t_max`]), at most
/// to `b.cap_factor` times that and at least to `b.least_cap_s` (N < 10⁴),
/// or `b.cap_factor_large` times that (N ≥ 10⁴); the δ = 1 gas at N ≥ 10⁴
/// to `b.condensing_cap_s`, or not at all (its cap its planned length).
pub fn steady_run(mut p: Params, b: Budget) -> Params {
    let lambda = p.mean_field().relaxation_rate().unwrap_or(1.0);
    p.t_end = (25.0 / lambda).clamp(2.0, 200.0);
    p.transient = Some(5.0 / lambda);
    let large = p.n >= 10_000;
    let cap = if p.delta >= 1.0 && large {
        b.condensing_cap_s.unwrap_or(p.t_end)
    } else if large {
        b.cap_factor_large * p.t_end
    } else {
        (b.cap_factor * p.t_end).max(b.least_cap_s)
    };
    // a cap equal to the planned length: a steady-state run, tested and
    // listed as not steady where it fails, but not extended
    p.t_max = Some(cap.max(p.t_end));
    p
}

/// The paper's δ = 1 gas of `n` disks: the `fig3` preset (N = 1089,
/// f_dr = 133 s⁻¹), or at N = 11025 the `fig1a` preset (f_dr = 67 s⁻¹);
/// each figure sets r (and what else it varies) on top.
pub fn base(n: usize) -> Params {
    let preset = if n == 11025 { "fig1a" } else { "fig3" };
    Params {
        n,
        ..Preset::find(preset).expect("preset").params()
    }
}

/// A point of label `label` and parameters `params` with the runs `b`
/// gives its N.
pub fn point(label: String, params: Params, b: Budget) -> Point {
    Point {
        runs: if params.n >= 10_000 { b.large } else { b.small },
        label,
        params,
    }
}

/// The plan of figure `name`: its points, shrunk for a smoke budget.
pub fn figure(name: &str, b: Budget) -> Option<FigurePlan> {
    let figure = super::find(name)?;
    let mut points = figure.points(b);
    if b.smoke {
        for p in &mut points {
            let q = &mut p.params;
            q.n = 400;
            q.t_end = q.t_end.min(if name == "relaxation" { 8.0 } else { 3.0 });
            q.transient = q.transient.map(|t| t.min(0.5 * q.t_end));
            q.t_max = q.t_max.map(|_| b.cap_factor * q.t_end);
        }
    }
    Some(FigurePlan {
        name: figure.name(),
        points,
    })
}

/// One independent run: a point's parameters with the replica's seed.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    /// The point's key.
    pub key: String,
    /// Replica number, from 0.
    pub replica: usize,
    /// Parameters with the seed of this replica.
    pub params: Params,
}

/// Deterministic seed of replica `k` of point `key` (FNV-1a of both).
pub fn seed(key: &str, replica: usize) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in key.bytes().chain(replica.to_le_bytes()) {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Every run the figures need, each once, in a fixed order (the index
/// addresses a run for `--shard`).
pub fn units(figures: &[FigurePlan]) -> Vec<Unit> {
    let mut out: Vec<Unit> = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for f in figures {
        for p in &f.points {
            let key = p.key();
            for replica in 0..p.runs {
                if seen.insert((key.clone(), replica)) {
                    out.push(Unit {
                        key: key.clone(),
                        replica,
                        params: Params {
                            seed: seed(&key, replica),
                            ..p.params.clone()
                        },
                    });
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steady_runs_are_capped_as_each_budget_says() {
        let gas = |n: usize, delta: f64, r: f64| Params {
            delta,
            r,
            ..base(n)
        };
        // δ = 0, r = 0.3 relaxes fast: planned at the least 2 s
        let quick = steady_run(gas(1089, 0.0, 0.3), Budget::DEFAULT);
        assert_eq!(quick.t_end, 2.0);
        assert_eq!(quick.t_max, Some(100.0), "the least cap at N = 1089");
        let slow = steady_run(gas(1089, 1.0, 0.9), Budget::DEFAULT);
        assert_eq!(slow.t_max, Some(10.0 * slow.t_end));
        let large = steady_run(gas(11025, 0.0, 0.3), Budget::DEFAULT);
        assert_eq!(large.t_max, Some(3.0 * large.t_end));
        // the condensing gas: not extended by default, to 500 s with --runs
        let condensing = gas(11025, 1.0, 0.95);
        let quick_look = steady_run(condensing.clone(), Budget::DEFAULT);
        assert_eq!(quick_look.t_max, Some(quick_look.t_end));
        assert_eq!(
            steady_run(condensing, Budget::uniform(8)).t_max,
            Some(500.0)
        );
        assert_eq!(
            steady_run(gas(11025, 0.0, 0.3), Budget::uniform(8)).t_max,
            Some(10.0 * large.t_end)
        );
    }

    #[test]
    fn every_figure_has_a_plan_and_units_are_unique() {
        let plans: Vec<FigurePlan> = crate::figures::names()
            .iter()
            .map(|f| figure(f, Budget::uniform(2)).unwrap())
            .collect();
        let u = units(&plans);
        let keys: std::collections::HashSet<_> = u.iter().map(|u| (&u.key, u.replica)).collect();
        assert_eq!(keys.len(), u.len());
        // the inset shares Fig. 3's runs
        let inset = &plans[2].points[0];
        assert!(plans[1].points.iter().any(|p| p.key() == inset.key()));
        for unit in &u {
            unit.params.validate().unwrap();
        }
        assert_ne!(seed("a", 0), seed("a", 1));
    }

    #[test]
    fn points_that_differ_in_any_parameter_have_different_keys() {
        let base = steady_run(base(1089), Budget::DEFAULT);
        let at = |params: Params| Point {
            label: String::new(),
            params,
            runs: 1,
        };
        let key = at(base.clone()).key();
        // the transient steady_run sets is the default rule's: no suffix
        assert!(!key.contains("-tr"), "{key}");
        for other in [
            Params {
                transient: Some(0.5),
                ..base.clone()
            },
            Params {
                sample: Some(0.01),
                ..base.clone()
            },
            Params {
                v_floor: 1e-2,
                ..base.clone()
            },
        ] {
            assert_ne!(at(other).key(), key);
        }
    }
}
