//! The figures pipeline: the fit recovers a known stretched exponential
//! within its own error bars; an ensemble killed midway and rerun gives the
//! same data as one run straight through; every chart is written and shows
//! something.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use granular_gas::experiment::timeline::{self, TimelineRecord};
use granular_gas::figures::distribution::alpha;
use granular_gas::figures::ensemble::RunRecord;
use granular_gas::figures::plan::{Budget, Point};
use granular_gas::figures::{Figure, Reduced};
use libm::tgamma as gamma;
use rand::SeedableRng;
use rand_distr::{Distribution, Gamma, Normal};
use rand_pcg::Pcg64Mcg;

/// A record whose window histogram holds `samples` draws of
/// f ∝ exp(-B |v|^α) (m/s, 400 bins over ±lim).
fn synthetic(alpha_true: f64, b: f64, samples: usize, seed: u64, lim: f64) -> RunRecord {
    // X = B |v|^α is Gamma(1/α, 1)-distributed
    let g = Gamma::new(1.0 / alpha_true, 1.0).unwrap();
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let bins = 400;
    let mut hist = vec![0u64; bins];
    let mut sum2 = 0.0;
    for k in 0..samples {
        let x: f64 = g.sample(&mut rng);
        let v = (x / b).powf(1.0 / alpha_true) * if k % 2 == 0 { 1.0 } else { -1.0 };
        sum2 += v * v;
        let j = ((v + lim) / (2.0 * lim) * bins as f64).floor();
        if (0.0..bins as f64).contains(&j) {
            hist[j as usize] += 1;
        }
    }
    RunRecord {
        key: "synthetic".into(),
        replica: seed as usize,
        seed,
        t_eq: None,
        t_eq_err: None,
        stationary: None,
        t_end_s: None,
        transient_s: None,
        tau_int_s: None,
        capped: false,
        t_mf: None,
        var_vx: Some(sum2 / samples as f64),
        kurtosis: None,
        hist_lo: -lim,
        hist_hi: lim,
        hist,
        trace: Vec::new(),
        tc_fraction: 0.0,
        wall_s: 0.0,
        collisions: 0,
        collision_frequency: None,
        timeline: None,
        runaway_at_s: None,
        heating_factor: Vec::new(),
        loss_factor: Vec::new(),
    }
}

/// Six runs of point `p` whose histograms are drawn from α (B = 2, 40 000
/// samples over ±12 m/s, seeds from `seed`); run k passed its stationarity
/// test where `steady(k)`, else it reached its cap.
fn drawn(p: &Point, alpha_true: f64, seed: u64, steady: impl Fn(u64) -> bool) -> Vec<RunRecord> {
    (0..6)
        .map(|k| RunRecord {
            key: p.key(),
            stationary: Some(steady(k)),
            capped: !steady(k),
            ..synthetic(alpha_true, 2.0, 40_000, seed + k, 12.0)
        })
        .collect()
}

/// What `figure` makes of the records of each point (one slice per point).
fn reduce_records(figure: &dyn Figure, per_point: &[(&Point, &[RunRecord])]) -> Reduced {
    let runs: Vec<(&Point, Vec<&RunRecord>)> = per_point
        .iter()
        .map(|&(p, records)| (p, records.iter().collect()))
        .collect();
    figure.reduce(&runs).unwrap()
}

/// What `figure` makes of `records[k]` as the runs of `points[k]`.
fn reduce_each(figure: &dyn Figure, points: &[Point], records: &[Vec<RunRecord>]) -> Reduced {
    let per_point: Vec<(&Point, &[RunRecord])> = points
        .iter()
        .zip(records)
        .map(|(p, r)| (p, &r[..]))
        .collect();
    reduce_records(figure, &per_point)
}

/// A figure's CSV as rows of named cells (a quoted field may hold commas).
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn parse(csv: &str) -> Table {
        let fields = |line: &str| {
            let (mut out, mut cell, mut quoted) = (Vec::new(), String::new(), false);
            for c in line.chars() {
                match c {
                    '"' => quoted = !quoted,
                    ',' if !quoted => out.push(std::mem::take(&mut cell)),
                    c => cell.push(c),
                }
            }
            out.push(cell);
            out
        };
        let mut lines = csv.lines();
        let header = fields(lines.next().expect("a header"));
        Table {
            header,
            rows: lines.map(fields).collect(),
        }
    }

    /// Cell `name` of row `k`, as written.
    fn cell(&self, k: usize, name: &str) -> &str {
        let j = self.header.iter().position(|h| h == name);
        &self.rows[k][j.unwrap_or_else(|| panic!("no column {name}: {:?}", self.header))]
    }

    /// Cell `name` of row `k` as a number.
    fn number(&self, k: usize, name: &str) -> f64 {
        let v = self.cell(k, name);
        v.parse()
            .unwrap_or_else(|_| panic!("{name} = {v:?} is no number"))
    }
}

#[test]
fn the_fit_recovers_a_known_stretched_exponential_within_its_error_bars() {
    for (alpha_true, b) in [(1.0, 3.0), (1.5, 2.0), (2.0, 0.5)] {
        let records: Vec<RunRecord> = (0..12)
            .map(|s| synthetic(alpha_true, b, 40_000, 100 + s, 12.0))
            .collect();
        let refs: Vec<&RunRecord> = records.iter().collect();
        let fit = alpha(&refs, 5).unwrap();
        // In units of the rms: u = v / s with s² = B^(-2/α) Γ(3/α)/Γ(1/α),
        // so B_u = B s^α and f0_u = s f0 with f0 = α B^(1/α) / (2 Γ(1/α)).
        let s =
            (b.powf(-2.0 / alpha_true) * gamma(3.0 / alpha_true) / gamma(1.0 / alpha_true)).sqrt();
        let b_u = b * s.powf(alpha_true);
        let f0_u = s * alpha_true * b.powf(1.0 / alpha_true) / (2.0 * gamma(1.0 / alpha_true));
        // the declared method (count-weighted) carries the fit and its
        // parameters; the unweighted one recovers α too
        let (a, ea) = fit.alpha;
        let (ef0, eb) = fit.f0_b_err;
        assert!(
            (a - alpha_true).abs() < 3.0 * ea + 0.01,
            "α {a} ± {ea} vs {alpha_true}"
        );
        assert!(
            (fit.fit.b - b_u).abs() < 3.0 * eb + 0.01 * b_u,
            "B {} ± {eb} vs {b_u}",
            fit.fit.b
        );
        assert!(
            (fit.fit.f0 - f0_u).abs() < 3.0 * ef0 + 0.01 * f0_u,
            "f0 {} ± {ef0} vs {f0_u}",
            fit.fit.f0
        );
        assert!(ea > 0.0 && ea < 0.1, "error bar {ea}");
        let (u, eu) = fit.unweighted;
        assert!(
            (u - alpha_true).abs() < 3.0 * eu + 0.01,
            "unweighted α {u} ± {eu} vs {alpha_true}"
        );
        // the unit-free f0 B^(-1/α) of a normalised stretched exponential
        let (uf, euf) = fit.unit_free;
        let exact = 1.0 / (2.0 * gamma(1.0 + 1.0 / alpha_true));
        assert!(
            (uf - exact).abs() < 3.0 * euf + 0.01 * exact,
            "f0 B^(-1/α) {uf} ± {euf} vs {exact}"
        );
    }
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("granular-gas-fig-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn figures(dir: &Path, extra: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_granular-gas"))
        .args(["figures", "--out", dir.to_str().unwrap()])
        .args(extra)
        .output()
        .expect("the binary runs")
}

fn count_runs(dir: &Path) -> usize {
    let Ok(keys) = std::fs::read_dir(dir.join("runs")) else {
        return 0;
    };
    keys.flatten()
        .map(|k| {
            std::fs::read_dir(k.path()).map_or(0, |f| {
                f.flatten()
                    .filter(|e| e.path().extension().is_some_and(|x| x == "json"))
                    .count()
            })
        })
        .sum()
}

#[test]
fn an_ensemble_killed_midway_and_rerun_gives_the_same_data() {
    let (straight, killed) = (scratch("straight"), scratch("killed"));
    let args = ["--only", "fig3-inset", "--runs", "6"];
    let o = figures(&straight, &args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut child = Command::new(env!("CARGO_BIN_EXE_granular-gas"))
        .args(["figures", "--out", killed.to_str().unwrap()])
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(120);
    while count_runs(&killed) < 2 && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
    }
    let _ = child.kill();
    let _ = child.wait();
    let done = count_runs(&killed);
    assert!((1..6).contains(&done), "{done} runs done when killed");
    // the merge refuses while runs are missing, and says which
    let o = figures(&killed, &[&args[..], &["--merge"]].concat());
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("missing"));
    let o = figures(&killed, &args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["fig3-inset.csv", "fig3-inset.json"] {
        assert_eq!(
            std::fs::read(straight.join(f)).unwrap(),
            std::fs::read(killed.join(f)).unwrap(),
            "{f} differs"
        );
    }
}

#[test]
fn every_chart_is_written_and_is_not_blank() {
    let dir = scratch("smoke");
    let o = figures(&dir, &["--smoke"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for name in granular_gas::figures::names() {
        for ext in ["csv", "json"] {
            let text = std::fs::read_to_string(dir.join(format!("{name}.{ext}"))).unwrap();
            assert!(text.len() > 50, "{name}.{ext} is nearly empty");
        }
        let img = image::open(dir.join(format!("{name}.png")))
            .unwrap()
            .to_rgb8();
        let ink = img
            .pixels()
            .filter(|p| p.0.iter().any(|&c| c < 200))
            .count();
        let coloured = img
            .pixels()
            .filter(|p| p.0.iter().max().unwrap() - p.0.iter().min().unwrap() > 80)
            .count();
        let total = (img.width() * img.height()) as usize;
        // The smoke gases (400 disks, 3 s) form no clusters to draw: the
        // panels say so in words.
        if name == "cluster-shape" {
            assert!(ink > 1000, "{name}.png: blank");
            continue;
        }
        assert!(ink > total / 100, "{name}.png: only {ink} dark pixels");
        assert!(
            coloured > 200,
            "{name}.png: no data drawn ({coloured} coloured pixels)"
        );
    }
}

/// A record of point `p` whose timeline's label autocorrelation decays as
/// exp(-τ/tau) (and never, for tau = ∞), sampled every `dt`.
fn with_lifetime(p: &Point, replica: usize, tau: f64, dt: f64) -> RunRecord {
    let acf: Vec<Option<f64>> = (0..timeline::LAGS)
        .map(|k| Some((-(k as f64) * dt / tau).exp()))
        .collect();
    RunRecord {
        key: p.key(),
        replica,
        collision_frequency: Some(100.0),
        timeline: Some(TimelineRecord {
            dt,
            label_acf: acf.clone(),
            density_acf: acf,
            label_mean: 0.2,
            ..TimelineRecord::default()
        }),
        ..synthetic(1.0, 1.0, 10, replica as u64, 4.0)
    }
}

#[test]
fn the_cluster_lifetime_is_the_decay_time_of_the_label_correlation() {
    let figure = granular_gas::figures::find("cluster-lifetime").unwrap();
    let points = figure.points(Budget::uniform(3));
    // one point decays in 0.3 s (runs at 0.28, 0.30, 0.32 s), one never
    let decaying: Vec<RunRecord> = [0.28, 0.30, 0.32]
        .iter()
        .enumerate()
        .map(|(k, &tau)| with_lifetime(&points[0], k, tau, 0.01))
        .collect();
    // the second point (δ = 0, 2 s runs) has its correlations from 0.5 s:
    // a third of its 1.5 s window is the longest lag a lifetime is read at
    let frozen: Vec<RunRecord> = (0..3)
        .map(|k| {
            let mut r = with_lifetime(&points[1], k, f64::INFINITY, 0.01);
            r.timeline.as_mut().unwrap().steady_from = 0.5;
            r
        })
        .collect();
    let reduced = reduce_records(figure, &[(&points[0], &decaying), (&points[1], &frozen)]);
    let t = Table::parse(&reduced.csv);
    for column in ["delta", "r", "n", "lifetime_s", "lifetime_err_s"] {
        assert!(
            t.header.iter().any(|h| h == column),
            "{column} missing: {:?}",
            t.header
        );
    }
    // the mean of exp(-t/τ_k) crosses 1/e near the mean τ; linear
    // interpolation over 0.01 s steps is good to 0.002 s
    let life = t.number(0, "lifetime_s");
    assert!((life - 0.30).abs() < 0.003, "{life}");
    let err = t.number(0, "lifetime_err_s");
    let expected_err = 0.02 / 3f64.sqrt();
    assert!(
        (err - expected_err).abs() < 0.002,
        "{err} against {expected_err}"
    );
    assert_eq!(t.cell(0, "lifetime_bound"), "");
    // in collisions per disk at 100 collisions per disk per second
    let coll = t.number(0, "lifetime_collisions");
    assert!((coll - 100.0 * life).abs() < 1e-9);
    // a label that never decays gives the longest lag as a lower bound:
    // a third of the window, not the longest lag recorded
    assert!((timeline::LAGS - 1) as f64 * 0.01 > 1.9);
    assert_eq!(t.cell(1, "lifetime_bound"), "longer");
    let bound = t.number(1, "lifetime_s");
    assert!((bound - 0.5).abs() < 1e-9, "{bound}");
    assert!((t.number(1, "longest_lag_s") - 0.5).abs() < 1e-9);
    // and the elastic baseline is a point of the figure
    let elastic = points.last().unwrap();
    assert_eq!((elastic.params.r, elastic.params.h_dr), (1.0, 0.0));
}

/// Every figure, drawn from the records of a smoke ensemble (real runs of
/// small gases): no data pixel lies where its legend goes, the legend is
/// drawn there, and every panel with axes has data inside them.
#[test]
fn legend_covers_no_data_in_any_figure() {
    use granular_gas::figures::ensemble;
    use granular_gas::figures::output::reduce_figure;
    use granular_gas::figures::plan;
    use granular_gas::figures::plot::{Options, data_pixels, render};
    let dir = scratch("legends");
    let o = figures(&dir, &["--smoke"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let plans: Vec<_> = granular_gas::figures::names()
        .iter()
        .map(|n| plan::figure(n, Budget::SMOKE).unwrap())
        .collect();
    let units = plan::units(&plans);
    let mut by_key = std::collections::HashMap::<String, Vec<RunRecord>>::new();
    for r in ensemble::load_all(&dir, &units).unwrap() {
        by_key.entry(r.key.clone()).or_default().push(r);
    }
    let mut legends = 0;
    let mut plots = 0;
    for p in &plans {
        let (reduced, _) = reduce_figure(p, &by_key).unwrap();
        let bare = render(&reduced.panels, Options { legends: false }).unwrap();
        let drawn = render(&reduced.panels, Options::default()).unwrap();
        // a panel with axes draws data inside them (a panel without data
        // says so in words and has no axes)
        for (k, r) in bare.plots.iter().enumerate() {
            let Some(r) = *r else { continue };
            plots += 1;
            assert!(
                data_pixels(&bare.image, r) > 100,
                "{} panel {k}: axes with no data drawn in them",
                p.name
            );
        }
        for (k, r) in bare.legends.iter().enumerate() {
            let Some(r) = *r else { continue };
            legends += 1;
            assert_eq!(
                data_pixels(&bare.image, r),
                0,
                "{} panel {k}: data under the legend at {r:?}",
                p.name
            );
            assert!(
                data_pixels(&drawn.image, r) > 100,
                "{} panel {k}: no legend drawn at {r:?}",
                p.name
            );
        }
    }
    assert!(legends >= 15, "only {legends} legends drawn");
    assert!(plots >= 15, "only {plots} panels with axes");
}

/// The runaway figure's reducer on records with known answers: runs that
/// pass the runaway limit at known times give their mean and standard
/// error, a point where one run did not gives no time, and the late
/// heating factor is the mean of the last quarter of the samples.
#[test]
fn the_runaway_times_and_factors_are_those_of_the_records() {
    let figure = granular_gas::figures::find("runaway").unwrap();
    let points = figure.points(Budget::uniform(3));
    let record = |p: &Point, replica: usize, away: Option<f64>, factor: f64| {
        let t0 = p.params.t0.unwrap();
        let samples = 101;
        let trace: Vec<[f64; 2]> = (0..samples)
            .map(|k| [k as f64 * 1e-3, t0 * (1.0 + k as f64 * 1e-3)])
            .chain(away.map(|t| [t, 1e4 * t0]))
            .collect();
        RunRecord {
            key: p.key(),
            replica,
            runaway_at_s: away,
            heating_factor: vec![factor; samples],
            loss_factor: vec![Some(1.0); samples],
            trace,
            ..synthetic(1.0, 1.0, 10, replica as u64, 4.0)
        }
    };
    let away = [0.2, 0.3, 0.4];
    let all: Vec<RunRecord> = away
        .iter()
        .enumerate()
        .map(|(k, &t)| record(&points[0], k, Some(t), 2.0))
        .collect();
    let some: Vec<RunRecord> = (0..3)
        .map(|k| record(&points[1], k, (k > 0).then_some(0.5), 1.5))
        .collect();
    let reduced = reduce_records(figure, &[(&points[0], &all), (&points[1], &some)]);
    let t = Table::parse(&reduced.csv);
    let col = |k: usize, name: &str| t.number(k, name);
    assert_eq!(col(0, "ran_away"), 3.0);
    assert!((col(0, "runaway_time_mean_s") - 0.3).abs() < 1e-12);
    // the standard error of 0.2, 0.3, 0.4: 0.1 / √3
    assert!((col(0, "runaway_time_err_s") - 0.1 / 3f64.sqrt()).abs() < 1e-12);
    assert!((col(0, "heating_factor_late") - 2.0).abs() < 1e-12);
    assert_eq!(col(1, "ran_away"), 2.0);
    assert!(col(1, "runaway_time_mean_s").is_nan());
    assert!((col(1, "heating_factor_late") - 1.5).abs() < 1e-12);
    // Eq. 3 with the closure: H_dr = 0.3 G_r A at δ = 3/2 cools, no time
    assert!(col(0, "eq3_runaway_time_s").is_nan());
}

/// A record of point `p` whose window gave `T_eq / T_mf = ratio`, judged
/// steady or not (then capped).
fn with_ratio(p: &Point, replica: usize, ratio: f64, steady: bool) -> RunRecord {
    let t_mf = 0.0367;
    RunRecord {
        key: p.key(),
        replica,
        t_eq: Some(ratio * t_mf),
        t_mf: Some(t_mf),
        stationary: Some(steady),
        capped: !steady,
        t_end_s: Some(if steady { 20.0 } else { 200.0 }),
        transient_s: Some(1.0),
        tau_int_s: Some(0.1),
        ..synthetic(1.0, 1.0, 10, replica as u64, 4.0)
    }
}

#[test]
fn fig2_tabulates_the_mean_ratio_of_steady_points_and_no_value_for_the_others() {
    let figure = granular_gas::figures::find("fig2").unwrap();
    let points = figure.points(Budget::uniform(8));
    // every run steady: ratios 1.015 ... 1.085 (mean 1.05, standard deviation
    // 0.02449, standard error 0.008660); 3 of 8 capped: no value
    let ratios: Vec<f64> = (0..8).map(|k| 1.015 + 0.01 * k as f64).collect();
    let steady: Vec<RunRecord> = ratios
        .iter()
        .enumerate()
        .map(|(k, &x)| with_ratio(&points[0], k, x, true))
        .collect();
    let mixed: Vec<RunRecord> = (0..8)
        .map(|k| with_ratio(&points[1], k, 1.2, k >= 3))
        .collect();
    let reduced = reduce_records(figure, &[(&points[0], &steady), (&points[1], &mixed)]);
    let t = Table::parse(&reduced.csv);
    let mean = t.number(0, "t_ratio");
    let err = t.number(0, "t_ratio_err");
    assert!((mean - 1.05).abs() < 1e-12, "{mean}");
    assert!(
        (err - 0.02449489742783178 / 8f64.sqrt()).abs() < 1e-12,
        "{err}"
    );
    assert_eq!(t.cell(0, "stationary_runs"), "8");
    assert_eq!(
        t.cell(1, "t_ratio"),
        "",
        "a point with capped runs has no value"
    );
    assert_eq!(t.cell(1, "stationary_runs"), "5");
    assert_eq!(t.cell(1, "capped_runs"), "3");
    assert_eq!(t.cell(1, "t_end_max_s"), "200");
    // the mean of its windows stands apart, as no value
    assert!((t.number(1, "t_ratio_not_steady") - 1.2).abs() < 1e-12);
    assert_eq!(
        t.cell(0, "t_ratio_not_steady"),
        "",
        "a steady point's value is t_ratio"
    );
}

#[test]
fn fig3_gives_alpha_where_every_run_is_steady_and_keeps_the_others_apart() {
    let figure = granular_gas::figures::find("fig3").unwrap();
    let points = figure.points(Budget::uniform(6));
    // a point of steady runs drawn from α = 1.3, and one with a capped run
    let steady = drawn(&points[0], 1.3, 200, |_| true);
    let mixed = drawn(&points[1], 1.3, 300, |k| k != 0);
    let reduced = reduce_records(figure, &[(&points[0], &steady), (&points[1], &mixed)]);
    let t = Table::parse(&reduced.csv);
    let a = t.number(0, "alpha");
    let e = t.number(0, "alpha_err");
    assert!((a - 1.3).abs() < 3.0 * e + 0.01, "α {a} ± {e}");
    assert_eq!(t.cell(0, "alpha_not_steady"), "");
    assert_eq!(
        t.cell(1, "alpha"),
        "",
        "a point with a capped run has no value"
    );
    assert_eq!(t.cell(1, "stationary_runs"), "5");
    let unsteady = t.number(1, "alpha_not_steady");
    assert!((unsteady - 1.3).abs() < 0.1, "{unsteady}");
}

#[test]
fn fig3_gives_no_alpha_where_the_fit_ends_at_its_search_bound() {
    // a condensed gas: 95% of the disks in a cold cluster (rms 0.05 m/s),
    // 5% hot (4 m/s); no stretched exponential fits its peak
    let figure = granular_gas::figures::find("fig3").unwrap();
    let points = figure.points(Budget::uniform(6));
    let condensed: Vec<RunRecord> = (0..6)
        .map(|k| {
            let mut rng = Pcg64Mcg::seed_from_u64(500 + k);
            let (lim, bins) = (12.0, 400);
            let mut hist = vec![0u64; bins];
            let mut sum2 = 0.0;
            let samples = 40_000;
            for j in 0..samples {
                let sd = if j % 20 == 0 { 4.0 } else { 0.05 };
                let z: f64 = rand_distr::StandardNormal.sample(&mut rng);
                let v = sd * z;
                sum2 += v * v;
                let i = ((v + lim) / (2.0 * lim) * bins as f64).floor();
                if (0.0..bins as f64).contains(&i) {
                    hist[i as usize] += 1;
                }
            }
            RunRecord {
                key: points[0].key(),
                stationary: Some(true),
                hist,
                var_vx: Some(sum2 / samples as f64),
                ..synthetic(1.0, 2.0, 1, 500 + k, lim)
            }
        })
        .collect();
    let reduced = reduce_records(figure, &[(&points[0], &condensed)]);
    let t = Table::parse(&reduced.csv);
    assert_eq!(t.cell(0, "alpha_at_bound"), "true");
    assert_eq!(t.cell(0, "alpha"), "", "a fit at the bound is no value");
    assert_eq!(t.cell(0, "alpha_err"), "");
    assert_eq!(t.cell(0, "alpha_not_steady"), "");
    assert_eq!(t.cell(0, "stationary_runs"), "6");
}

#[test]
fn nu_scaling_fits_the_exponent_of_records_that_follow_a_power_law() {
    // T_eq = C [ν g(ν)]^x exactly, with Henderson's g written out here and
    // x = -0.7 at δ = 0, -1.9 at δ = 1, runs scattered ±1% around it:
    // the weighted fit of ln T_eq against ln[ν g(ν)] returns x.
    let figure = granular_gas::figures::find("nu-scaling").unwrap();
    let points = figure.points(Budget::uniform(4));
    let henderson = |nu: f64| (1.0 - 7.0 * nu / 16.0) / (1.0 - nu).powi(2);
    let want = |delta: f64| if delta == 0.0 { -0.7 } else { -1.9 };
    let records: Vec<Vec<RunRecord>> = points
        .iter()
        .map(|p| {
            let (nu, delta) = (p.params.nu, p.params.delta);
            let t = 0.01 * (nu * henderson(nu)).powf(want(delta));
            [0.99, 1.0, 1.01, 1.0]
                .iter()
                .enumerate()
                .map(|(k, f)| RunRecord {
                    key: p.key(),
                    t_eq: Some(t * f),
                    t_eq_err: Some(0.005 * t),
                    t_mf: Some(t),
                    stationary: Some(true),
                    ..synthetic(1.0, 1.0, 10, k as u64, 4.0)
                })
                .collect()
        })
        .collect();
    let reduced = reduce_each(figure, &points, &records);
    let exponents = reduced.json["exponents"].as_array().unwrap();
    assert_eq!(exponents.len(), 2);
    for e in exponents {
        let delta = e["delta"].as_f64().unwrap();
        let x = e["exponent"].as_f64().unwrap();
        assert!((x - want(delta)).abs() < 1e-9, "δ = {delta}: {x}");
        // Eq. (4)'s exponent -2/(3 - 2δ) beside it
        let mf = e["mean_field"].as_f64().unwrap();
        assert!((mf + 2.0 / (3.0 - 2.0 * delta)).abs() < 1e-12);
    }
}

#[test]
fn relaxation_fits_the_rate_of_records_that_relax_at_a_known_rate() {
    // T/T_mf = (1 - (1 - 4^(-1/2)) e^(-λt))^(-2), the δ = 1 solution of
    // Eq. 3 from 4 T_mf, at λ = 0.8 /s (not the mean field's H_dr / 2),
    // each run with 1% independent noise on every sample: the fit returns
    // λ within its bootstrap error and the late T_eq/T_mf is 1.
    let figure = granular_gas::figures::find("relaxation").unwrap();
    let points = figure.points(Budget::uniform(8));
    let lambda = 0.8;
    let noise = Normal::new(0.0, 0.01).unwrap();
    let records: Vec<Vec<RunRecord>> = points
        .iter()
        .map(|p| {
            let t_mf = p.params.mean_field().steady_temperature().unwrap();
            (0..8)
                .map(|k| {
                    let mut rng = Pcg64Mcg::seed_from_u64(40 + k);
                    let trace = (0..=240)
                        .map(|j| {
                            let t = 0.05 * j as f64;
                            let y = 1.0 - 0.5 * (-lambda * t).exp();
                            [t, t_mf * y.powi(-2) * (1.0 + noise.sample(&mut rng))]
                        })
                        .collect();
                    RunRecord {
                        key: p.key(),
                        trace,
                        ..synthetic(1.0, 1.0, 10, k, 4.0)
                    }
                })
                .collect()
        })
        .collect();
    let reduced = reduce_each(figure, &points, &records);
    let rates = reduced.json["rates"].as_array().unwrap();
    assert_eq!(rates.len(), points.len());
    for r in rates {
        let rate = r["fitted_rate"].as_f64().unwrap();
        let err = r["fitted_rate_err"].as_f64().unwrap();
        assert!(err > 0.0 && err < 0.05, "bootstrap error {err}");
        assert!(
            (rate - lambda).abs() < 3.0 * err,
            "r = {}: {rate} ± {err} against {lambda}",
            r["r"]
        );
        let late = r["t_eq_over_t_mf_late"].as_f64().unwrap();
        assert!((late - 1.0).abs() < 0.01, "{late}");
    }
    // the table starts at 4 T_mf, with Eq. 3 beside it
    let t = Table::parse(&reduced.csv);
    assert!((t.number(0, "T_over_Tmf_mean") - 4.0).abs() < 0.05);
    assert!((t.number(0, "mean_field") - 4.0).abs() < 1e-9);
}

#[test]
fn states_average_the_last_fifth_and_test_the_density_of_each_run() {
    // four runs of 200 instants (dt 0.5 s): the crystalline fraction of run
    // k is 0.2 + 0.1 k throughout (mean 0.35, standard error 0.0645);
    // the density fluctuation is white noise about 0.3 in three runs and
    // climbs from 0.3 to 3 in the fourth, which its test must catch.
    let figure = granular_gas::figures::find("states").unwrap();
    let points = figure.points(Budget::uniform(4));
    let noise = Normal::new(0.0, 0.02).unwrap();
    let records: Vec<RunRecord> = (0..4)
        .map(|k| {
            let mut rng = Pcg64Mcg::seed_from_u64(70 + k);
            let density = (0..200)
                .map(|j| {
                    let trend = if k == 3 { 2.7 * j as f64 / 199.0 } else { 0.0 };
                    0.3 + trend + noise.sample(&mut rng)
                })
                .collect();
            RunRecord {
                timeline: Some(TimelineRecord {
                    dt: 0.5,
                    crystalline: vec![0.2 + 0.1 * k as f64; 200],
                    density_fluctuation: density,
                    ..TimelineRecord::default()
                }),
                ..with_ratio(&points[0], k as usize, 1.0 + 0.01 * k as f64, true)
            }
        })
        .collect();
    let reduced = reduce_records(figure, &[(&points[0], &records)]);
    let t = Table::parse(&reduced.csv);
    assert!((t.number(0, "crystalline_end") - 0.35).abs() < 1e-12);
    let se = (((0.15f64).powi(2) * 2.0 + (0.05f64).powi(2) * 2.0) / 3.0 / 4.0).sqrt();
    assert!((t.number(0, "crystalline_end_err") - se).abs() < 1e-12);
    assert!((t.number(0, "t_ratio") - 1.015).abs() < 1e-12);
    assert_eq!(t.cell(0, "density_steady_runs"), "3");
    assert_eq!(t.cell(0, "not_stationary"), "0");
    let d = t.number(0, "density_fluctuation_end");
    // the last fifth: 0.3 in three runs, 0.3 + 2.7 (0.9 ... 1) in the fourth
    let want = 0.3 + 2.7 * (160..200).map(|j| j as f64 / 199.0).sum::<f64>() / 40.0 / 4.0;
    assert!((d - want).abs() < 0.01, "{d} against {want}");
}

#[test]
fn v_floor_tabulates_the_records_means_and_no_value_for_unsteady_points() {
    let figure = granular_gas::figures::find("v-floor").unwrap();
    let points = figure.points(Budget::uniform(4));
    // ratios 3.0 ... 3.3 and kurtoses 10, 12, 14, 16 with histograms drawn
    // from α = 1.3; the second point has one run that failed its test
    let record = |p: &Point, k: usize, steady: bool| RunRecord {
        key: p.key(),
        t_eq: Some((3.0 + 0.1 * k as f64) * 0.01),
        t_mf: Some(0.01),
        kurtosis: Some(10.0 + 2.0 * k as f64),
        stationary: Some(steady),
        ..synthetic(1.3, 2.0, 40_000, 500 + k as u64, 12.0)
    };
    let steady: Vec<RunRecord> = (0..4).map(|k| record(&points[0], k, true)).collect();
    let mixed: Vec<RunRecord> = (0..4).map(|k| record(&points[1], k, k != 2)).collect();
    let reduced = reduce_records(figure, &[(&points[0], &steady), (&points[1], &mixed)]);
    let t = Table::parse(&reduced.csv);
    assert!((t.number(0, "t_ratio") - 3.15).abs() < 1e-12);
    // the variance of 3.0, 3.1, 3.2, 3.3 is 0.05 / 3
    let se = (0.05f64 / 3.0 / 4.0).sqrt();
    assert!((t.number(0, "t_ratio_err") - se).abs() < 1e-9);
    assert!((t.number(0, "kurtosis") - 13.0).abs() < 1e-12);
    let (a, e) = (t.number(0, "alpha"), t.number(0, "alpha_err"));
    assert!((a - 1.3).abs() < 3.0 * e + 0.01, "α {a} ± {e}");
    assert_eq!(t.cell(0, "stationary_runs"), "4");
    assert_eq!(t.cell(1, "stationary_runs"), "3");
    for column in ["t_ratio", "kurtosis", "alpha"] {
        assert_eq!(t.cell(1, column), "", "{column} of a point not steady");
    }
    assert!(reduced.json["points"][1]["t_ratio"].is_null());
}

#[test]
fn fig3_inset_fits_alpha_and_the_unit_free_amplitude_of_a_known_distribution() {
    // f = f0 exp(-B |v|^α) normalised has f0 B^(-1/α) = 1 / (2 Γ(1 + 1/α))
    // in any velocity unit: 0.4620 at α = 1.3 (the paper's 7.6 and 18.9
    // give 0.46 at α = 1.05)
    let figure = granular_gas::figures::find("fig3-inset").unwrap();
    let points = figure.points(Budget::uniform(6));
    let records = drawn(&points[0], 1.3, 600, |_| true);
    let reduced = reduce_records(figure, &[(&points[0], &records)]);
    let fit = &reduced.json["alpha"];
    let (a, e) = (
        fit["alpha"][0].as_f64().unwrap(),
        fit["alpha"][1].as_f64().unwrap(),
    );
    assert!((a - 1.3).abs() < 3.0 * e + 0.01, "α {a} ± {e}");
    let (u, ue) = (
        fit["unit_free"][0].as_f64().unwrap(),
        fit["unit_free"][1].as_f64().unwrap(),
    );
    let want = 1.0 / (2.0 * gamma(1.0 + 1.0 / 1.3));
    assert!(
        (u - want).abs() < 3.0 * ue + 0.005,
        "{u} ± {ue} against {want}"
    );
    // the tabulated density integrates to one
    let t = Table::parse(&reduced.csv);
    let width = t.number(1, "v_over_rms") - t.number(0, "v_over_rms");
    let total: f64 = (0..t.rows.len()).map(|k| t.number(k, "density")).sum();
    assert!((total * width - 1.0).abs() < 0.01, "{}", total * width);
}

#[test]
fn alpha_r02_gives_each_deltas_alpha_where_its_runs_are_steady() {
    let figure = granular_gas::figures::find("alpha-r02").unwrap();
    let points = figure.points(Budget::uniform(6));
    let records = [
        drawn(&points[0], 1.8, 700, |_| true),
        drawn(&points[1], 1.1, 710, |_| true),
        drawn(&points[2], 1.5, 720, |k| k != 0),
    ];
    let reduced = reduce_each(figure, &points[..3], &records);
    let t = Table::parse(&reduced.csv);
    for (k, want) in [(0, 1.8), (1, 1.1)] {
        let (a, e) = (t.number(k, "alpha"), t.number(k, "alpha_err"));
        assert!((a - want).abs() < 3.0 * e + 0.01, "row {k}: α {a} ± {e}");
    }
    assert_eq!(t.cell(2, "alpha"), "", "one run not steady: no value");
}

/// Counts of `samples` draws of f ∝ exp(-|v|^α) in units of its rms, in the
/// timeline's layout ([`timeline::BINS`] bins over ±[`timeline::RANGE`]).
fn window_counts(alpha_true: f64, samples: usize, seed: u64) -> Vec<u64> {
    let g = Gamma::new(1.0 / alpha_true, 1.0).unwrap();
    let rms = (gamma(3.0 / alpha_true) / gamma(1.0 / alpha_true)).sqrt();
    let mut rng = Pcg64Mcg::seed_from_u64(seed);
    let mut counts = vec![0u64; timeline::BINS];
    let width = 2.0 * timeline::RANGE / timeline::BINS as f64;
    for k in 0..samples {
        let x: f64 = g.sample(&mut rng);
        let v = x.powf(1.0 / alpha_true) / rms * if k % 2 == 0 { 1.0 } else { -1.0 };
        let j = ((v + timeline::RANGE) / width).floor();
        if (0.0..timeline::BINS as f64).contains(&j) {
            counts[j as usize] += 1;
        }
    }
    counts
}

#[test]
fn alpha_window_fits_each_window_of_the_timelines() {
    // two windows: α = 1 (crystalline fraction 0.1) then α = 1.8 (0.4)
    let figure = granular_gas::figures::find("alpha-window").unwrap();
    let points = figure.points(Budget::uniform(4));
    let records: Vec<RunRecord> = (0..4u64)
        .map(|k| RunRecord {
            key: points[0].key(),
            timeline: Some(TimelineRecord {
                dt: 0.1,
                windows: [(1.0, 0.1), (1.8, 0.4)]
                    .iter()
                    .enumerate()
                    .map(|(w, &(a, c))| timeline::VelocityWindow {
                        t: [10.0 * w as f64, 10.0 * (w + 1) as f64],
                        counts: window_counts(a, 30_000, 800 + 10 * k + w as u64),
                        crystalline: c,
                    })
                    .collect(),
                ..TimelineRecord::default()
            }),
            ..synthetic(1.0, 1.0, 10, k, 4.0)
        })
        .collect();
    let reduced = reduce_records(figure, &[(&points[0], &records)]);
    let t = Table::parse(&reduced.csv);
    assert_eq!(t.rows.len(), 2);
    for (k, (want, c)) in [(1.0, 0.1), (1.8, 0.4)].into_iter().enumerate() {
        let (a, e) = (t.number(k, "alpha"), t.number(k, "alpha_err"));
        assert!((a - want).abs() < 3.0 * e + 0.01, "window {k}: α {a} ± {e}");
        assert!((t.number(k, "crystalline") - c).abs() < 1e-12);
        assert_eq!(t.cell(k, "alpha_at_bound"), "false");
    }
}

#[test]
fn alpha_range_finds_the_same_alpha_over_every_range_of_a_pure_stretched_exponential() {
    let figure = granular_gas::figures::find("alpha-range").unwrap();
    let points = figure.points(Budget::uniform(6));
    let records = [
        drawn(&points[0], 1.3, 900, |_| true),
        drawn(&points[1], 1.3, 910, |k| k != 0),
    ];
    let reduced = reduce_each(figure, &points[..2], &records);
    let t = Table::parse(&reduced.csv);
    let mut rows = 0;
    for k in 0..t.rows.len() {
        if t.cell(k, "label") == points[0].label {
            rows += 1;
            for (a, e) in [
                ("alpha", "alpha_err"),
                ("alpha_weighted", "alpha_weighted_err"),
            ] {
                let (a, e) = (t.number(k, a), t.number(k, e));
                let v_max = t.number(k, "v_max");
                assert!(
                    (a - 1.3).abs() < 3.0 * e + 0.03,
                    "v_max {v_max}: α {a} ± {e}"
                );
            }
        } else {
            assert_eq!(t.cell(k, "alpha"), "", "not steady: no value");
            assert_eq!(t.cell(k, "alpha_weighted"), "");
        }
    }
    assert!(rows >= 8, "{rows} ranges fitted");
}

#[test]
fn cluster_shape_averages_the_clusters_of_each_run() {
    // run A: clusters of 100 (anisotropy 0.5) and 50 disks (0.2) in every
    // sample; run B: 300 (0.1) and 100 wrapping the box (no anisotropy)
    let figure = granular_gas::figures::find("cluster-shape").unwrap();
    let points = figure.points(Budget::uniform(2));
    // its crystalline fraction (1000 instants 0.1 s apart, the clusters
    // taken after 40 s): white noise in run A, still growing in run B
    let noise = Normal::new(0.0, 0.01).unwrap();
    let run = |k: usize, clusters: Vec<(usize, Option<f64>, u8)>, crystalline: f64| RunRecord {
        key: points[0].key(),
        timeline: Some(TimelineRecord {
            dt: 0.1,
            crystalline: {
                let mut rng = Pcg64Mcg::seed_from_u64(1000 + k as u64);
                (0..1000)
                    .map(|j| {
                        crystalline * (1.0 + k as f64 * j as f64 / 999.0) + noise.sample(&mut rng)
                    })
                    .collect()
            },
            label_mean: crystalline,
            clusters: (0..5)
                .map(|j| timeline::ClusterSample {
                    t: j as f64,
                    clusters: clusters.clone(),
                })
                .collect(),
            ..TimelineRecord::default()
        }),
        ..synthetic(1.0, 1.0, 10, k as u64, 4.0)
    };
    let records = [
        run(0, vec![(100, Some(0.5), 0), (50, Some(0.2), 0)], 0.3),
        run(1, vec![(300, Some(0.1), 0), (100, None, 1)], 0.5),
    ];
    let reduced = reduce_records(figure, &[(&points[0], &records)]);
    let t = Table::parse(&reduced.csv);
    let close = |name: &str, want: f64| {
        let got = t.number(0, name);
        assert!((got - want).abs() < 1e-12, "{name}: {got} against {want}");
    };
    close("clusters", 2.0);
    close("mean_size", (75.0 + 200.0) / 2.0);
    close("largest_share", (100.0 / 150.0 + 0.75) / 2.0);
    // size-weighted: (0.5·100 + 0.2·50)/150 = 0.4 and 0.1
    close("anisotropy", 0.25);
    close("wrapping_share", (0.0 + 0.25) / 2.0);
    close("crystalline", 0.4);
    assert_eq!(t.cell(0, "crystalline_steady_runs"), "1");
}
