//! Disks smaller than a pixel, drawn as an image: each disk adds its
//! colour, weighted by the share of its pixel it covers, to the pixel under
//! its centre; the box is then one textured square instead of a quad per
//! disk. At 10⁶ disks on a screen of 10⁶ pixels the instanced quads cost
//! the software rasteriser most of a second a frame; the image costs one
//! pass over the disks and one square.

use super::scene::{Rgba, Scene};

/// Disks whose radius on screen is under this many pixels are drawn as an
/// image ([`DensityImage`]) once the scene has at least
/// [`DENSITY_MIN_DISKS`] disks: each then covers under 1.8 pixels, and its
/// circle cannot be seen anyway.
pub const DENSITY_BELOW_RADIUS_PX: f64 = 0.75;
/// Fewest disks drawn as an image (small gases always draw as circles).
pub const DENSITY_MIN_DISKS: usize = 50_000;

/// Whether `scene` seen at `pixels_per_unit` (pixels per box side) is drawn
/// as an image.
pub fn draws_as_image(scene: &Scene, pixels_per_unit: f64) -> bool {
    let radius = scene.instances.get(1).map_or(0.0, |i| i.radius as f64);
    scene.disks >= DENSITY_MIN_DISKS && radius * pixels_per_unit < DENSITY_BELOW_RADIUS_PX
}

/// The box as a square image of `side × side` pixels, RGBA8, row 0 at the
/// top (y = 1), each channel sRGB-encoded like the scene's colours.
#[derive(Clone, Debug, Default)]
pub struct DensityImage {
    /// `side² × 4` bytes.
    pub rgba: Vec<u8>,
    /// Σ coverage × colour and Σ coverage per pixel (kept between frames).
    sums: Vec<[f32; 4]>,
}

impl DensityImage {
    /// Paints the disks of `scene` (its periodic images skipped: the
    /// image is the box itself) over its background at `side` pixels per
    /// box side. A pixel's colour is the coverage-weighted mean of its
    /// disks' colours over the background, its coverage `π r²` per disk
    /// (`r` in pixels), at most 1.
    pub fn paint(&mut self, scene: &Scene, side: u32) {
        let n = side as usize;
        self.sums.clear();
        self.sums.resize(n * n, [0.0; 4]);
        let s = side as f32;
        for inst in scene.instances.iter().filter(|i| i.kind < 0.5) {
            let [x, y] = inst.center.to_array();
            if !(0.0..1.0).contains(&x) || !(0.0..1.0).contains(&y) {
                continue; // a periodic image
            }
            let coverage = std::f32::consts::PI * (inst.radius * s).powi(2);
            let (col, row) = ((x * s) as usize, ((1.0 - y) * s) as usize);
            let p = &mut self.sums[row.min(n - 1) * n + col.min(n - 1)];
            let w = coverage * inst.color[3];
            for (sum, c) in p.iter_mut().zip(inst.color).take(3) {
                *sum += w * c;
            }
            p[3] += w;
        }
        let bg: Rgba = scene.background;
        self.rgba.clear();
        self.rgba.reserve(n * n * 4);
        for p in &self.sums {
            let cover = p[3].min(1.0);
            for c in 0..3 {
                let disks = if p[3] > 0.0 { p[c] / p[3] } else { 0.0 };
                let v = cover * disks + (1.0 - cover) * bg[c];
                self.rgba.push((v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8);
            }
            self.rgba.push(255);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_disk_darkens_its_pixel_by_its_coverage() {
        let white = [1.0, 1.0, 1.0, 1.0];
        let black = [0.0, 0.0, 0.0, 1.0];
        // Disks of radius 0.2 pixels at 10 pixels a side: coverage 0.126
        // each; two in one pixel, none in the others, one at an edge whose
        // periodic image must not count twice.
        let scene = Scene::new(
            10.0,
            0.2,
            &[[2.5, 7.5], [2.6, 7.4], [0.1, 5.5]],
            &[black; 3],
            white,
            white,
        );
        let mut image = DensityImage::default();
        image.paint(&scene, 10);
        let pixel = |col: usize, row: usize| image.rgba[(row * 10 + col) * 4];
        let cover = std::f32::consts::PI * 0.04;
        // (2.5, 7.5) in box units of 10 pixels: column 2, row 2 from the top
        assert_eq!(pixel(2, 2), ((1.0 - 2.0 * cover) * 255.0 + 0.5) as u8);
        assert_eq!(pixel(0, 4), ((1.0 - cover) * 255.0 + 0.5) as u8);
        assert_eq!(pixel(9, 4), 255, "the periodic image is not painted");
        assert_eq!(pixel(5, 5), 255);
        let dark = image.rgba.chunks(4).filter(|p| p[0] < 255).count();
        assert_eq!(dark, 2);
    }
}
