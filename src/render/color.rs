//! Colours: palettes for the paper's look and for a projector, and a
//! perceptual colormap (viridis: monotone in lightness, readable in grey
//! and by viewers with red-green colour blindness).

use super::scene::Rgba;

/// Anchor points of matplotlib's viridis colormap (sRGB), linearly
/// interpolated between.
const VIRIDIS: [(f32, [f32; 3]); 11] = [
    (0.0, [0.267004, 0.004874, 0.329415]),
    (0.125, [0.282623, 0.140926, 0.457517]),
    (0.25, [0.253935, 0.265254, 0.529983]),
    (0.375, [0.206756, 0.371758, 0.553117]),
    (0.5, [0.163625, 0.471133, 0.558148]),
    (0.625, [0.127568, 0.566949, 0.550556]),
    (0.75, [0.134692, 0.658636, 0.517649]),
    (0.875, [0.266941, 0.748751, 0.440573]),
    (0.9, [0.477504, 0.821444, 0.318195]),
    (0.95, [0.741388, 0.873449, 0.149561]),
    (1.0, [0.993248, 0.906157, 0.143936]),
];

/// The viridis colour at `t ∈ [0, 1]` (clamped; NaN maps to 0).
pub fn viridis(t: f64) -> Rgba {
    let t = if t.is_nan() {
        0.0
    } else {
        t.clamp(0.0, 1.0) as f32
    };
    let k = VIRIDIS
        .windows(2)
        .position(|w| t <= w[1].0)
        .unwrap_or(VIRIDIS.len() - 2);
    let (t0, c0) = VIRIDIS[k];
    let (t1, c1) = VIRIDIS[k + 1];
    let f = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
    [
        c0[0] + f * (c1[0] - c0[0]),
        c0[1] + f * (c1[1] - c0[1]),
        c0[2] + f * (c1[2] - c0[2]),
        1.0,
    ]
}

/// Colours of a picture apart from the colormap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Palette {
    /// Inside the box.
    pub background: Rgba,
    /// Around the box.
    pub surround: Rgba,
    /// Disks in the uniform colour mode.
    pub disk: Rgba,
    /// Text and outlines.
    pub ink: Rgba,
}

impl Palette {
    /// Dark disks on white, like the paper's Fig. 1.
    pub const PAPER: Palette = Palette {
        background: [1.0, 1.0, 1.0, 1.0],
        surround: [0.92, 0.92, 0.92, 1.0],
        disk: [0.08, 0.08, 0.08, 1.0],
        ink: [0.0, 0.0, 0.0, 1.0],
    };

    /// For a projector in a lit room: a light background, black disks and
    /// a darker surround so the box edge stays visible.
    pub const PROJECTOR: Palette = Palette {
        background: [1.0, 1.0, 0.97, 1.0],
        surround: [0.75, 0.75, 0.75, 1.0],
        disk: [0.0, 0.0, 0.0, 1.0],
        ink: [0.0, 0.0, 0.0, 1.0],
    };
}

/// sRGB component to linear light (for sRGB render targets, which expect
/// linear values and encode on write).
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_is_monotone_in_lightness_and_hits_its_ends() {
        assert_eq!(viridis(0.0)[..3], VIRIDIS[0].1);
        assert_eq!(viridis(1.0)[..3], VIRIDIS[10].1);
        assert_eq!(viridis(-3.0), viridis(0.0));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
        // relative luminance rises along the map
        let lum = |c: Rgba| {
            0.2126 * srgb_to_linear(c[0])
                + 0.7152 * srgb_to_linear(c[1])
                + 0.0722 * srgb_to_linear(c[2])
        };
        let mut last = -1.0;
        for k in 0..=100 {
            let l = lum(viridis(k as f64 / 100.0));
            assert!(l > last, "luminance falls at {k}");
            last = l;
        }
    }
}
