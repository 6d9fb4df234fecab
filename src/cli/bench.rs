//! `granular-gas bench`: the engine's speed on standard scenes, on one core.

use std::time::Instant;

use clap::Args;
use serde::Serialize;

use super::Failure;
use crate::experiment::run::{Progress, equilibrate_and_switch_on, initial_simulation, resolved};
use crate::physics::params::{Params, Preset};
use crate::physics::{EventCounts, Simulation};

/// Flags of `granular-gas bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Run only this scene (elastic-1089, elastic-11025, elastic-102400, elastic-1048576, fig1a, fig1a-102400, homogeneous)
    #[arg(long, value_name = "NAME")]
    scene: Option<String>,
    /// Collisions to time per scene [default: 4000000]
    #[arg(long, value_name = "COUNT")]
    collisions: Option<u64>,
    /// A short run (200000 collisions per scene) to check that the bench works
    #[arg(long)]
    quick: bool,
    /// Time each scene this many times (the same events each time) and
    /// report the fastest run, with the median beside it: on a shared
    /// machine the fastest is the least disturbed
    #[arg(long, value_name = "K", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=100))]
    repeat: u32,
    /// Print the results as JSON
    #[arg(long)]
    json: bool,
    /// Also run each scene as `granular-gas run` does (default flags, to
    /// the end of the timed stretch: equilibration, warm-up and the timed
    /// collisions) and print its whole rate and its engine-only rate beside
    /// the bench's, and the share of its time spent outside the engine
    #[arg(long)]
    pipeline: bool,
    /// Time the renderer instead: scene build, render and read-back of
    /// 11025 and 10^6 disks at 1024 and 2048 pixels
    #[cfg(feature = "gui")]
    #[arg(long)]
    render: bool,
}

/// One render timing.
#[cfg(feature = "gui")]
#[derive(Debug, Serialize)]
struct RenderResult {
    disks: usize,
    pixels: u32,
    /// Median over the timed repetitions, s.
    scene_s: f64,
    render_and_readback_s: f64,
}

/// Times the headless renderer on square lattices at nu = 0.34.
#[cfg(feature = "gui")]
fn bench_render(a: &BenchArgs) -> Result<(), Failure> {
    use crate::render::color::Palette;
    use crate::render::{DiskRenderer, Gpu, Scene, View};
    let gpu = Gpu::headless().map_err(|e| Failure::Input(e.to_string()))?;
    eprintln!("rendering on {}", gpu.adapter);
    let mut renderer = DiskRenderer::new(&gpu.device, crate::render::headless::OFFSCREEN_FORMAT);
    let reps = if a.quick { 1 } else { 3 };
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let mut results = Vec::new();
    if !a.json {
        println!(
            "{:>9}{:>8}{:>12}{:>22}",
            "disks", "pixels", "scene s", "render+readback s"
        );
    }
    for &n in &[11_025usize, 1_000_000] {
        let k = (n as f64).sqrt().ceil() as usize;
        let side = 1.0;
        let radius = (0.34 / (n as f64 * std::f64::consts::PI)).sqrt();
        let positions: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                [
                    ((i % k) as f64 + 0.5) / k as f64,
                    ((i / k) as f64 + 0.5) / k as f64,
                ]
            })
            .collect();
        let colors = vec![Palette::PAPER.disk; n];
        for &px in &[1024u32, 2048] {
            let mut scene_t = Vec::new();
            let mut render_t = Vec::new();
            for rep in 0..=reps {
                let clock = Instant::now();
                let scene = Scene::new(
                    side,
                    radius,
                    &positions,
                    &colors,
                    Palette::PAPER.background,
                    Palette::PAPER.surround,
                );
                let t_scene = clock.elapsed().as_secs_f64();
                let clock = Instant::now();
                gpu.render(&mut renderer, &scene, &View::default(), px, px)
                    .map_err(|e| Failure::Input(e.to_string()))?;
                let t_render = clock.elapsed().as_secs_f64();
                if rep > 0 {
                    // the first repetition warms caches and compiles shaders
                    scene_t.push(t_scene);
                    render_t.push(t_render);
                }
            }
            let r = RenderResult {
                disks: n,
                pixels: px,
                scene_s: median(scene_t),
                render_and_readback_s: median(render_t),
            };
            if !a.json {
                println!(
                    "{:>9}{:>8}{:>12.4}{:>22.4}",
                    r.disks, r.pixels, r.scene_s, r.render_and_readback_s
                );
            }
            results.push(r);
        }
    }
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&results).expect("results serialise")
        );
    }
    Ok(())
}

/// One scene's measured speed.
#[derive(Debug, Serialize)]
struct SceneResult {
    scene: String,
    n: usize,
    collisions: u64,
    simulated_s: f64,
    wall_s: f64,
    collisions_per_s: f64,
    ns_per_collision: f64,
    /// Runs timed, and the median of their ns per collision (the fields
    /// above are the fastest run's).
    repeats: u32,
    ns_per_collision_median: f64,
    /// Wall time to build the gas (lattice, velocities, first prediction),
    /// equilibrate it and switch dissipation and driving on, s (fastest run).
    setup_s: f64,
    /// Peak resident memory of the process so far, bytes (Linux; 0
    /// elsewhere), and per disk of this scene.
    peak_rss_bytes: u64,
    peak_rss_per_disk: f64,
    /// ns per collision over that of elastic-1089 in the same process
    /// (when both were run).
    #[serde(skip_serializing_if = "Option::is_none")]
    growth: Option<f64>,
    /// Per collision: cell crossings, stale predictions, kicks × N (disks kicked).
    crossings_per_collision: f64,
    stale_per_collision: f64,
    kicked_disks_per_collision: f64,
    events: EventCounts,
    /// With `--pipeline`: the same scene as a whole `run`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pipeline: Option<PipelineResult>,
}

/// A scene run as `granular-gas run` runs it, to the end of the bench's
/// timed stretch.
#[derive(Debug, Serialize)]
struct PipelineResult {
    /// Simulated time after switch-on, s.
    t_end: f64,
    /// All collisions, equilibration included.
    collisions: u64,
    /// The run's wall time, s.
    wall_s: f64,
    /// Its engine time and the rest, s.
    engine_wall_s: f64,
    analysis_wall_s: f64,
    /// Collisions per second of the whole run and of its engine time.
    collisions_per_s: f64,
    engine_collisions_per_s: f64,
    /// The whole run's rate over the bench's (fastest run).
    over_bench: f64,
    /// Time outside the engine over time in it.
    analysis_share: f64,
}

/// `scene` run as `granular-gas run --t-end T` runs it, with `T` the end of
/// the bench's timed stretch `r`.
fn pipeline(scene: &Scene, r: &SceneResult) -> Result<PipelineResult, Failure> {
    let params = Params {
        t_end: scene.warm_up + r.simulated_s,
        ..scene.params.clone()
    };
    let out = crate::experiment::run::run(&params, &mut |_| {})
        .map_err(|e| Failure::Stopped(format!("{}: {e}", scene.name)))?;
    let q = out.report;
    Ok(PipelineResult {
        t_end: q.t_end,
        collisions: q.collisions + q.equilibration_collisions,
        wall_s: q.wall_s,
        engine_wall_s: q.engine_wall_s,
        analysis_wall_s: q.analysis_wall_s,
        collisions_per_s: q.collisions_per_s,
        engine_collisions_per_s: q.engine_collisions_per_s,
        over_bench: q.collisions_per_s / r.collisions_per_s,
        analysis_share: q.analysis_wall_s / q.engine_wall_s,
    })
}

struct Scene {
    name: &'static str,
    params: Params,
    /// Simulated warm-up after switch-on before timing, s.
    warm_up: f64,
}

/// The parameters of preset `name`.
fn preset(name: &str) -> Params {
    Preset::find(name).expect("preset").params()
}

/// The scenes, each a preset with overrides.
fn scenes() -> Vec<Scene> {
    // Elastic hard disks at T = 1, N disks.
    let elastic = |n: usize| Params {
        n,
        ..preset("elastic")
    };
    vec![
        Scene {
            name: "elastic-1089",
            params: elastic(1089),
            warm_up: 0.0,
        },
        Scene {
            name: "elastic-11025",
            params: elastic(11025),
            warm_up: 0.0,
        },
        Scene {
            name: "elastic-102400",
            params: elastic(102_400),
            warm_up: 0.0,
        },
        Scene {
            name: "elastic-1048576",
            params: elastic(1 << 20),
            warm_up: 0.0,
        },
        Scene {
            name: "fig1a",
            params: preset("fig1a"),
            warm_up: 2.0,
        },
        Scene {
            name: "fig1a-102400",
            params: Params {
                n: 102_400,
                ..preset("fig1a")
            },
            warm_up: 0.2,
        },
        Scene {
            name: "homogeneous",
            params: preset("homogeneous"),
            warm_up: 0.5,
        },
    ]
}

fn measure(scene: &Scene, target: u64) -> Result<SceneResult, Failure> {
    let params = resolved(&scene.params);
    let fail =
        |e: crate::experiment::run::RunError| Failure::Stopped(format!("{}: {e}", scene.name));
    let setup = Instant::now();
    let (mut sim, _) = initial_simulation(&params).map_err(fail)?;
    equilibrate_and_switch_on(&mut sim, &params, &mut |_: Progress| {}).map_err(fail)?;
    let setup_s = setup.elapsed().as_secs_f64();
    sim.advance_to(scene.warm_up).map_err(|e| fail(e.into()))?;
    let start = sim.tallies();
    let t_start = sim.time();
    let clock = Instant::now();
    advance_collisions(&mut sim, target).map_err(|e| fail(e.into()))?;
    let wall_s = clock.elapsed().as_secs_f64();
    let rss = peak_rss();
    let events = (sim.tallies() - start).counts;
    let collisions = events.collisions;
    let c = collisions.max(1) as f64;
    Ok(SceneResult {
        scene: scene.name.to_string(),
        n: params.n,
        collisions,
        simulated_s: sim.time() - t_start,
        wall_s,
        collisions_per_s: collisions as f64 / wall_s,
        ns_per_collision: wall_s * 1e9 / c,
        crossings_per_collision: events.cell_crossings as f64 / c,
        stale_per_collision: events.stale as f64 / c,
        kicked_disks_per_collision: (events.kicks as f64 * params.n as f64) / c,
        repeats: 1,
        ns_per_collision_median: wall_s * 1e9 / c,
        setup_s,
        peak_rss_bytes: rss,
        peak_rss_per_disk: rss as f64 / params.n as f64,
        growth: None,
        events,
        pipeline: None,
    })
}

/// The fastest of `runs` (at least one, of the same events), with the
/// median of all of them.
fn fastest(mut runs: Vec<SceneResult>) -> SceneResult {
    assert!(
        runs.iter().all(|r| r.events == runs[0].events),
        "repeated runs of {} differ in their events: the engine is not deterministic",
        runs[0].scene
    );
    runs.sort_by(|a, b| a.wall_s.total_cmp(&b.wall_s));
    let k = runs.len();
    let median = if k % 2 == 1 {
        runs[k / 2].ns_per_collision
    } else {
        0.5 * (runs[k / 2 - 1].ns_per_collision + runs[k / 2].ns_per_collision)
    };
    let setup_s = runs.iter().map(|r| r.setup_s).fold(f64::INFINITY, f64::min);
    let mut best = runs.swap_remove(0);
    best.setup_s = setup_s;
    best.repeats = k as u32;
    best.ns_per_collision_median = median;
    best
}

/// The process's peak resident memory, bytes (`VmHWM` of
/// `/proc/self/status`; 0 where there is none).
fn peak_rss() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("VmHWM:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<u64>().ok())
        })
        .map_or(0, |kb| kb * 1024)
}

/// Advances until `target` more collisions have happened, in steps sized
/// from the collision rate seen so far.
fn advance_collisions(
    sim: &mut Simulation,
    target: u64,
) -> Result<(), crate::physics::EngineError> {
    let first = sim.tallies().counts.collisions;
    let mut step = 1e-4;
    loop {
        let before = sim.tallies().counts.collisions;
        let done = before - first;
        if done >= target {
            return Ok(());
        }
        let t0 = sim.time();
        sim.advance_to(t0 + step)?;
        let got = sim.tallies().counts.collisions - before;
        let remaining = (target - done) as f64;
        let rate = got as f64 / step;
        step = if got > 0 {
            (remaining.min(200_000.0) / rate).max(1e-6)
        } else {
            step * 4.0
        };
    }
}

pub fn bench(a: &BenchArgs) -> Result<(), Failure> {
    #[cfg(feature = "gui")]
    if a.render {
        return bench_render(a);
    }
    let target = if a.quick {
        200_000
    } else {
        a.collisions.unwrap_or(4_000_000)
    };
    let all = scenes();
    let chosen: Vec<&Scene> = match &a.scene {
        Some(name) => {
            let s: Vec<&Scene> = all.iter().filter(|s| s.name == name).collect();
            if s.is_empty() {
                let names: Vec<&str> = all.iter().map(|s| s.name).collect();
                return Err(Failure::Input(format!(
                    "unknown scene {name:?}; the scenes are: {}",
                    names.join(", ")
                )));
            }
            s
        }
        None => all.iter().collect(),
    };
    let mut results = Vec::new();
    if !a.json {
        println!(
            "{:<16}{:>8}{:>12}{:>10}{:>14}{:>10}{:>10}{:>10}{:>8}{:>10}{:>9}{:>9}",
            "scene",
            "N",
            "collisions",
            "wall s",
            "collisions/s",
            "ns/coll",
            "median",
            "cross/c",
            "stale/c",
            "kicked/c",
            "setup s",
            "RSS B/N"
        );
    }
    for s in chosen {
        let runs = (0..a.repeat)
            .map(|_| measure(s, target))
            .collect::<Result<Vec<_>, _>>()?;
        let mut r = fastest(runs);
        r.growth = results
            .iter()
            .find(|b: &&SceneResult| b.scene == "elastic-1089")
            .map(|b| r.ns_per_collision / b.ns_per_collision);
        if a.pipeline {
            r.pipeline = Some(pipeline(s, &r)?);
        }
        if !a.json {
            println!(
                "{:<16}{:>8}{:>12}{:>10.2}{:>14.3e}{:>10.1}{:>10.1}{:>10.3}{:>8.3}{:>10.3}{:>9.2}{:>9.0}",
                r.scene,
                r.n,
                r.collisions,
                r.wall_s,
                r.collisions_per_s,
                r.ns_per_collision,
                r.ns_per_collision_median,
                r.crossings_per_collision,
                r.stale_per_collision,
                r.kicked_disks_per_collision,
                r.setup_s,
                r.peak_rss_per_disk
            );
        }
        results.push(r);
    }
    if !a.json
        && results
            .iter()
            .any(|r| r.growth.is_some() && r.scene != "elastic-1089")
    {
        println!("\ngrowth of the cost per collision over elastic-1089 (this process):");
        for r in results.iter().filter(|r| r.growth.is_some()) {
            println!(
                "{:<16}{:>8}{:>10.1} ns{:>8.2}x",
                r.scene,
                r.n,
                r.ns_per_collision,
                r.growth.unwrap_or(f64::NAN)
            );
        }
    }
    if a.pipeline && !a.json {
        println!(
            "\nthe same scenes as whole runs (granular-gas run to the end of the timed stretch):"
        );
        println!(
            "{:<16}{:>8}{:>10}{:>14}{:>15}{:>14}{:>11}{:>12}",
            "scene",
            "t_end s",
            "wall s",
            "run coll/s",
            "engine coll/s",
            "bench coll/s",
            "run/bench",
            "outside/in"
        );
        for r in &results {
            let p = r.pipeline.as_ref().expect("pipeline measured");
            println!(
                "{:<16}{:>8.3}{:>10.2}{:>14.3e}{:>15.3e}{:>14.3e}{:>11.2}{:>11.1}%",
                r.scene,
                p.t_end,
                p.wall_s,
                p.collisions_per_s,
                p.engine_collisions_per_s,
                r.collisions_per_s,
                p.over_bench,
                100.0 * p.analysis_share
            );
        }
    }
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&results).expect("serialises")
        );
    }
    Ok(())
}
