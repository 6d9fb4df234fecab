//! From a state of the gas to a picture: which colour each disk gets in
//! each colour mode, the legend that explains it, and the finished snapshot
//! image (renderer + legend strip). Shared by the `snapshot` command and
//! the interactive app; the renderer itself never sees physics.

use image::RgbaImage;

use crate::analysis::structure::local_hexatic_order;
use crate::experiment::run::FinalState;
use crate::render::color::{Palette, viridis};
use crate::render::overlay::{self, Legend};
use crate::render::{DiskRenderer, Gpu, RenderError, Rgba, Scene, View};

/// How disks are coloured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ColorMode {
    /// One colour for all (dark disks on white, like the paper's Fig. 1).
    #[default]
    Uniform,
    /// Speed `|v|` over the rms speed, on the viridis map from 0 to 2.5.
    Speed,
    /// Local hexatic order `q6` (0 gas, 1 perfect triangular crystal): shows
    /// the crystalline clusters, their domain boundaries and vacancies.
    Structure,
}

/// Speeds above this many rms speeds get the top colour.
pub const SPEED_SCALE_MAX: f64 = 2.5;

/// What the colours of a mode mean.
#[derive(Clone, Debug, PartialEq)]
pub struct ColorScale {
    /// Quantity and unit.
    pub title: String,
    /// Value at the bottom of the map.
    pub lo: f64,
    /// Value at the top.
    pub hi: f64,
    /// What else a reader needs (the unit of the scale), for the caption.
    pub note: Option<String>,
}

/// Colours of the disks of `state` in `mode`, and the scale they follow
/// (none in the uniform mode).
pub fn disk_colors(
    state: &FinalState,
    mode: ColorMode,
    palette: &Palette,
) -> (Vec<Rgba>, Option<ColorScale>) {
    match mode {
        ColorMode::Uniform => (vec![palette.disk; state.positions.len()], None),
        ColorMode::Speed => {
            let n = state.velocities.len().max(1) as f64;
            let mean_v2 = state
                .velocities
                .iter()
                .map(|v| v[0] * v[0] + v[1] * v[1])
                .sum::<f64>()
                / n;
            let rms = mean_v2.sqrt();
            let colors = state
                .velocities
                .iter()
                .map(|v| {
                    let s = if rms > 0.0 {
                        v[0].hypot(v[1]) / rms
                    } else {
                        0.0
                    };
                    viridis(s / SPEED_SCALE_MAX)
                })
                .collect();
            (
                colors,
                Some(ColorScale {
                    title: "speed |v| / v_rms".into(),
                    lo: 0.0,
                    hi: SPEED_SCALE_MAX,
                    note: Some(format!("v_rms = {}", short(rms, "m/s"))),
                }),
            )
        }
        ColorMode::Structure => {
            let q6 = local_hexatic_order(&state.positions, state.side, 2.0 * state.radius);
            (
                q6.iter().map(|&q| viridis(q)).collect(),
                Some(ColorScale {
                    title: "hexatic order q6".into(),
                    lo: 0.0,
                    hi: 1.0,
                    note: None,
                }),
            )
        }
    }
}

/// `v` with three significant digits and its unit.
fn short(v: f64, unit: &str) -> String {
    format!("{v:.3e} {unit}")
}

/// The scene of `state` in `mode`.
pub fn scene(
    state: &FinalState,
    mode: ColorMode,
    palette: &Palette,
) -> (Scene, Option<ColorScale>) {
    let (colors, scale) = disk_colors(state, mode, palette);
    (
        Scene::new(
            state.side,
            state.radius,
            &state.positions,
            &colors,
            palette.background,
            palette.surround,
        ),
        scale,
    )
}

/// Height of the legend strip of a `size`-pixel snapshot.
pub fn strip_height(size: u32) -> u32 {
    (size / 8).max(48)
}

/// A square snapshot of `size × size` pixels: the whole box, and in the
/// coloured modes a strip below it with `caption` and the colour bar.
pub fn snapshot(
    gpu: &Gpu,
    state: &FinalState,
    mode: ColorMode,
    palette: &Palette,
    size: u32,
    caption: &str,
) -> Result<RgbaImage, RenderError> {
    let (scene, scale) = scene(state, mode, palette);
    let mut renderer = DiskRenderer::new(&gpu.device, crate::render::headless::OFFSCREEN_FORMAT);
    let view = View::default();
    let Some(scale) = scale else {
        return gpu.render(&mut renderer, &scene, &view, size, size);
    };
    let strip = strip_height(size).min(size / 2);
    let top = gpu.render(&mut renderer, &scene, &view, size, size - strip)?;
    let mut img = RgbaImage::new(size, size);
    image::imageops::replace(&mut img, &top, 0, 0);
    let caption = match &scale.note {
        Some(note) => format!("{caption}, {note}"),
        None => caption.to_string(),
    };
    let legend = Legend {
        title: scale.title,
        lo: scale.lo,
        hi: scale.hi,
        colormap: &viridis,
    };
    overlay::draw_strip(
        &mut img,
        size - strip,
        &caption,
        Some(&legend),
        palette.background,
        palette.ink,
    );
    Ok(img)
}
