//! What the renderer draws, as plain data: disks in box units with their
//! colours, and the periodic images of disks that cross the box edge. No
//! physics and no GPU here.

use std::sync::atomic::{AtomicU64, Ordering};

use bytemuck::{Pod, Zeroable};

/// Source of [`Scene::revision`]s.
static REVISIONS: AtomicU64 = AtomicU64::new(0);

/// One instance for the GPU (32 bytes): a disk, or the filled box square.
/// Box units: the box is `[0, 1]²`. f32 only here, the physics stays f64.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct Instance {
    /// Centre, box units.
    pub center: glam::Vec2,
    /// Radius (half-side for the box square), box units.
    pub radius: f32,
    /// 0: disk, 1: filled square.
    pub kind: f32,
    /// Straight (not premultiplied) sRGB colour with alpha.
    pub color: [f32; 4],
}

/// An sRGB colour with alpha, components in `[0, 1]`.
pub type Rgba = [f32; 4];

/// A picture of disks in a periodic square box.
#[derive(Clone, Debug)]
pub struct Scene {
    /// Colour of the box interior.
    pub background: Rgba,
    /// Colour around the box (where the viewport is not square).
    pub surround: Rgba,
    /// The instances: the box square first, then the disks and their images.
    pub instances: Vec<Instance>,
    /// Disks given (without periodic images).
    pub disks: usize,
    /// Different for every scene made (a clone keeps it), so that a
    /// renderer can tell a scene it has already drawn from a new one.
    revision: u64,
}

impl Scene {
    /// A scene of disks of radius `radius` at `positions`, both in the
    /// same length unit as `side` (for example metres), each with its
    /// colour. Positions are wrapped into the box; a disk closer than its
    /// radius to an edge is drawn again on the opposite side (twice more
    /// at a corner), so the picture tiles like the periodic box.
    pub fn new(
        side: f64,
        radius: f64,
        positions: &[[f64; 2]],
        colors: &[Rgba],
        background: Rgba,
        surround: Rgba,
    ) -> Self {
        assert_eq!(positions.len(), colors.len(), "one colour per disk");
        let r = radius / side;
        let mut instances = Vec::with_capacity(positions.len() + positions.len() / 8 + 1);
        instances.push(Instance {
            center: glam::Vec2::splat(0.5),
            radius: 0.5,
            kind: 1.0,
            color: background,
        });
        for (p, &color) in positions.iter().zip(colors) {
            let x = (p[0] / side).rem_euclid(1.0);
            let y = (p[1] / side).rem_euclid(1.0);
            let images = |u: f64| -> ([f64; 2], usize) {
                if u < r {
                    ([u, u + 1.0], 2)
                } else if u > 1.0 - r {
                    ([u, u - 1.0], 2)
                } else {
                    ([u, u], 1)
                }
            };
            let (xs, nx) = images(x);
            let (ys, ny) = images(y);
            for &xi in &xs[..nx] {
                for &yi in &ys[..ny] {
                    instances.push(Instance {
                        center: glam::DVec2::new(xi, yi).as_vec2(),
                        radius: r as f32,
                        kind: 0.0,
                        color,
                    });
                }
            }
        }
        Scene {
            background,
            surround,
            instances,
            disks: positions.len(),
            revision: REVISIONS.fetch_add(1, Ordering::Relaxed),
        }
    }

    /// Which scene this is: no two scenes made share it (clones do).
    pub fn revision(&self) -> u64 {
        self.revision
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BLACK: Rgba = [0.0, 0.0, 0.0, 1.0];

    #[test]
    fn disks_at_an_edge_get_periodic_images() {
        let s = Scene::new(
            10.0,
            1.0,
            &[[5.0, 5.0], [0.5, 5.0], [9.5, 9.5]],
            &[BLACK; 3],
            [1.0; 4],
            [1.0; 4],
        );
        // box + 1 + 2 + 4
        assert_eq!(s.instances.len(), 1 + 1 + 2 + 4);
        assert_eq!(s.instances[2].center, glam::Vec2::new(0.05, 0.5));
        assert_eq!(s.instances[3].center, glam::Vec2::new(1.05, 0.5));
        assert!(s.instances[4..].iter().all(|i| i.radius == 0.1));
    }
}
