//! The real window, under a virtual X server (Xvfb): the app started as
//! `granular-gas --frames N --screenshot FILE` draws N frames, saves what
//! the window showed and exits 0. Needs `Xvfb` (Debian package `xvfb`,
//! which `tests/run.sh` installs); without it the test fails and says so.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

struct Xvfb {
    child: Child,
    display: String,
}

impl Drop for Xvfb {
    /// Asks the server to stop (SIGTERM), so that it removes its lock file
    /// and socket; a server killed outright leaves them behind. Kills it if
    /// it has not stopped within 5 s.
    fn drop(&mut self) {
        // SAFETY: kill(2) on our own child's pid, which it still is: the
        // child has not been waited for yet.
        unsafe {
            libc::kill(self.child.id() as libc::pid_t, libc::SIGTERM);
        }
        let deadline = Instant::now() + Duration::from_secs(5);
        while Instant::now() < deadline {
            if let Ok(Some(_)) = self.child.try_wait() {
                return;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Whether X display `n` can be taken: no lock file and no socket, or a
/// lock file naming a process that no longer runs (a server killed
/// outright leaves its lock file and socket behind), whose two files are
/// then removed, so that the new server's socket is known to be its own.
fn display_free(n: u32) -> bool {
    let (lock, socket) = (format!("/tmp/.X{n}-lock"), format!("/tmp/.X11-unix/X{n}"));
    match std::fs::read_to_string(&lock) {
        Ok(text) => {
            let dead = text
                .trim()
                .parse::<u32>()
                .is_ok_and(|pid| !Path::new(&format!("/proc/{pid}")).exists());
            if dead {
                let _ = std::fs::remove_file(&socket);
                let _ = std::fs::remove_file(&lock);
            }
            dead && !Path::new(&socket).exists() && !Path::new(&lock).exists()
        }
        Err(_) => !Path::new(&socket).exists(),
    }
}

/// Starts Xvfb on the first free display from :90 on.
fn xvfb() -> Xvfb {
    for n in 90..120 {
        if !display_free(n) {
            continue;
        }
        let mut child = Command::new("Xvfb")
            .args([
                &format!(":{n}"),
                "-screen",
                "0",
                "1280x800x24",
                "-nolisten",
                "tcp",
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap_or_else(|e| {
                panic!("cannot start Xvfb ({e}): tests/run.sh installs it (Debian package xvfb)")
            });
        let socket = format!("/tmp/.X11-unix/X{n}");
        let deadline = Instant::now() + Duration::from_secs(10);
        while Instant::now() < deadline {
            if Path::new(&socket).exists() {
                return Xvfb {
                    child,
                    display: format!(":{n}"),
                };
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        let _ = child.kill();
        let _ = child.wait();
        panic!("Xvfb :{n} did not start within 10 s");
    }
    panic!("no free X display between :90 and :119");
}

/// One window test at a time: each starts its own X server, and two
/// searching for a free display at once could pick the same one.
static ONE_WINDOW: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// The app, on the display of `x` (never Wayland).
fn app_on(x: &Xvfb) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_granular-gas"));
    c.env("DISPLAY", &x.display).env_remove("WAYLAND_DISPLAY");
    c
}

fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("granular-gas-window-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_window_draws_disks_and_panel_applies_a_live_change_and_saves_a_screenshot() {
    let _one = ONE_WINDOW.lock().unwrap_or_else(|e| e.into_inner());
    let x = xvfb();
    let dir = scratch("shot");
    let shot = dir.join("window.png");
    let out = app_on(&x)
        .args([
            "--preset",
            "fig3",
            "--frames",
            "40",
            "--screenshot",
            shot.to_str().unwrap(),
            "--live",
            "r=0.55",
            "--live",
            "delta=0.5",
        ])
        .output()
        .expect("the binary runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "exit {:?}: {stderr}", out.status);
    assert!(
        !stderr.contains("no display"),
        "fell back to headless: {stderr}"
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stdout)));
    assert_eq!(report["frames"], 40);
    // the live changes reached the engine itself
    assert_eq!(report["engine"]["restitution"], 0.55, "{report}");
    assert_eq!(report["engine"]["delta"], 0.5, "{report}");
    assert!(report["failure"].is_null(), "{report}");

    let img = image::open(&shot)
        .expect("the screenshot is a PNG")
        .to_rgb8();
    assert_eq!(img.dimensions(), (1280, 800));
    // The control panel: egui's dark panel on the left, with light text in it.
    let (mut panel, mut text) = (0, 0);
    for y in 0..700 {
        for x in 0..300 {
            let p = img.get_pixel(x, y).0;
            if p.iter().all(|&c| (15..=45).contains(&c)) {
                panel += 1;
            }
            if p.iter().all(|&c| c > 150) {
                text += 1;
            }
        }
    }
    assert!(panel > 300 * 700 / 2, "panel background: {panel} pixels");
    assert!(text > 2000, "panel text: {text} light pixels");
    // The gas: the box's white background with dark disks, in the middle.
    let (mut white, mut dark) = (0, 0);
    for y in 150..650 {
        for x in 450..850 {
            let p = img.get_pixel(x, y).0;
            if p.iter().all(|&c| c > 240) {
                white += 1;
            }
            if p.iter().all(|&c| c < 40) {
                dark += 1;
            }
        }
    }
    let area = 400 * 500;
    assert!(white > area / 5, "box background: {white} of {area}");
    assert!(dark > area / 10, "disks: {dark} of {area}");
}

/// White (box) and dark (disk) pixels in a rectangle of `img`.
fn box_and_disks(
    img: &image::RgbImage,
    x: std::ops::Range<u32>,
    y: std::ops::Range<u32>,
) -> (u32, u32) {
    let (mut white, mut dark) = (0, 0);
    for yy in y {
        for xx in x.clone() {
            let p = img.get_pixel(xx, yy).0;
            if p.iter().all(|&c| c > 240) {
                white += 1;
            }
            if p.iter().all(|&c| c < 40) {
                dark += 1;
            }
        }
    }
    (white, dark)
}

#[test]
fn the_compare_view_shows_two_gases_measures_their_clusters_and_records_a_gif() {
    let _one = ONE_WINDOW.lock().unwrap_or_else(|e| e.into_inner());
    let x = xvfb();
    let dir = scratch("compare");
    let (shot, gif) = (dir.join("compare.png"), dir.join("compare.gif"));
    let out = app_on(&x)
        .args(["--preset", "fig3", "--compare", "same", "--frames", "60"])
        .args(["--screenshot", shot.to_str().unwrap()])
        .args(["--record", gif.to_str().unwrap(), "--record-fps", "20"])
        .output()
        .expect("the binary runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "exit {:?}: {stderr}", out.status);
    let report: serde_json::Value = serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&out.stdout)));
    let sides = report["sides"].as_array().expect("a list of sides");
    assert_eq!(sides.len(), 2, "{report}");
    // fig3 (δ = 1) beside its contrast, the same gas driven homogeneously
    assert_eq!(sides[0]["engine"]["delta"], 1.0, "{report}");
    assert_eq!(sides[1]["engine"]["delta"], 0.0, "{report}");
    for s in sides {
        let f = s["crystalline_fraction"]
            .as_f64()
            .unwrap_or_else(|| panic!("no cluster measure: {s}"));
        assert!((0.0..=1.0).contains(&f), "{s}");
        assert!(s["failure"].is_null(), "{s}");
    }
    // the sides are kept at the same simulated time (within the moments
    // their last snapshots were taken)
    let (t0, t1) = (
        sides[0]["time"].as_f64().unwrap(),
        sides[1]["time"].as_f64().unwrap(),
    );
    assert!(
        t0 > 0.0 && (t0 - t1).abs() < 0.1 * t0.max(t1) + 0.5,
        "{t0} against {t1}"
    );

    // the screenshot: a box with disks in each half of the gas area
    let img = image::open(&shot)
        .expect("the screenshot is a PNG")
        .to_rgb8();
    for half in [340..620, 620..900] {
        let (white, dark) = box_and_disks(&img, half.clone(), 250..530);
        assert!(
            white > 20_000 && dark > 10_000,
            "{half:?}: {white} white, {dark} dark"
        );
    }

    // the recording: a looping GIF of both boxes, read by an independent
    // decoder (Pillow, which tests/run.sh installs with ASE) and by gif
    let recording = &report["recording"];
    let frames = recording["frames"].as_u64().expect("a recording");
    assert!(frames >= 2, "{recording}");
    assert!(
        !dir.join("compare.gif.part").exists(),
        "the partial file is gone"
    );
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut d = options
        .read_info(std::fs::File::open(&gif).unwrap())
        .unwrap();
    let (w, h) = (d.width() as u32, d.height() as u32);
    assert!(
        w > 2 * h - 20 && w < 2 * h + 20,
        "two square boxes side by side: {w} × {h}"
    );
    let mut decoded = 0;
    while let Some(f) = d.read_next_frame().unwrap() {
        let dark = f.buffer.chunks_exact(4).filter(|p| p[0] < 40).count();
        let white = f.buffer.chunks_exact(4).filter(|p| p[0] > 240).count();
        assert!(
            dark > 1000 && white > 1000,
            "frame {decoded}: {dark} dark, {white} white"
        );
        decoded += 1;
    }
    assert_eq!(decoded, frames);
    let pil = common::python3()
        .args([
            "-c",
            "import sys\ntry:\n    from PIL import Image\nexcept ImportError:\n    sys.exit('Pillow is missing: tests/run.sh installs it into target/python')\nim = Image.open(sys.argv[1])\nprint(im.format, im.n_frames, im.size[0], im.size[1], im.info.get('loop'))",
            gif.to_str().unwrap(),
        ])
        .output()
        .expect("python3 runs");
    assert!(
        pil.status.success(),
        "{}",
        String::from_utf8_lossy(&pil.stderr)
    );
    let said = String::from_utf8_lossy(&pil.stdout);
    assert_eq!(
        said.trim(),
        format!("GIF {frames} {w} {h} 0"),
        "Pillow read: {said}"
    );
}
