//! The command line as a user meets it: exit codes, error messages that name
//! the value and its range, JSON keys, files written whole or not at all.

use std::path::PathBuf;
use std::process::{Command, Output};

fn granular_gas(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_granular-gas"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh, empty folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("granular-gas-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn every_bad_parameter_is_rejected_with_its_name_and_range() {
    let cases: &[(&[&str], &str, &str)] = &[
        (&["--r", "1.5"], "--r", "[0, 1]"),
        (&["--r", "-0.1"], "--r", "[0, 1]"),
        (&["--nu", "0.95"], "--nu", "0.9069"),
        (&["--nu", "0.9069"], "--nu", "0.9069"),
        (&["--nu", "0"], "--nu", "(0,"),
        // 1089 disks at nu = 1e-7 would need 8.6e9 cells: nu at least 6.372e-6
        (&["--nu", "1e-7"], "--nu", "[6.372e-6,"),
        (&["--n", "1"], "--n", "[2,"),
        (&["--a=-1"], "--a", "(0, ∞)"),
        (&["--m", "0"], "--m", "(0, ∞)"),
        (&["--t-end", "nan"], "--t-end", "(0, ∞)"),
        (&["--t-end", "inf"], "--t-end", "(0, ∞)"),
        (&["--f-dr", "0"], "--f-dr", "(0, ∞)"),
        (&["--h-dr=-1"], "--h-dr", "[0, ∞)"),
        (&["--t-c", "NaN"], "--t-c", "[0, ∞)"),
        (&["--t0", "0"], "--t0", "(0, ∞)"),
        (&["--v-r", "0"], "--v-r", "(0, ∞)"),
        (&["--delta", "nan"], "--delta", "finite"),
        (&["--sample", "100"], "--sample", "(0, t_end"),
        // 10^11 samples of 10^-12 s: refused before anything is built
        (
            &["--sample", "1e-12"],
            "--sample",
            "at least t_end / 1e7 = 1e-8 s",
        ),
        (&["--t-max", "0.05"], "--t-max", "[t_end = 0.1"),
        (&["--t-max", "nan"], "--t-max", "[t_end = 0.1"),
        (&["--t-max", "1e9"], "--t-max", "trace samples"),
        (
            &["--equilibration", "melt"],
            "--equilibration",
            "events, monte-carlo",
        ),
    ];
    for (args, flag, range) in cases {
        let mut all = vec!["run", "--preset", "fig3", "--t-end", "0.1"];
        if args[0].starts_with("--t-end") {
            all.truncate(3);
        }
        all.extend_from_slice(args);
        let o = granular_gas(&all);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(flag),
            "{args:?}: message does not name {flag}: {err}"
        );
        assert!(
            err.contains(range),
            "{args:?}: message does not give {range}: {err}"
        );
        assert!(o.stdout.is_empty(), "{args:?}: printed results");
    }
}

#[test]
fn an_unknown_preset_lists_the_known_ones() {
    let o = granular_gas(&["run", "--preset", "fig9"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("fig1a") && err.contains("homogeneous"),
        "{err}"
    );
}

#[test]
fn runaway_driving_is_refused_as_bad_input_with_its_message() {
    // δ ≥ 3/2 has no steady state: refused before anything runs (exit 2,
    // bad input), not stopped as a run (exit 3)
    let o = granular_gas(&["run", "--preset", "fig3", "--delta", "2"]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("delta = 2") && err.contains("3/2"), "{err}");
    assert!(o.stdout.is_empty());
}

#[test]
fn json_has_every_documented_key_and_files_are_whole() {
    let dir = scratch("json");
    let trace = dir.join("trace.csv");
    let dump = dir.join("dump.csv");
    let o = granular_gas(&[
        "run",
        "--preset",
        "homogeneous",
        "--t-end",
        "0.5",
        "--json",
        "--trace",
        trace.to_str().unwrap(),
        "--dump",
        dump.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("one JSON object");
    for key in [
        "params",
        "t_end",
        "collisions",
        "wall_s",
        "engine_wall_s",
        "analysis_wall_s",
        "collisions_per_s",
        "engine_collisions_per_s",
        "t_eq",
        "t_eq_err",
        "t_mf",
        "t_ratio",
        "omega_measured",
        "omega_enskog",
        "z",
        "tc_activations",
        "max_overlap",
        "monte_carlo",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    // 1089 disks start from events: no sweeps.
    assert!(v["monte_carlo"].is_null());
    assert_eq!(v["params"]["equilibration"], "events");
    for key in [
        "n", "nu", "r", "delta", "h_dr", "f_dr", "a", "m", "v_r", "t_c", "seed", "t0",
    ] {
        assert!(v["params"].get(key).is_some(), "missing params.{key}");
    }
    let trace = std::fs::read_to_string(&trace).unwrap();
    assert!(
        trace.starts_with("t,T,collisions,T_mf_ode"),
        "{}",
        &trace[..60]
    );
    assert_eq!(trace.lines().count(), 1 + 1 + 1000);
    let dump = std::fs::read_to_string(&dump).unwrap();
    assert!(dump.lines().any(|l| l.starts_with("# box_side_m = ")));
    assert!(dump.lines().any(|l| l == "x,y,vx,vy"));
    let rows = dump
        .lines()
        .filter(|l| !l.starts_with('#') && *l != "x,y,vx,vy")
        .count();
    assert_eq!(rows, 1089);
    // No temporary files left behind.
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 2, "{left:?}");
}

#[test]
fn an_unwritable_output_fails_before_running_and_leaves_nothing() {
    let dir = scratch("unwritable");
    let missing = dir.join("no-such-folder").join("dump.csv");
    let o = granular_gas(&[
        "run",
        "--preset",
        "fig3",
        "--dump",
        missing.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("no-such-folder"), "{}", stderr(&o));
    assert!(!missing.exists());
    // An existing file is not damaged by a run that fails.
    let trace = dir.join("trace.csv");
    std::fs::write(&trace, "keep me\n").unwrap();
    // (an elastic gas under δ = 1 driving heats without bound: the run
    // stops at the runaway limit, exit 3)
    let o = granular_gas(&[
        "run",
        "--preset",
        "fig3",
        "--r",
        "1",
        "--h-dr",
        "20",
        "--t0",
        "0.001",
        "--t-end",
        "1",
        "--trace",
        trace.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&trace).unwrap(), "keep me\n");
}

#[test]
fn the_same_seed_writes_the_same_bytes() {
    let dir = scratch("seed");
    let run = |name: &str, seed: &str| {
        let path = dir.join(name);
        let o = granular_gas(&[
            "run",
            "--preset",
            "fig3",
            "--t-end",
            "0.5",
            "--seed",
            seed,
            "--dump",
            path.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read(path).unwrap()
    };
    let a = run("a.csv", "5");
    let b = run("b.csv", "5");
    let c = run("c.csv", "6");
    assert_eq!(a, b);
    assert_ne!(a, c);
}

#[test]
fn presets_lists_the_papers_scenes() {
    let o = granular_gas(&["presets"]);
    assert!(o.status.success());
    let out = String::from_utf8_lossy(&o.stdout);
    for name in [
        "fig1a",
        "fig1b",
        "fig3",
        "homogeneous",
        "negative-delta",
        "elastic",
    ] {
        assert!(out.contains(name), "{out}");
    }
}

#[test]
fn bench_repeats_report_the_fastest_and_the_median_of_the_same_events() {
    let o = granular_gas(&[
        "bench",
        "--scene",
        "elastic-1089",
        "--collisions",
        "30000",
        "--repeat",
        "3",
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let r = &v[0];
    assert_eq!(r["scene"], "elastic-1089");
    assert_eq!(r["repeats"], 3);
    let fastest = r["ns_per_collision"].as_f64().unwrap();
    let median = r["ns_per_collision_median"].as_f64().unwrap();
    assert!(fastest > 0.0 && fastest <= median, "{fastest} {median}");
    // The elastic gas at nu = 0.34: every collision is one pair, and the
    // counts add up.
    let collisions = r["collisions"].as_u64().unwrap();
    // the cost reported is the reported run's: its wall time over its
    // collisions
    let wall = r["wall_s"].as_f64().unwrap();
    assert!(
        (fastest / (wall * 1e9 / collisions as f64) - 1.0).abs() < 1e-9,
        "{fastest} ns against {wall} s for {collisions} collisions"
    );
    assert!(collisions >= 30000);
    assert_eq!(r["events"]["collisions"].as_u64().unwrap(), collisions);
    assert_eq!(r["events"]["kicks"].as_u64().unwrap(), 0);

    let o = granular_gas(&["bench", "--repeat", "0"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--repeat"), "{}", stderr(&o));
}

#[test]
fn without_a_display_what_only_the_window_makes_is_refused_not_dropped() {
    let dir = scratch("no-display");
    let gif = dir.join("r.gif");
    let o = Command::new(env!("CARGO_BIN_EXE_granular-gas"))
        .args([
            "--preset",
            "homogeneous",
            "--frames",
            "5",
            "--compare",
            "same",
        ])
        .args(["--record", gif.to_str().unwrap()])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .current_dir(&dir)
        .output()
        .expect("the binary runs");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("--record, --compare need the window"), "{e}");
    assert!(!gif.exists() && !dir.join("r.gif.part").exists());
    // a bad recording name or rate is refused before anything opens
    let bad = granular_gas(&["--record", "r.png", "--frames", "1"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("FILE.gif"), "{}", stderr(&bad));
    let bad = granular_gas(&["--record-fps", "100", "--frames", "1"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("0.1 to 50"), "{}", stderr(&bad));
    let bad = granular_gas(&["--compare", "fig9", "--frames", "1"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("the presets are"), "{}", stderr(&bad));
}

#[test]
fn a_run_with_a_cap_reports_how_it_extended_itself() {
    // The δ = 1 gas of fig3 has a correlation time of seconds: 10 s asked
    // for, a cap of 15 s leaves a window of a few correlation times, short
    // of a verdict. The homogeneous gas (a correlation time of tens of ms)
    // asked for 0.4 s passes within a cap of 20 s.
    for (preset, t_end, cap, capped) in [
        ("fig3", 10.0, "15", true),
        ("homogeneous", 0.4, "20", false),
    ] {
        let t = t_end.to_string();
        let o = granular_gas(&[
            "run", "--preset", preset, "--t-end", &t, "--t-max", cap, "--json",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let e = &v["steady_state"];
        assert_eq!(e["requested_t_end_s"], t_end, "{e}");
        assert_eq!(e["capped"], capped, "{e}");
        assert_eq!(e["stationary"], !capped, "{e}");
        let to = e["extended_to_s"].as_f64().unwrap();
        assert_eq!(to, v["t_end"].as_f64().unwrap());
        if capped {
            assert_eq!(to, 15.0);
            assert_eq!(e["long_enough"], false, "{e}");
            assert!(stderr(&o).contains("--t-max"), "{}", stderr(&o));
        } else {
            assert!(to > t_end && to <= 20.0, "{e}");
            assert!(e["window_taus"].as_f64().unwrap() >= 50.0, "{e}");
        }
    }
}

#[test]
fn figures_refuses_more_runs_than_its_plan_can_hold_before_making_anything() {
    // 10⁹ runs per point once aborted on an allocation of the plan
    let dir = scratch("figures-runs");
    let out = dir.join("figs");
    for k in ["0", "1000000000"] {
        let o = granular_gas(&["figures", "--runs", k, "--out", out.to_str().unwrap()]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "--runs {k}: {err}");
        assert!(
            err.contains(&format!("(--runs) = {k}")) && err.contains("[1, 10000]"),
            "{err}"
        );
        assert!(!out.exists(), "--runs {k} made {}", out.display());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn figures_refuses_a_condensing_cap_outside_its_range_before_making_anything() {
    let dir = scratch("figures-condensing-cap");
    let out = dir.join("figs");
    for s in ["0", "-5", "NaN", "inf", "1e6"] {
        let o = granular_gas(&[
            "figures",
            "--condensing-cap",
            s,
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "--condensing-cap {s}: {err}");
        assert!(
            err.contains("(--condensing-cap) = ") && err.contains("[1, 100000] s"),
            "{err}"
        );
        assert!(!out.exists(), "--condensing-cap {s} made {}", out.display());
    }
    let _ = std::fs::remove_dir_all(&dir);
}
