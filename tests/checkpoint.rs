//! Checkpoints and trajectories: an interrupted and resumed run is the same
//! run bit for bit; bad checkpoints are refused and change nothing; a
//! trajectory, even of a killed run, is read by ASE (a reader we did not
//! write).

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::preset;
use granular_gas::experiment::checkpoint;
use granular_gas::experiment::run::{RunOutput, RunState};
use granular_gas::physics::Params;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("granular-gas-ckpt-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn finish_without_clock(state: RunState) -> RunOutput {
    let mut out = state.finish();
    let r = &mut out.report;
    (r.wall_s, r.engine_wall_s, r.analysis_wall_s) = (0.0, 0.0, 0.0);
    (r.collisions_per_s, r.engine_collisions_per_s) = (0.0, 0.0);
    out
}

#[test]
fn a_run_resumed_from_a_checkpoint_is_the_same_run_bit_for_bit() {
    // driven (delta = 1, 133 kicks per second): hundreds of kicks between
    // the checkpoint and the end
    let p = Params {
        t_end: 6.0,
        ..preset("fig3")
    };
    let mut whole = RunState::start(&p, &mut |_| {}).unwrap();
    while !whole.is_done() {
        whole.step().unwrap();
    }
    let mut first = RunState::start(&p, &mut |_| {}).unwrap();
    while first.time() < 2.5 {
        first.step().unwrap();
    }
    let kicks_at_checkpoint = first.sim.tallies().counts.kicks;
    let bytes = checkpoint::encode(&first);
    drop(first);
    let mut resumed = checkpoint::decode(&bytes, Path::new("memory")).unwrap();
    while !resumed.is_done() {
        resumed.step().unwrap();
    }
    assert!(resumed.sim.tallies().counts.kicks > kicks_at_checkpoint + 400);
    let a = finish_without_clock(whole);
    let b = finish_without_clock(resumed);
    assert_eq!(a.final_state, b.final_state);
    assert_eq!(a.trace, b.trace);
    assert_eq!(a.histogram, b.histogram);
    assert_eq!(
        serde_json::to_string(&a.report).unwrap(),
        serde_json::to_string(&b.report).unwrap()
    );
}

fn granular_gas(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_granular-gas"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The JSON report without its clock readings.
fn report(o: &Output) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&o.stderr)));
    for key in [
        "wall_s",
        "engine_wall_s",
        "analysis_wall_s",
        "collisions_per_s",
        "engine_collisions_per_s",
    ] {
        v[key] = 0.into();
    }
    v
}

#[test]
fn a_killed_run_resumes_to_the_same_result_and_trajectory() {
    let dir = scratch("kill");
    let (ckpt, full_dump, resumed_dump) = (
        dir.join("run.ckpt"),
        dir.join("full.csv"),
        dir.join("resumed.csv"),
    );
    let (full_xyz, xyz) = (dir.join("full.xyz"), dir.join("run.xyz"));
    let base = ["run", "--preset", "fig3", "--t-end", "30", "--json"];

    let full = granular_gas(
        &[
            &base[..],
            &[
                "--dump",
                s(&full_dump),
                "--trajectory",
                s(&full_xyz),
                "--every",
                "0.5",
            ],
        ]
        .concat(),
    );
    assert!(
        full.status.success(),
        "{}",
        String::from_utf8_lossy(&full.stderr)
    );

    // an older file at the trajectory's name stays as it is until the
    // new trajectory is whole
    let older = b"an older trajectory, kept until the new one is complete\n";
    std::fs::write(&xyz, older).unwrap();
    // the same run, killed (SIGKILL) once its first checkpoint is on disk
    let mut child = Command::new(env!("CARGO_BIN_EXE_granular-gas"))
        .args(base)
        .args(["--checkpoint", s(&ckpt), "--checkpoint-every", "5"])
        .args(["--trajectory", s(&xyz), "--every", "0.5"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while !ckpt.exists() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(2));
    }
    let _ = child.kill();
    let status = child.wait().unwrap();
    assert!(ckpt.exists(), "no checkpoint appeared");
    assert!(!status.success(), "the run ended before it could be killed");
    // what the killed run left is a readable trajectory of whole frames,
    // beside the older file, which is untouched
    let part = granular_gas::experiment::trajectory::part_path(&xyz);
    granular_gas::experiment::trajectory::read_frame(&part, None).expect("whole frames");
    assert_eq!(std::fs::read(&xyz).unwrap(), older);

    let resumed = granular_gas(&[
        "run",
        "--resume",
        s(&ckpt),
        "--json",
        "--dump",
        s(&resumed_dump),
        "--trajectory",
        s(&xyz),
        "--every",
        "0.5",
    ]);
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    assert_eq!(
        std::fs::read(&full_dump).unwrap(),
        std::fs::read(&resumed_dump).unwrap()
    );
    assert_eq!(report(&full), report(&resumed));
    assert_eq!(
        std::fs::read(&full_xyz).unwrap(),
        std::fs::read(&xyz).unwrap()
    );
    assert!(!part.exists(), "the .part file is left over");
}

#[test]
fn bad_checkpoints_and_contradicting_flags_are_refused_and_change_nothing() {
    let dir = scratch("bad");
    let ckpt = dir.join("good.ckpt");
    let o = granular_gas(&[
        "run",
        "--preset",
        "fig3",
        "--t-end",
        "2",
        "--checkpoint",
        s(&ckpt),
        "--checkpoint-every",
        "1",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let good = std::fs::read(&ckpt).unwrap();
    let dump = dir.join("out.csv");

    let mut version = good.clone();
    version[8..12].copy_from_slice(&99u32.to_le_bytes());
    // forged: decoded, changed, encoded again with a right checksum
    let forged = |change: &dyn Fn(&mut RunState)| {
        let mut state = checkpoint::decode(&good, Path::new("good")).unwrap();
        change(&mut state);
        checkpoint::encode(&state)
    };
    let restitution = forged(&|st| st.params.r = 1.5);
    let runaway = forged(&|st| st.params.delta = 2.0);
    let fewer = forged(&|st| st.params.n = 1000);
    let mut corrupt = good.clone();
    let k = good.len() / 2;
    corrupt[k] ^= 0x40;
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("version.ckpt", version, "format version 99"),
        (
            "truncated.ckpt",
            good[..good.len() / 3].to_vec(),
            "truncated",
        ),
        ("corrupt.ckpt", corrupt, "corrupted"),
        (
            "restitution.ckpt",
            restitution,
            "not one a run makes: its parameters: restitution r (--r) = 1.5 is outside",
        ),
        ("runaway.ckpt", runaway, "delta = 2 is at or above 3/2"),
        ("fewer.ckpt", fewer, "is not the one of its parameters"),
        (
            "other.ckpt",
            b"x,y,vx,vy\n1,2,3,4\n".to_vec(),
            "not a granular-gas checkpoint",
        ),
    ];
    for (name, bytes, message) in cases {
        let path = dir.join(name);
        std::fs::write(&path, &bytes).unwrap();
        let o = granular_gas(&["run", "--resume", s(&path), "--dump", s(&dump)]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(message), "{name}: {err}");
        assert!(!dump.exists(), "{name}: wrote output");
        assert_eq!(std::fs::read(&path).unwrap(), bytes, "{name}: file changed");
    }
    let o = granular_gas(&[
        "run",
        "--resume",
        s(&ckpt),
        "--r",
        "0.5",
        "--dump",
        s(&dump),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--r 0.5") && err.contains("0.9"), "{err}");
    assert!(!dump.exists());
    assert_eq!(std::fs::read(&ckpt).unwrap(), good);
    // a --trajectory the resumed run must not go on with is refused, left
    // whole, and no output or .part file is made
    let refused = |trajectory: &Path, said: &[&str]| {
        let before = std::fs::read(trajectory).unwrap();
        let o = granular_gas(&[
            "run",
            "--resume",
            s(&ckpt),
            "--trajectory",
            s(trajectory),
            "--every",
            "0.5",
            "--dump",
            s(&dump),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        for words in said {
            assert!(err.contains(words), "{words:?} not in {err}");
        }
        assert_eq!(
            std::fs::read(trajectory).unwrap(),
            before,
            "the file was changed"
        );
        assert!(!granular_gas::experiment::trajectory::part_path(trajectory).exists());
        assert!(!dump.exists());
    };
    // some other text
    let notes = dir.join("notes.txt");
    std::fs::write(&notes, b"my notes on the run\nnothing here is a frame\n").unwrap();
    refused(&notes, &["notes.txt", "no extended-XYZ frame"]);
    // a trajectory of another gas
    let other = dir.join("other.xyz");
    let o = granular_gas(&[
        "run",
        "--n",
        "100",
        "--t-end",
        "1",
        "--trajectory",
        s(&other),
        "--every",
        "0.5",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    refused(&other, &["holds 100 disks", "not this run's trajectory"]);
    // the same preset and overrides as the checkpoint's run: no contradiction
    let o = granular_gas(&[
        "run",
        "--resume",
        s(&ckpt),
        "--preset",
        "fig3",
        "--t-end",
        "2",
        "--dump",
        s(&dump),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = granular_gas(&["run", "--resume", s(&dir.join("absent.ckpt"))]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn ase_reads_the_trajectory_with_positions_velocities_box_and_times() {
    let dir = scratch("ase");
    let (xyz, dump) = (dir.join("t.xyz"), dir.join("last.csv"));
    let o = granular_gas(&[
        "run",
        "--preset",
        "fig3",
        "--n",
        "100",
        "--t-end",
        "2",
        "--trajectory",
        s(&xyz),
        "--every",
        "0.5",
        "--dump",
        s(&dump),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let last = granular_gas::experiment::files::read_dump(&dump).unwrap();
    let script = r#"
import sys, json
try:
    from ase.io import read
except ImportError:
    sys.exit("ASE is missing: tests/run.sh installs it into target/python")
frames = read(sys.argv[1], index=":")
a = frames[-1]
v = a.arrays["velo"] if "velo" in a.arrays else a.get_velocities()
print(json.dumps({
    "frames": len(frames),
    "times": [f.info["Time"] for f in frames],
    "cell": a.cell.array.tolist(),
    "pbc": [bool(p) for p in a.pbc],
    "pos": a.positions[:, :2].tolist(),
    "velo": v[:, :2].tolist(),
    "id": a.arrays["id"].tolist(),
    "radius": a.arrays["radius"].tolist(),
    "temperature": a.info["temperature"],
}))
"#;
    // tests/run.sh installs ASE into the project-local target/python.
    let out = common::python3()
        .args(["-c", script, s(&xyz)])
        .output()
        .expect("python3 runs");
    assert!(
        out.status.success(),
        "ASE could not read the trajectory: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["frames"], 5);
    let times: Vec<f64> = v["times"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_f64().unwrap())
        .collect();
    assert_eq!(times, vec![0.0, 0.5, 1.0, 1.5, 2.0]);
    assert_eq!(v["pbc"], serde_json::json!([true, true, false]));
    assert_eq!(v["cell"][0][0].as_f64().unwrap(), last.side);
    assert_eq!(v["cell"][1][1].as_f64().unwrap(), last.side);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-15_f64.max(1e-12 * b.abs());
    for (i, (p, w)) in last.positions.iter().zip(&last.velocities).enumerate() {
        assert_eq!(v["id"][i], i);
        for c in 0..2 {
            assert!(
                close(v["pos"][i][c].as_f64().unwrap(), p[c]),
                "disk {i} pos"
            );
            assert!(
                close(v["velo"][i][c].as_f64().unwrap(), w[c]),
                "disk {i} velo"
            );
        }
        assert_eq!(v["radius"][i].as_f64().unwrap(), last.radius);
    }
    assert!(v["temperature"].as_f64().unwrap() > 0.0);
}

#[test]
fn a_run_that_extends_itself_is_the_fixed_run_of_its_final_length() {
    // The fig3 gas (δ = 1) asked for 10 s fails its test at 10 s (its
    // correlation time is seconds) and extends itself in chunks; the gas
    // it ends with is the one a run planned at that length from the start
    // ends with, sample for sample, and so are its averages.
    let asked = Params {
        t_end: 10.0,
        t_max: Some(400.0),
        ..preset("fig3")
    };
    let mut extended = RunState::start(&asked, &mut |_| {}).unwrap();
    extended.drive(&mut [], &mut |_| {}).unwrap();
    let a = finish_without_clock(extended);
    let e = a.report.steady_state.expect("a steady-state run");
    let to = e
        .extended_to_s
        .expect("an extending run says where it ended");
    assert_eq!(e.requested_t_end_s, Some(10.0));
    assert!(
        to > 10.0,
        "the 10 s window of the δ = 1 gas is too short: {e:?}"
    );
    assert!(e.stationary || e.capped, "{e:?}");
    assert!(!(e.stationary && e.capped), "{e:?}");
    if e.stationary {
        assert!(e.window_taus >= 50.0, "{e:?}");
    }
    let fixed = Params {
        t_end: to,
        sample: Some(asked.t_end / 1000.0),
        transient: Some(a.report.params.transient.unwrap()),
        ..preset("fig3")
    };
    let mut whole = RunState::start(&fixed, &mut |_| {}).unwrap();
    whole.drive(&mut [], &mut |_| {}).unwrap();
    let b = finish_without_clock(whole);
    assert!(a.final_state == b.final_state, "the final states differ");
    // the same rows, but for the crystalline fraction, which the extending
    // run also measured at the end it was first planned for
    let without_structure = |o: &RunOutput| {
        o.trace
            .iter()
            .map(|r| (r.t, r.temperature, r.collisions, r.t_mf_ode, r.t_interval))
            .collect::<Vec<_>>()
    };
    assert_eq!(a.trace.len(), b.trace.len());
    assert!(
        without_structure(&a) == without_structure(&b),
        "the traces differ"
    );
    assert!(a.histogram == b.histogram, "the histograms differ");
    assert_eq!(a.report.t_eq, b.report.t_eq);
    assert_eq!(
        a.report.steady_state.map(|e| e.stationary),
        Some(e.stationary)
    );
}

#[test]
fn a_checkpoint_of_a_run_that_extended_itself_resumes_with_the_flags_it_was_asked_with() {
    // the fig3 gas asked for 10 s extends itself; its checkpoints hold the
    // t_end it reached, and resuming with the flags first given (--t-end
    // 10) is not a contradiction
    let dir = scratch("extended");
    let ck = dir.join("run.ckpt");
    let flags = [
        "--preset", "fig3", "--t-end", "10", "--t-max", "400", "--json",
    ];
    let mut first = vec!["run", "--checkpoint", s(&ck), "--checkpoint-every", "5"];
    first.extend_from_slice(&flags);
    let a = granular_gas(&first);
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    let ra = report(&a);
    assert!(ra["t_end"].as_f64().unwrap() > 10.0, "{ra}");
    let mut again = vec!["run", "--resume", s(&ck)];
    again.extend_from_slice(&flags);
    let b = granular_gas(&again);
    assert!(b.status.success(), "{}", String::from_utf8_lossy(&b.stderr));
    let rb = report(&b);
    assert_eq!(ra["t_end"], rb["t_end"]);
    assert_eq!(ra["t_eq"], rb["t_eq"]);
}
