//! `granular-gas [flags]` with no subcommand: the interactive window, or a
//! headless snapshot where no window can be opened.

use std::path::PathBuf;

use clap::Args;

use super::snapshot::ColorArg;
use super::{Failure, SimArgs};
use crate::app::window::{WindowError, WindowOptions, run_window};
use crate::experiment::files;
use crate::physics::Preset;
use crate::physics::live::{LiveField, LiveParameter};
use crate::picture::{self, ColorMode};
use crate::render::Gpu;
use crate::render::color::Palette;

/// Flags of the interactive window.
#[derive(Args, Debug, Default)]
pub struct GuiArgs {
    #[command(flatten)]
    sim: SimArgs,
    /// Draw this many frames, then close (for scripts and tests)
    #[arg(long, value_name = "N")]
    frames: Option<u64>,
    /// Pause every side at exactly this simulated time, s (its distribution and fit remade there), and close at the first frame that shows it (for scripts and pictures whose captions give the time)
    #[arg(long, value_name = "SECONDS")]
    until: Option<f64>,
    /// With --frames or --until: save what the window showed in its last frame as this PNG
    #[arg(long, value_name = "FILE.png")]
    screenshot: Option<PathBuf>,
    /// Change a live parameter at the third frame as its slider would: r=VALUE, delta=VALUE or h_dr=VALUE (repeatable)
    #[arg(long, value_name = "NAME=VALUE")]
    live: Vec<String>,
    /// Colour mode to start with
    #[arg(long, value_enum)]
    color: Option<ColorArg>,
    /// Large interface scale (for a classroom)
    #[arg(long)]
    large: bool,
    /// Projector colours: light background, high contrast
    #[arg(long)]
    projector: bool,
    /// Start in fullscreen
    #[arg(long)]
    fullscreen: bool,
    /// Compare view: run this preset beside the first scene, each on its own thread (`same` for the first scene under the other driving: δ = 0 against δ = 1)
    #[arg(long, value_name = "PRESET")]
    compare: Option<String>,
    /// Record the gas view as an animated GIF, written when the window closes (FILE.gif.part until then)
    #[arg(long, value_name = "FILE.gif")]
    record: Option<PathBuf>,
    /// Simulated seconds per wall second: 0.1, 0.3, 1, 3 or 10 [default: as fast as possible]
    #[arg(long, value_name = "X")]
    speed: Option<f64>,
    /// Start with the temperature plot on a log axis (the "log T" box), for a gas that cools by decades
    #[arg(long = "log-t")]
    log_t: bool,
    /// Frames per second of wall time the recording keeps, 0.1 to 50
    #[arg(long, value_name = "FPS", default_value_t = 10.0)]
    record_fps: f64,
}

/// File the no-display fallback writes.
pub const FALLBACK_SNAPSHOT: &str = "granular-gas-snapshot.png";

fn parse_live(items: &[String]) -> Result<Vec<(LiveField, f64)>, Failure> {
    items
        .iter()
        .map(|item| {
            let (name, value) = item.split_once('=').ok_or_else(|| {
                Failure::Input(format!("--live {item:?}: expected NAME=VALUE, e.g. r=0.8"))
            })?;
            let v: f64 = value.trim().parse().map_err(|_| {
                Failure::Input(format!("--live {item:?}: {value:?} is not a number"))
            })?;
            let live = LiveParameter::find(name.trim()).ok_or_else(|| {
                Failure::Input(format!(
                    "--live {:?}: the live parameters are {}",
                    name.trim(),
                    LiveParameter::names().join(", ")
                ))
            })?;
            live.check(v)
                .map_err(|e| Failure::Input(format!("--live {}={v}: {e}", live.name)))?;
            Ok((live.field, v))
        })
        .collect()
}

/// Leaves one core to the simulation thread where the window is drawn by
/// Mesa's software rasteriser (llvmpipe), which otherwise starts a drawing
/// thread per core: on two cores its two threads halve the simulation's
/// speed for no faster frames (docs/performance.md). Sets `LP_NUM_THREADS`
/// to the cores less one, unless it is set already; other drivers ignore
/// it.
fn share_cores_with_the_simulation() {
    if std::env::var_os("LP_NUM_THREADS").is_none() {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        // SAFETY: called before the window and the simulation thread
        // exist, while this process has no other thread that could read
        // the environment.
        unsafe { std::env::set_var("LP_NUM_THREADS", (cores - 1).to_string()) };
    }
}

/// The scene the window starts with when no preset is named: the paper's
/// Fig. 3 gas (N = 1089, δ = 1, r = 0.9), which shows clustering within
/// seconds.
pub const DEFAULT_PRESET: &str = "fig3";

pub fn gui(a: &GuiArgs) -> Result<(), Failure> {
    let mut sim = a.sim.clone();
    if sim.preset.is_none() {
        sim.preset = Some(DEFAULT_PRESET.into());
    }
    let params = sim.params().map_err(|e| Failure::Input(e.to_string()))?;
    params
        .validate()
        .map_err(|e| Failure::Input(format!("invalid parameter: {e}")))?;
    if let Some(p) = &a.screenshot {
        if a.frames.is_none() && a.until.is_none() {
            return Err(Failure::Input(format!(
                "--screenshot {}: say when to take it, with --frames N or --until SECONDS",
                p.display()
            )));
        }
        files::check_writable(p)?;
    }
    if let Some(t) = a.until
        && !(t.is_finite() && t > 0.0 && t <= 1e6)
    {
        return Err(Failure::Input(format!(
            "--until {t}: simulated seconds in (0, 1e6]"
        )));
    }
    if a.frames == Some(0) {
        return Err(Failure::Input(
            "--frames = 0: draw at least one frame".into(),
        ));
    }
    let live = parse_live(&a.live)?;
    let compare = match a.compare.as_deref() {
        None => None,
        Some("same") => Some((crate::app::ui::contrast(&params), None)),
        Some(name) => {
            let preset = Preset::find(name).ok_or_else(|| {
                Failure::Input(format!(
                    "--compare {name:?}: not a preset; the presets are {} (or `same`)",
                    Preset::names().join(", ")
                ))
            })?;
            Some((preset.params(), Some(preset.name.to_string())))
        }
    };
    if let Some(p) = &a.record {
        if p.extension().and_then(|e| e.to_str()) != Some("gif") {
            return Err(Failure::Input(format!(
                "--record {}: the recording is an animated GIF, name it FILE.gif",
                p.display()
            )));
        }
        files::check_writable(p)?;
    }
    if let Some(x) = a.speed
        && crate::app::ui::speed_choice(x).is_none()
    {
        return Err(Failure::Input(format!(
            "--speed {x}: simulated seconds per wall second, one of 0.1, 0.3, 1, 3 and 10 (leave it out for as fast as possible)"
        )));
    }
    crate::app::recorder::check_rate(a.record_fps)
        .map_err(|e| Failure::Input(format!("--record-fps: {e}")))?;
    let color_mode: ColorMode = a.color.map_or(ColorMode::Uniform, Into::into);
    let options = WindowOptions {
        params: params.clone(),
        preset: sim.preset.clone(),
        frames: a.frames,
        until: a.until,
        screenshot: a.screenshot.clone(),
        live,
        large: a.large,
        projector: a.projector,
        fullscreen: a.fullscreen,
        color_mode,
        compare,
        record: a.record.clone(),
        record_fps: a.record_fps,
        speed: a.speed,
        log_temperature: a.log_t,
    };
    share_cores_with_the_simulation();
    match run_window(options) {
        Ok(report) => {
            if a.frames.is_some() || a.until.is_some() {
                println!(
                    "{}",
                    serde_json::to_string(&report).expect("report serialises")
                );
            }
            Ok(())
        }
        Err(WindowError::NoDisplay(why)) => {
            // winit says "os error at FILE:LINE: message"; keep the message
            let why = why
                .rsplit(": ")
                .next()
                .unwrap_or(&why)
                .trim_end_matches('.');
            // what only a window can make is refused, not dropped
            let needs_window: Vec<&str> = [
                (a.record.is_some(), "--record"),
                (a.screenshot.is_some(), "--screenshot"),
                (a.compare.is_some(), "--compare"),
            ]
            .into_iter()
            .filter_map(|(given, flag)| given.then_some(flag))
            .collect();
            if !needs_window.is_empty() {
                let verb = if needs_window.len() == 1 {
                    "needs"
                } else {
                    "need"
                };
                return Err(Failure::Input(format!(
                    "no display ({why}): {} {verb} the window; run under a virtual display \
                     (xvfb-run granular-gas ...) or use `granular-gas snapshot`",
                    needs_window.join(", ")
                )));
            }
            eprintln!("no display ({why}): rendering a headless snapshot instead");
            let out = super::progress::run_with_progress(&params)?;
            let gpu = Gpu::headless().map_err(|e| Failure::Input(e.to_string()))?;
            let palette = if a.projector {
                Palette::PROJECTOR
            } else {
                Palette::PAPER
            };
            let caption = format!(
                "N = {}, ν = {}, r = {}, δ = {}, H_dr = {} 1/s, t = {} s",
                params.n, params.nu, params.r, params.delta, params.h_dr, params.t_end
            );
            let img =
                picture::snapshot(&gpu, &out.final_state, color_mode, &palette, 1024, &caption)
                    .map_err(|e| Failure::Input(e.to_string()))?;
            let path = PathBuf::from(FALLBACK_SNAPSHOT);
            files::write_png(&path, &img.into())?;
            let shown = std::path::absolute(&path).unwrap_or(path);
            eprintln!(
                "wrote {}; for more pictures use `granular-gas snapshot --preset NAME --out FILE.png`",
                shown.display()
            );
            Ok(())
        }
        Err(e) => Err(Failure::Input(e.to_string())),
    }
}
