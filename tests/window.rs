//! The real window, under a virtual X server (Xvfb): the app started as
//! `granular-gas --frames N --screenshot FILE` draws N frames, saves what
//! the window showed and exits 0. Needs `Xvfb` (Debian package `xvfb`,
//! which `tests/run.sh` installs); without it the test fails and says so.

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

fn scratch(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("granular-gas-window-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_window_draws_disks_and_panel_applies_a_live_change_and_saves_a_screenshot() {
    let x = xvfb();
    let dir = scratch("shot");
    let shot = dir.join("window.png");
    let out = Command::new(env!("CARGO_BIN_EXE_granular-gas"))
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
        .env("DISPLAY", &x.display)
        .env_remove("WAYLAND_DISPLAY")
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
