//! From a state of the gas to a picture: which colour each disk gets in
//! each colour mode, the legend that explains it, and the finished snapshot
//! image (renderer + legend strip). Shared by the `snapshot` command and
//! the interactive app; the renderer itself never sees physics.

use image::RgbaImage;

use crate::analysis::structure::local_hexatic_order;
use crate::physics::GasState;
use crate::render::color::{Palette, viridis};
use crate::render::overlay::{self, ColorBar};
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

/// The number each disk is coloured by in `mode`: speed over the rms
/// speed, or local hexatic order q6; empty in the uniform mode. The first
/// half of the one colour path (the window's simulation thread computes it,
/// so that the window never runs an analysis).
pub fn color_values(state: &GasState, mode: ColorMode) -> Vec<f64> {
    match mode {
        ColorMode::Uniform => Vec::new(),
        ColorMode::Speed => {
            let rms = state.rms_speed();
            state
                .velocities
                .iter()
                .map(|v| {
                    if rms > 0.0 {
                        v[0].hypot(v[1]) / rms
                    } else {
                        0.0
                    }
                })
                .collect()
        }
        ColorMode::Structure => local_hexatic_order(&state.positions, state.side, state.diameter()),
    }
}

/// The colours of `n` disks in `mode` from their [`color_values`]: the
/// palette's disk colour in the uniform mode (or when the values do not
/// match the disks, as in the instant after a change of mode), else the
/// viridis map over the mode's scale. The second half of the colour path.
pub fn colors(values: &[f64], mode: ColorMode, n: usize, palette: &Palette) -> Vec<Rgba> {
    let scale_max = match mode {
        ColorMode::Speed => SPEED_SCALE_MAX,
        _ => 1.0,
    };
    if mode == ColorMode::Uniform || values.len() != n {
        vec![palette.disk; n]
    } else {
        values.iter().map(|&v| viridis(v / scale_max)).collect()
    }
}

/// What the colours of `mode` mean for `state` (none in the uniform mode).
pub fn color_scale(state: &GasState, mode: ColorMode) -> Option<ColorScale> {
    match mode {
        ColorMode::Uniform => None,
        ColorMode::Speed => Some(ColorScale {
            title: "speed |v| / v_rms".into(),
            lo: 0.0,
            hi: SPEED_SCALE_MAX,
            note: Some(format!("v_rms = {}", short(state.rms_speed(), "m/s"))),
        }),
        ColorMode::Structure => Some(ColorScale {
            title: "hexatic order q6".into(),
            lo: 0.0,
            hi: 1.0,
            note: None,
        }),
    }
}

/// `v` with three significant digits and its unit.
fn short(v: f64, unit: &str) -> String {
    format!("{v:.3e} {unit}")
}

/// The scene of `state` coloured by its [`color_values`] `values` in
/// `mode`: what the window and the snapshot command both draw.
pub fn scene(state: &GasState, values: &[f64], mode: ColorMode, palette: &Palette) -> Scene {
    Scene::new(
        state.side,
        state.radius,
        &state.positions,
        &colors(values, mode, state.len(), palette),
        palette.background,
        palette.surround,
    )
}

/// The caption of a simulated gas of `params` at time `t`, s (the
/// `snapshot` command's and the Python module's).
pub fn caption(params: &crate::physics::Params, t: f64) -> String {
    format!(
        "N = {}, ν = {}, r = {}, δ = {}, H_dr = {} 1/s, t = {t} s",
        params.n, params.nu, params.r, params.delta, params.h_dr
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
    state: &GasState,
    mode: ColorMode,
    palette: &Palette,
    size: u32,
    caption: &str,
) -> Result<RgbaImage, RenderError> {
    let scene = scene(state, &color_values(state, mode), mode, palette);
    let scale = color_scale(state, mode);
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
    let legend = ColorBar {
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
