//! The renderer for real, on whatever adapter wgpu finds (on CI: Mesa's
//! software rasteriser through GL or Vulkan). Never skipped: without an
//! adapter these tests fail with the message that says what to install.

use granular_gas::physics::GasState;
use granular_gas::picture::{self, ColorMode};
use granular_gas::render::color::{Palette, viridis};
use granular_gas::render::{DiskRenderer, Gpu, Scene, View};
use image::RgbaImage;
use std::sync::OnceLock;

const BLACK: [f32; 4] = [0.0, 0.0, 0.0, 1.0];
const WHITE: [f32; 4] = [1.0, 1.0, 1.0, 1.0];

fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| {
        let g = Gpu::headless().unwrap_or_else(|e| panic!("{e}"));
        eprintln!("adapter: {}", g.adapter);
        g
    })
}

fn render(scene: &Scene, w: u32, h: u32) -> RgbaImage {
    let g = gpu();
    let mut r = DiskRenderer::new(&g.device, granular_gas::render::headless::OFFSCREEN_FORMAT);
    g.render(&mut r, scene, &View::default(), w, h).unwrap()
}

/// Darkness of a pixel in [0, 1] (1 = black).
fn ink(img: &RgbaImage, x: u32, y: u32) -> f64 {
    1.0 - img.get_pixel(x, y).0[0] as f64 / 255.0
}

#[test]
fn one_disk_lands_on_the_right_pixels() {
    // box side 1, disk of radius 0.1 at (0.3, 0.6): 200 px per unit, so the
    // centre is at pixel (60, 80) (y down) and the radius is 20 px.
    let scene = Scene::new(1.0, 0.1, &[[0.3, 0.6]], &[BLACK], WHITE, WHITE);
    let img = render(&scene, 200, 200);
    assert_eq!(img.dimensions(), (200, 200));
    assert!(ink(&img, 60, 80) > 0.99);
    assert!(ink(&img, 60 + 18, 80) > 0.99);
    assert!(ink(&img, 60, 80 - 18) > 0.99);
    assert!(ink(&img, 60 + 22, 80) < 0.01);
    assert!(ink(&img, 150, 150) < 0.01);
    // total ink = area π r² in pixels, anti-aliasing included
    let total: f64 = (0..200)
        .flat_map(|y| (0..200).map(move |x| (x, y)))
        .map(|(x, y)| ink(&img, x, y))
        .sum();
    let area = std::f64::consts::PI * 20.0 * 20.0;
    assert!((total / area - 1.0).abs() < 0.01, "ink {total} vs {area}");
}

/// An `n × n` square lattice filling the box of side 1, and the radius at
/// which its disks cover `nu` of it.
fn square_lattice(n: usize, nu: f64) -> (Vec<[f64; 2]>, f64) {
    let radius = (nu / (n * n) as f64 / std::f64::consts::PI).sqrt();
    let pos = (0..n * n)
        .map(|k| {
            [
                ((k % n) as f64 + 0.5) / n as f64,
                ((k / n) as f64 + 0.5) / n as f64,
            ]
        })
        .collect();
    (pos, radius)
}

#[test]
fn a_lattice_at_area_fraction_nu_covers_nu_of_the_image() {
    // 20 × 20 square lattice at nu = 0.34 in a box of side 1.
    let n = 20;
    let nu = 0.34;
    let (pos, radius) = square_lattice(n, nu);
    let scene = Scene::new(1.0, radius, &pos, &vec![BLACK; n * n], WHITE, WHITE);
    let img = render(&scene, 512, 512);
    let total: f64 = img.pixels().map(|p| 1.0 - p.0[0] as f64 / 255.0).sum();
    let fraction = total / (512.0 * 512.0);
    // Disks of 8.4 px radius: anti-aliasing is exact to ~1%.
    assert!(
        (fraction / nu - 1.0).abs() < 0.02,
        "covered {fraction}, nu {nu}"
    );
}

/// A large gas of disks smaller than a pixel is drawn as its density
/// image (one square, not a quad per disk), and the image still covers ν of
/// the box and puts the ink where the disks are.
#[test]
fn disks_under_a_pixel_are_drawn_as_a_density_image_that_covers_nu() {
    // 300 × 300 square lattice at ν = 0.34, the left half only: radius
    // 0.33 px at 256 px a side.
    let n = 300;
    let nu: f64 = 0.34;
    let (pos, radius) = square_lattice(n, nu);
    let colors: Vec<[f32; 4]> = pos
        .iter()
        .map(|p| if p[0] < 0.5 { BLACK } else { WHITE })
        .collect();
    let scene = Scene::new(1.0, radius, &pos, &colors, WHITE, WHITE);
    let g = gpu();
    let mut r = DiskRenderer::new(&g.device, granular_gas::render::headless::OFFSCREEN_FORMAT);
    let img = g
        .render(&mut r, &scene, &View::default(), 256, 256)
        .unwrap();
    assert!(r.draws_image(), "{} disks of 0.33 px drawn as quads", n * n);
    let mean = |x0: u32, x1: u32| {
        let mut sum = 0.0;
        for y in 0..256 {
            for x in x0..x1 {
                sum += ink(&img, x, y);
            }
        }
        sum / (256.0 * (x1 - x0) as f64)
    };
    // the black half covers ν (8-bit rounding of each pixel: ± 0.002)
    let left = mean(0, 128);
    assert!(
        (left / nu - 1.0).abs() < 0.02,
        "left half covered {left}, ν {nu}"
    );
    assert!(mean(128, 256) < 1e-9, "the white half has ink");
    // The same renderer, a new scene (the right half black): painted anew,
    // not the image it kept of the last one; and the same scene again, kept.
    let flipped: Vec<[f32; 4]> = pos
        .iter()
        .map(|p| if p[0] < 0.5 { WHITE } else { BLACK })
        .collect();
    let other = Scene::new(1.0, radius, &pos, &flipped, WHITE, WHITE);
    for _ in 0..2 {
        let img = g
            .render(&mut r, &other, &View::default(), 256, 256)
            .unwrap();
        assert!(ink(&img, 64, 128) < 1e-9 && ink(&img, 192, 128) > 0.1);
    }
    // A small gas at the same size stays circles.
    let few = Scene::new(1.0, radius, &pos[..1000], &colors[..1000], WHITE, WHITE);
    g.render(&mut r, &few, &View::default(), 256, 256).unwrap();
    assert!(!r.draws_image());
}

#[test]
fn a_disk_across_the_edge_shows_on_both_sides() {
    // centre at x = 0.02 with radius 0.05: it pokes 0.03 out to the left,
    // which must reappear at the right edge; at the corner, in four places.
    let scene = Scene::new(
        1.0,
        0.05,
        &[[0.02, 0.5], [0.99, 0.01]],
        &[BLACK; 2],
        WHITE,
        WHITE,
    );
    let img = render(&scene, 400, 400);
    // left part: x = 0.0..0.07 -> px 0..28; right image: x 0.97..1 -> px 388..400
    assert!(ink(&img, 2, 200) > 0.99);
    assert!(ink(&img, 397, 200) > 0.99);
    assert!(ink(&img, 380, 200) < 0.01);
    // the corner disk at (0.99, 0.01): pixels near all four corners
    for (x, y) in [(398, 398), (1, 398), (398, 1), (1, 1)] {
        assert!(ink(&img, x, y) > 0.9, "corner ({x}, {y})");
    }
}

/// A state with a hexagonal cluster (speed 0.1) in a gas of fast disks.
fn mixed_state() -> GasState {
    let side = 0.1;
    let radius = 0.001;
    let mut positions = Vec::new();
    let mut velocities = Vec::new();
    for row in 0..9 {
        for col in 0..9 {
            let x = 0.03 + (col as f64 + 0.5 * (row % 2) as f64) * 2.0 * radius * 1.001;
            let y = 0.03 + row as f64 * 3f64.sqrt() * radius * 1.001;
            positions.push([x, y]);
            velocities.push([0.1, 0.0]);
        }
    }
    for k in 0..40 {
        positions.push([0.08 + 0.004 * (k % 5) as f64, 0.01 + 0.008 * (k / 5) as f64]);
        velocities.push([0.0, 1.0 + 0.05 * k as f64]);
    }
    GasState {
        side,
        radius,
        time: 0.0,
        positions,
        velocities,
    }
}

#[test]
fn every_colour_mode_renders_and_they_differ_where_they_should() {
    let state = mixed_state();
    let modes = [ColorMode::Uniform, ColorMode::Speed, ColorMode::Structure];
    let images: Vec<RgbaImage> = modes
        .iter()
        .map(|&m| picture::snapshot(gpu(), &state, m, &Palette::PAPER, 300, "test").unwrap())
        .collect();
    for img in &images {
        assert_eq!(img.dimensions(), (300, 300));
    }
    assert_ne!(images[0], images[1]);
    assert_ne!(images[1], images[2]);
    // Where the box is: 300 - strip rows; pixel of the cluster's middle disk.
    let strip = picture::strip_height(300);
    let h = 300 - strip;
    let px = |img: &RgbaImage, p: [f64; 2], w: u32, h: u32| {
        let q = View::default().to_pixels(
            glam::DVec2::new(p[0], p[1]) / state.side,
            glam::DVec2::new(w as f64, h as f64),
        );
        img.get_pixel(q.x as u32, q.y as u32).0
    };
    let middle = state.positions[4 * 9 + 4];
    // uniform: the paper's dark disk colour
    let c = px(&images[0], middle, 300, 300);
    assert!(c[0] < 40 && c[1] < 40 && c[2] < 40, "{c:?}");
    // speed: the cluster moves at 0.1 m/s; the rms speed of the state sets the scale
    let n = state.velocities.len() as f64;
    let rms = (state
        .velocities
        .iter()
        .map(|v| v[0] * v[0] + v[1] * v[1])
        .sum::<f64>()
        / n)
        .sqrt();
    let want = viridis(0.1 / rms / picture::SPEED_SCALE_MAX);
    let c = px(&images[1], middle, 300, h);
    for k in 0..3 {
        assert!(
            (c[k] as f32 - want[k] * 255.0).abs() <= 3.0,
            "{c:?} vs {want:?}"
        );
    }
    // structure: the middle of the cluster is crystalline (q6 = 1: top of the map),
    // a gas disk far from others is 0 (bottom)
    let c = px(&images[2], middle, 300, h);
    let top = viridis(1.0);
    for k in 0..3 {
        assert!(
            (c[k] as f32 - top[k] * 255.0).abs() <= 3.0,
            "{c:?} vs {top:?}"
        );
    }
    let gas = state.positions[81 + 12];
    let c = px(&images[2], gas, 300, h);
    let bottom = viridis(0.0);
    for k in 0..3 {
        assert!(
            (c[k] as f32 - bottom[k] * 255.0).abs() <= 3.0,
            "{c:?} vs {bottom:?}"
        );
    }
    // the legend strip has ink in coloured modes
    let strip_ink = (h..300)
        .flat_map(|y| (0..300).map(move |x| (x, y)))
        .filter(|&(x, y)| images[1].get_pixel(x, y).0[0] < 128)
        .count();
    assert!(strip_ink > 100);
}
