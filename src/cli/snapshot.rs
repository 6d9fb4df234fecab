//! `granular-gas snapshot`: a PNG picture of the gas, simulated now or read
//! from a state written by `run --dump`.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use super::{Failure, SimArgs};
use crate::experiment::files;
use crate::physics::engine::OVERLAP_TOLERANCE;
use crate::physics::state::OVERLAP_COUNT_LIMIT;
use crate::picture::{self, ColorMode};
use crate::render::Gpu;
use crate::render::color::Palette;

/// Colour modes on the command line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ColorArg {
    /// Dark disks on white, like the paper's Fig. 1
    Uniform,
    /// Speed over the rms speed, perceptual colormap with a legend
    Speed,
    /// Local hexatic order q6: crystalline clusters bright, gas dark
    Structure,
}

impl From<ColorArg> for ColorMode {
    fn from(c: ColorArg) -> Self {
        match c {
            ColorArg::Uniform => ColorMode::Uniform,
            ColorArg::Speed => ColorMode::Speed,
            ColorArg::Structure => ColorMode::Structure,
        }
    }
}

/// Colour profiles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum PaletteArg {
    /// White background, near-black disks
    Paper,
    /// Light background with a darker surround, high contrast, for projectors
    Projector,
}

/// Flags of `granular-gas snapshot`.
#[derive(Args, Debug)]
pub struct SnapshotArgs {
    #[command(flatten)]
    sim: SimArgs,
    /// The PNG file to write (with --all-frames: the folder, made if missing, for frame-00000.png, frame-00001.png, ...)
    #[arg(long, value_name = "FILE.png|DIR")]
    out: PathBuf,
    /// Render this state instead of simulating: a CSV written by `run --dump`,
    /// or an extended-XYZ trajectory written by `run --trajectory`
    #[arg(long, value_name = "FILE.csv|FILE.xyz")]
    from: Option<PathBuf>,
    /// With --from FILE.xyz: the frame to render, from 0 [default: the last complete one]
    #[arg(long, value_name = "K", requires = "from")]
    frame: Option<usize>,
    /// With --from FILE.xyz: render every complete frame, into the folder --out
    #[arg(long, requires = "from", conflicts_with = "frame")]
    all_frames: bool,
    /// Image side in pixels
    #[arg(long, value_name = "PIXELS", default_value_t = 1024)]
    size: u32,
    /// How disks are coloured
    #[arg(long, value_enum, default_value_t = ColorArg::Uniform)]
    color: ColorArg,
    /// Colour profile
    #[arg(long, value_enum, default_value_t = PaletteArg::Paper)]
    palette: PaletteArg,
}

/// Largest image side accepted (the GPU may allow less).
pub const MAX_SIZE: u32 = 16384;

pub fn snapshot(a: &SnapshotArgs) -> Result<(), Failure> {
    if !(16..=MAX_SIZE).contains(&a.size) {
        return Err(Failure::Input(format!(
            "image size (--size) = {} is outside the allowed range [16, {MAX_SIZE}] pixels",
            a.size
        )));
    }
    if a.all_frames {
        return all_frames(a);
    }
    files::check_writable(&a.out)?;
    let (state, caption) = match &a.from {
        Some(path) => {
            if a.sim != SimArgs::default() {
                return Err(Failure::Input(
                    "--from renders a saved state: simulation flags cannot be given with it".into(),
                ));
            }
            let is_xyz = path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("xyz") || e.eq_ignore_ascii_case("extxyz"));
            if a.frame.is_some() && !is_xyz {
                return Err(Failure::Input(
                    "--frame picks a frame of an .xyz trajectory; a CSV dump holds one state"
                        .into(),
                ));
            }
            let state = if is_xyz {
                crate::experiment::trajectory::read_frame(path, a.frame)?
            } else {
                files::read_dump(path)?
            };
            // drawn as they are, but said: a state the engine wrote has none
            let overlaps = state.overlapping_pairs(OVERLAP_TOLERANCE);
            if overlaps > 0 {
                let at_least = if overlaps >= OVERLAP_COUNT_LIMIT {
                    "at least "
                } else {
                    ""
                };
                eprintln!(
                    "warning: {}: {at_least}{overlaps} pairs of disks overlap by more than \
                     {OVERLAP_TOLERANCE:e} of a diameter (not a state the engine makes); \
                     drawn as they are",
                    path.display()
                );
            }
            let caption = format!(
                "{}: N = {}, t = {:.4} s",
                path.file_name()
                    .map_or_else(String::new, |n| n.to_string_lossy().into_owned()),
                state.positions.len(),
                state.time
            );
            (state, caption)
        }
        None => {
            let params = a.sim.params().map_err(|e| Failure::Input(e.to_string()))?;
            params
                .validate()
                .map_err(|e| Failure::Input(format!("invalid parameter: {e}")))?;
            let out = super::progress::run_with_progress(&params)?;
            let caption = picture::caption(&params, params.t_end);
            (out.final_state, caption)
        }
    };
    let gpu = Gpu::headless().map_err(|e| Failure::Input(e.to_string()))?;
    eprintln!("rendering on {}", gpu.adapter);
    let palette = a.palette.into();
    let img = picture::snapshot(&gpu, &state, a.color.into(), &palette, a.size, &caption)
        .map_err(|e| Failure::Input(e.to_string()))?;
    files::write_png(&a.out, &img.into())?;
    eprintln!(
        "wrote {} ({} × {} pixels, {} disks)",
        a.out.display(),
        a.size,
        a.size,
        state.positions.len()
    );
    Ok(())
}

impl From<PaletteArg> for Palette {
    fn from(p: PaletteArg) -> Self {
        match p {
            PaletteArg::Paper => Palette::PAPER,
            PaletteArg::Projector => Palette::PROJECTOR,
        }
    }
}

/// `snapshot --from FILE.xyz --all-frames --out DIR`: every complete frame
/// of the trajectory as `DIR/frame-KKKKK.png` (each file written whole),
/// on one GPU device.
fn all_frames(a: &SnapshotArgs) -> Result<(), Failure> {
    let path = a.from.as_ref().expect("clap requires --from");
    if a.sim != SimArgs::default() {
        return Err(Failure::Input(
            "--from renders a saved state: simulation flags cannot be given with it".into(),
        ));
    }
    if !path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("xyz") || e.eq_ignore_ascii_case("extxyz"))
    {
        return Err(Failure::Input(format!(
            "--all-frames renders the frames of an .xyz trajectory; {} is not one",
            path.display()
        )));
    }
    if !path.is_file() {
        return Err(Failure::Input(format!(
            "--from {}: no such file",
            path.display()
        )));
    }
    if a.out.exists() && !a.out.is_dir() {
        return Err(Failure::Input(format!(
            "--out {}: with --all-frames it names a folder, and this is a file",
            a.out.display()
        )));
    }
    std::fs::create_dir_all(&a.out)
        .map_err(|e| Failure::Input(format!("--out {}: {e}", a.out.display())))?;
    files::check_writable(&a.out.join("frame-00000.png"))?;
    let gpu = Gpu::headless().map_err(|e| Failure::Input(e.to_string()))?;
    eprintln!("rendering on {}", gpu.adapter);
    let palette: Palette = a.palette.into();
    let name = path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let count = crate::experiment::trajectory::each_frame(path, |k, count, state| {
        let caption = format!(
            "{name}, frame {k} of {count}: N = {}, t = {:.4} s",
            state.positions.len(),
            state.time
        );
        let img = picture::snapshot(&gpu, &state, a.color.into(), &palette, a.size, &caption)
            .map_err(|e| Failure::Input(e.to_string()))?;
        files::write_png(&a.out.join(format!("frame-{k:05}.png")), &img.into())?;
        Ok::<(), Failure>(())
    })?;
    eprintln!(
        "wrote {count} frames to {} ({} × {} pixels each)",
        a.out.display(),
        a.size,
        a.size
    );
    Ok(())
}
