//! `granular-gas snapshot` as a user meets it: the PNG it writes, and clean
//! failures that leave no partial file.

use std::path::PathBuf;
use std::process::{Command, Output};

fn granular_gas(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_granular-gas"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("granular-gas-snap-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn snapshot_writes_a_png_of_the_requested_size_from_a_run_and_from_a_dump() {
    let dir = scratch("ok");
    let png = dir.join("fig3.png");
    let dump = dir.join("state.csv");
    let o = granular_gas(&[
        "run",
        "--preset",
        "fig3",
        "--t-end",
        "1",
        "--dump",
        dump.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", err(&o));
    for color in ["uniform", "speed", "structure"] {
        let o = granular_gas(&[
            "snapshot",
            "--from",
            dump.to_str().unwrap(),
            "--out",
            png.to_str().unwrap(),
            "--size",
            "320",
            "--color",
            color,
        ]);
        assert!(o.status.success(), "{color}: {}", err(&o));
        assert!(
            err(&o).contains("rendering on"),
            "names the adapter: {}",
            err(&o)
        );
        let img = image::open(&png).unwrap();
        assert_eq!((img.width(), img.height()), (320, 320));
        assert_eq!(
            image::ImageFormat::from_path(&png).unwrap(),
            image::ImageFormat::Png
        );
    }
    // simulating directly: the same state as the dump, so the same picture
    let direct = dir.join("direct.png");
    let from_dump = dir.join("from-dump.png");
    for (args, out) in [
        (vec!["--preset", "fig3", "--t-end", "1"], &direct),
        (vec!["--from", dump.to_str().unwrap()], &from_dump),
    ] {
        let mut all = vec!["snapshot", "--size", "200", "--out", out.to_str().unwrap()];
        all.extend(args);
        let o = granular_gas(&all);
        assert!(o.status.success(), "{}", err(&o));
    }
    let a = image::open(&direct).unwrap().to_rgba8();
    let b = image::open(&from_dump).unwrap().to_rgba8();
    let differing = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
    // The dump stores positions in decimal with full round-trip precision.
    assert_eq!(differing, 0);
}

#[test]
fn bad_outputs_and_inputs_fail_cleanly_and_leave_nothing() {
    let dir = scratch("bad");
    let missing_dir = dir.join("nope").join("x.png");
    let o = granular_gas(&[
        "snapshot",
        "--preset",
        "fig3",
        "--out",
        missing_dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("nope"), "{}", err(&o));

    let out = dir.join("x.png");
    let o = granular_gas(&[
        "snapshot",
        "--from",
        dir.join("absent.csv").to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("absent.csv"), "{}", err(&o));
    assert!(!out.exists());

    let garbage = dir.join("garbage.csv");
    std::fs::write(&garbage, "x,y,vx,vy\n1,2,three,4\n").unwrap();
    let o = granular_gas(&[
        "snapshot",
        "--from",
        garbage.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("garbage.csv"), "{}", err(&o));
    assert!(!out.exists());

    // dumps whose contents break a rule: each named with its line and value
    // (kept in a folder of their own)
    let inputs = scratch("bad-dumps");
    let header = "# box_side_m = 0.1\n# radius_m = 0.001\nx,y,vx,vy\n";
    for (name, text, message) in [
        (
            "outside.csv",
            format!("{header}0.05,0.05,0,0\n0.2,0.05,0,0\n"),
            "line 5: disk 1: position (0.2, 0.05) m is not in the box [0, 0.1] m",
        ),
        (
            "radius.csv",
            "# box_side_m = 0.1\n# radius_m = 0.2\nx,y,vx,vy\n0.05,0.05,0,0\n".to_string(),
            "radius 0.2 m is not in (0, half the box side",
        ),
        (
            "header.csv",
            "# box_side_m = ten\nx,y,vx,vy\n0.05,0.05,0,0\n".to_string(),
            "line 1: box_side_m = \"ten\" is not a number",
        ),
    ] {
        let path = inputs.join(name);
        std::fs::write(&path, &text).unwrap();
        let o = granular_gas(&[
            "snapshot",
            "--from",
            path.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", err(&o));
        assert!(err(&o).contains(message), "{name}: {}", err(&o));
        assert!(!out.exists());
    }
    // overlapping disks are drawn, and counted
    let overlapping = inputs.join("overlapping.csv");
    std::fs::write(
        &overlapping,
        format!("{header}0.05,0.05,0,0\n0.0505,0.05,0,0\n"),
    )
    .unwrap();
    let o = granular_gas(&[
        "snapshot",
        "--from",
        overlapping.to_str().unwrap(),
        "--size",
        "64",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", err(&o));
    assert!(err(&o).contains("1 pairs of disks overlap"), "{}", err(&o));
    std::fs::remove_file(&out).unwrap();

    let o = granular_gas(&[
        "snapshot",
        "--preset",
        "fig3",
        "--size",
        "0",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("--size"), "{}", err(&o));

    let o = granular_gas(&[
        "snapshot",
        "--preset",
        "fig3",
        "--r",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("[0, 1]"), "{}", err(&o));
    assert!(!out.exists());
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 1, "only garbage.csv: {left:?}");
}

#[test]
fn snapshot_renders_a_frame_of_a_trajectory() {
    let dir = scratch("xyz");
    let xyz = dir.join("t.xyz");
    let png = dir.join("f.png");
    let o = granular_gas(&[
        "run",
        "--preset",
        "fig3",
        "--t-end",
        "1",
        "--trajectory",
        xyz.to_str().unwrap(),
        "--every",
        "0.5",
    ]);
    assert!(o.status.success(), "{}", err(&o));
    let o = granular_gas(&[
        "snapshot",
        "--from",
        xyz.to_str().unwrap(),
        "--frame",
        "1",
        "--size",
        "200",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", err(&o));
    assert_eq!(image::open(&png).unwrap().width(), 200);
    let o = granular_gas(&[
        "snapshot",
        "--from",
        xyz.to_str().unwrap(),
        "--frame",
        "9",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(err(&o).contains("frames 0 to 2"), "{}", err(&o));
}

/// A frame whose box, radius, positions or disk count are not a gas is
/// refused with the file, the line and the value (exit 2), before any
/// cell list is sized from it, and no picture is written.
#[test]
fn a_damaged_trajectory_frame_is_refused_with_its_line_and_value() {
    let dir = scratch("damaged");
    let header = |side: &str, n: usize| {
        format!(
            "{n}\nLattice=\"{side} 0 0 0 {side} 0 0 0 0.002\" Properties=species:S:1:id:I:1:pos:R:3:velo:R:3:radius:R:1 Time=0\n"
        )
    };
    let disk = |x: &str, r: &str| format!("X 0 {x} 0.01 0 0.1 0 0 {r}\n");
    let cases = [
        ("radius0", header("0.1", 1) + &disk("0.01", "0"), "radius 0"),
        (
            "nanbox",
            header("nan", 1) + &disk("0.01", "0.001"),
            "box side NaN",
        ),
        (
            "nanpos",
            header("0.1", 1) + &disk("nan", "0.001"),
            "position NaN",
        ),
        (
            "count",
            header("0.1", 2) + &disk("0.01", "0.001"),
            "no complete extended-XYZ frame",
        ),
    ];
    for (name, text, says) in cases {
        let xyz = dir.join(format!("{name}.xyz"));
        std::fs::write(&xyz, text).unwrap();
        let png = dir.join(format!("{name}.png"));
        let o = granular_gas(&[
            "snapshot",
            "--from",
            xyz.to_str().unwrap(),
            "--color",
            "structure",
            "--out",
            png.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{name}: {}", err(&o));
        assert!(err(&o).contains(says), "{name}: {}", err(&o));
        assert!(
            err(&o).contains(&format!("{name}.xyz")),
            "{name}: {}",
            err(&o)
        );
        assert!(!png.exists(), "{name}: a picture was written");
    }
}

/// A trajectory damaged in its middle is refused with the line where the
/// reading stops; one torn last frame (what a killed run leaves) is not
/// damage: the frames before it are read.
#[test]
fn a_trajectory_damaged_in_the_middle_is_refused_a_torn_end_is_not() {
    let dir = scratch("middle");
    let xyz = dir.join("t.xyz");
    let o = granular_gas(&[
        "run",
        "--preset",
        "fig3",
        "--n",
        "100",
        "--t-end",
        "1",
        "--trajectory",
        xyz.to_str().unwrap(),
        "--every",
        "0.25",
    ]);
    assert!(o.status.success(), "{}", err(&o));
    let text = std::fs::read_to_string(&xyz).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    // frames of 102 lines (count, comment, 100 disks): drop a disk of the
    // second frame
    assert_eq!(lines.len() % 102, 0, "{} lines", lines.len());
    let mut damaged: Vec<&str> = lines.clone();
    damaged.remove(102 + 2 + 50);
    let bad = dir.join("bad.xyz");
    std::fs::write(&bad, damaged.join("\n") + "\n").unwrap();
    let png = dir.join("a.png");
    let snapshot = |from: &std::path::Path, frame: &str| {
        granular_gas(&[
            "snapshot",
            "--from",
            from.to_str().unwrap(),
            "--frame",
            frame,
            "--out",
            png.to_str().unwrap(),
        ])
    };
    let o = snapshot(&bad, "0");
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(
        err(&o).contains("damaged") && err(&o).contains("bad.xyz, line"),
        "{}",
        err(&o)
    );
    assert!(!png.exists());
    // a torn end: the last frame cut in the middle of a line
    let torn = dir.join("torn.xyz");
    std::fs::write(&torn, &text[..text.len() - 500]).unwrap();
    let o = snapshot(&torn, "0");
    assert!(o.status.success(), "{}", err(&o));
}
