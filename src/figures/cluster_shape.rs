//! The clusters of the paper's Fig. 1 measured: at N = 11025, δ = 1,
//! r = 0.97 against r = 0.6, the number of clusters (connected crystalline
//! disks, at least 10), their sizes, the share of the largest, and their
//! shape anisotropy from the gyration tensor, over the instants after the
//! transient of several runs, and at r = 0.6 for three TC durations. The
//! paper: at r = 0.6 the clusters are smaller and less symmetric "in the
//! steady state". Both gases are measured twice: while the clusters form
//! (40-100 s, with the TC scan at r = 0.6) and once coarsened (200-350 s:
//! r = 0.97 condenses within about 60 s, r = 0.6 coarsens for about
//! 200 s). The stationarity test of the crystalline fraction over each
//! point's instants says whether the state measured was steady.

use std::fmt::Write as _;

use serde_json::json;

use super::cluster_lifetime::lifetime_run;
use super::distribution::mean_err;
use super::ensemble::{RunRecord, steady_after, timelines};
use super::plan::{Budget, Point, point};
use super::plot::{COLORS, Chart, Fill, MARKERS, Panel, Series, add_grade_legend, finite};
use super::{Figure, Reduced};
use crate::physics::Params;

/// The restitutions of Fig. 1 (a) and (b).
pub const RESTITUTIONS: [f64; 2] = [0.97, 0.6];
/// TC durations beside the default 10⁻⁵ s at r = 0.6, s: whether the TC
/// model, which makes collisions in dense clusters elastic, shapes them.
pub const TC_SCAN: [f64; 2] = [1e-6, 1e-4];

/// A gas of restitution `r` once coarsened: 350 s, clusters after 200 s
/// (at r = 0.6 the crystalline fraction stops growing after about 180 s,
/// at r = 0.97 after about 60 s; 350 s of N = 11025 at r = 0.6 are about
/// 10⁹ collisions, a quarter of an hour on one core, the clustered gas
/// colliding fifty times more often than the homogeneous one; at r = 0.97
/// about 2 minutes).
pub fn coarsened_run(n: usize, r: f64) -> Params {
    Params {
        t_end: 350.0,
        transient: Some(200.0),
        ..lifetime_run(n, r, 1.0)
    }
}

/// Edges of the size classes of the chart, disks (the last class open).
const SIZE_CLASSES: [f64; 9] = [
    10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0, 2000.0, 5000.0,
];

/// The size class of a cluster of `n` disks.
fn size_class(n: usize) -> usize {
    SIZE_CLASSES
        .iter()
        .rposition(|&e| n as f64 >= e)
        .unwrap_or(0)
}

/// The middle of size class `k` on a log scale.
fn class_middle(k: usize) -> f64 {
    let hi = SIZE_CLASSES.get(k + 1).copied().unwrap_or(11025.0);
    (SIZE_CLASSES[k] * hi).sqrt()
}

/// Cluster sizes and shapes.
pub struct ClusterShape;

/// One run's averages over its cluster samples.
struct RunClusters {
    count: f64,
    mean_size: f64,
    largest_share: f64,
    anisotropy: f64,
    wrapping_share: f64,
    crystalline: f64,
}

impl Figure for ClusterShape {
    fn name(&self) -> &'static str {
        "cluster-shape"
    }

    fn points(&self, b: Budget) -> Vec<Point> {
        let mut v: Vec<Point> = RESTITUTIONS
            .iter()
            .map(|&r| point(format!("N=11025,r={r}"), lifetime_run(11025, r, 1.0), b))
            .collect();
        for t_c in TC_SCAN {
            let p = Params {
                t_c,
                ..lifetime_run(11025, 0.6, 1.0)
            };
            // half the runs: the scan asks whether t_c moves the clusters
            // at all, not their numbers to the last digit
            let mut scan = point(format!("N=11025,r=0.6,t_c={t_c:e}"), p, b);
            scan.runs = scan.runs.div_ceil(2);
            v.push(scan);
        }
        // the coarsened state, where the budget follows condensing gases to
        // their steady state: half the runs too (each is 3.5 times as long
        // and collides ten times as often)
        if b.condensing_cap_s.is_some() {
            for r in RESTITUTIONS {
                let mut late = point(
                    format!("N=11025,r={r},coarsened"),
                    coarsened_run(11025, r),
                    b,
                );
                late.runs = late.runs.div_ceil(2);
                v.push(late);
            }
        }
        v
    }

    fn reduce(&self, runs: &[(&Point, Vec<&RunRecord>)]) -> Result<Reduced, String> {
        let mut csv = String::from(
            "r,delta,t_c,n,runs,clusters,clusters_err,mean_size,mean_size_err,largest_share,largest_share_err,\
             anisotropy,anisotropy_err,wrapping_share,crystalline,crystalline_err,t_end_s,clusters_from_s,\
             crystalline_steady_runs\n",
        );
        let mut points_json = Vec::new();
        let (mut counts_series, mut shape_series) = (Vec::new(), Vec::new());
        for (k, (p, records)) in runs.iter().enumerate() {
            let tl = timelines(&p.label, records)?;
            let prm = &p.params;
            let mut per_run = Vec::new();
            // per run and size class: clusters per sample, their mean anisotropy
            let mut classes: Vec<Vec<(f64, f64)>> = Vec::new();
            for t in &tl {
                let mut class = [(0.0, 0.0, 0.0); SIZE_CLASSES.len()];
                let (
                    mut count,
                    mut size,
                    mut largest,
                    mut aniso,
                    mut aniso_w,
                    mut wraps,
                    mut crystal,
                ) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
                for s in &t.clusters {
                    let total: usize = s.clusters.iter().map(|c| c.0).sum();
                    count += s.clusters.len() as f64;
                    if !s.clusters.is_empty() {
                        size += total as f64 / s.clusters.len() as f64;
                        largest += s.clusters[0].0 as f64 / total as f64;
                    }
                    for &(n, a, w) in &s.clusters {
                        let c = &mut class[size_class(n)];
                        c.0 += 1.0;
                        if let Some(a) = a {
                            aniso += a * n as f64;
                            aniso_w += n as f64;
                            c.1 += a;
                            c.2 += 1.0;
                        }
                        wraps += (w as usize * n) as f64;
                    }
                    crystal += total as f64;
                }
                let samples = t.clusters.len().max(1) as f64;
                classes.push(class.iter().map(|c| (c.0 / samples, c.1 / c.2)).collect());
                per_run.push(RunClusters {
                    count: count / samples,
                    mean_size: size / samples,
                    largest_share: largest / samples,
                    anisotropy: aniso / aniso_w,
                    wrapping_share: wraps / crystal.max(1.0),
                    crystalline: t.label_mean,
                });
            }
            let stat = |f: fn(&RunClusters) -> f64| {
                let v: Vec<f64> = per_run.iter().map(f).filter(|x| x.is_finite()).collect();
                mean_err(&v)
            };
            let (c, ce) = stat(|x| x.count);
            let (s, se) = stat(|x| x.mean_size);
            let (l, le) = stat(|x| x.largest_share);
            let (a, ae) = stat(|x| x.anisotropy);
            let (w, _) = stat(|x| x.wrapping_share);
            let (x, xe) = stat(|x| x.crystalline);
            // the state measured is steady when the crystalline fraction
            // has stopped growing over the instants the clusters come from
            let from = prm.transient_time();
            let steady = tl
                .iter()
                .filter(|t| steady_after(t, &t.crystalline, from))
                .count();
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{c},{ce},{s},{se},{l},{le},{a},{ae},{w},{x},{xe},{},{from},{steady}",
                prm.r,
                prm.delta,
                prm.t_c,
                prm.n,
                records.len(),
                prm.t_end
            );
            points_json.push(json!({"r": prm.r, "delta": prm.delta, "t_c": prm.t_c, "n": prm.n, "runs": records.len(),
                "clusters": c, "clusters_err": ce, "mean_size": s, "mean_size_err": se,
                "largest_share": l, "largest_share_err": le, "anisotropy": a, "anisotropy_err": ae,
                "wrapping_share": w, "crystalline": x, "crystalline_err": xe,
                "t_end_s": prm.t_end, "clusters_from_s": from, "crystalline_steady_runs": steady}));
            // Over runs, class by class (a class a run never had is no
            // count of zero for its shape).
            let (mut counts, mut counts_err, mut shapes, mut shapes_err) =
                (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            for c in 0..SIZE_CLASSES.len() {
                let n: Vec<f64> = classes.iter().map(|r| r[c].0).collect();
                let a: Vec<f64> = classes
                    .iter()
                    .map(|r| r[c].1)
                    .filter(|x| x.is_finite())
                    .collect();
                let (nm, ne) = mean_err(&n);
                if nm > 0.0 {
                    counts.push((class_middle(c), nm));
                    counts_err.push(finite(ne));
                }
                if !a.is_empty() {
                    let (am, ae) = mean_err(&a);
                    shapes.push((class_middle(c), am));
                    shapes_err.push(finite(ae));
                }
            }
            let window = format!("{}-{} s", from, prm.t_end);
            let name = if prm.t_c == 1e-5 {
                format!("r = {}, {window}", prm.r)
            } else {
                format!("r = {}, t_c = {:e} s, {window}", prm.r, prm.t_c)
            };
            let color = COLORS[k % 6];
            let shape = MARKERS[k % MARKERS.len()];
            // the marker says whether the state was steady: filled when the
            // crystalline fraction of every run passed its test, half-filled
            // when some did, open when none did (the clusters still forming)
            let grade = Fill::grade(steady, tl.len());
            let (nc, ns) = (counts.len(), shapes.len());
            counts_series.push(
                Series::data(name.clone(), counts, counts_err, color)
                    .shape(shape)
                    .graded(vec![grade; nc]),
            );
            shape_series.push(
                Series::data(name, shapes, shapes_err, color)
                    .shape(shape)
                    .graded(vec![grade; ns]),
            );
        }
        add_grade_legend(&mut counts_series);
        add_grade_legend(&mut shape_series);
        let chart = |title, y_label, log_y| Chart {
            title,
            x_label: "cluster size (disks), classes 10-20-50-100-200-500-1000-2000-5000-",
            y_label,
            log_x: true,
            log_y,
        };
        Ok(Reduced {
            csv,
            json: json!({"figure": self.name(), "points": points_json,
                "method": "clusters: connected crystalline disks (q6 ≥ 0.7, bonds within 1.4 diameters), at least 10 disks, \
                    every 10th instant after the transient; anisotropy (λ1 - λ2)/(λ1 + λ2) of the gyration tensor, \
                    size-weighted, clusters that wrap the box left out (their share of the crystalline disks: wrapping_share); \
                    per-run averages, errors over runs"}),
            panels: vec![
                Panel {
                    chart: chart(
                        "clusters per instant by size (N = 11025, δ = 1)",
                        "clusters in the class per instant",
                        true,
                    ),
                    series: counts_series,
                },
                Panel {
                    chart: chart(
                        "their shape: gyration anisotropy by size",
                        "anisotropy (λ1 - λ2)/(λ1 + λ2)",
                        false,
                    ),
                    series: shape_series,
                },
            ],
        })
    }
}
