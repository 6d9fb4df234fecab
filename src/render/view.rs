//! The box-to-viewport transform: the square box keeps its aspect ratio,
//! centred in the viewport, with zoom and pan.

use bytemuck::{Pod, Zeroable};
use glam::{DAffine2, DVec2, Vec2};

/// Which part of the box is shown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Magnification: 1 shows the whole box in the viewport's shorter side.
    pub zoom: f64,
    /// Point of the box (box units, `[0, 1]²`) at the viewport centre.
    pub center: DVec2,
}

impl Default for View {
    fn default() -> Self {
        View {
            zoom: 1.0,
            center: DVec2::splat(0.5),
        }
    }
}

/// The view as the shader reads it (std140-compatible, 32 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ViewUniform {
    /// `clip = box · scale + offset`.
    pub scale: Vec2,
    /// See `scale`.
    pub offset: Vec2,
    /// Pixels per box unit.
    pub pixels_per_unit: f32,
    /// Padding (WGSL aligns the next field to 8 bytes).
    pub pad: f32,
    /// Top left corner of the box in the render target's pixels, whole
    /// pixels: where the density image's texel (0, 0) is drawn
    /// (`shaders/density.wgsl`). Set by the renderer, which knows the
    /// viewport's place in the target.
    pub image_origin: Vec2,
}

/// A rectangle in pixels, origin top left.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PixelRect {
    /// Left edge.
    pub x: f64,
    /// Top edge.
    pub y: f64,
    /// Width.
    pub width: f64,
    /// Height.
    pub height: f64,
}

impl View {
    /// Pixels per box unit in a viewport of `size` (width, height) pixels.
    pub fn pixels_per_unit(&self, size: DVec2) -> f64 {
        size.min_element() * self.zoom
    }

    /// The box-to-pixel transform (origin top left, y down) in a viewport of
    /// `size` pixels: `pixel = box_to_pixels.transform_point2(box)`.
    pub fn box_to_pixels(&self, size: DVec2) -> DAffine2 {
        let s = self.pixels_per_unit(size);
        // scale by s, flip y, put the centre point at the viewport centre
        DAffine2::from_translation(0.5 * size)
            * DAffine2::from_scale(DVec2::new(s, -s))
            * DAffine2::from_translation(-self.center)
    }

    /// The uniform for a viewport of `size` pixels (clip coordinates, y up).
    pub fn uniform(&self, size: DVec2) -> ViewUniform {
        let s = self.pixels_per_unit(size);
        let scale = 2.0 * s / size;
        ViewUniform {
            scale: scale.as_vec2(),
            offset: (-self.center * scale).as_vec2(),
            pixels_per_unit: s as f32,
            pad: 0.0,
            image_origin: Vec2::ZERO,
        }
    }

    /// Pixel position (origin top left, y down) of box point `p`.
    pub fn to_pixels(&self, p: DVec2, size: DVec2) -> DVec2 {
        self.box_to_pixels(size).transform_point2(p)
    }

    /// Box point under pixel `q` (inverse of [`View::to_pixels`]).
    pub fn to_box(&self, q: DVec2, size: DVec2) -> DVec2 {
        self.box_to_pixels(size).inverse().transform_point2(q)
    }

    /// The box `[0, 1]²` in pixels, clipped to the viewport (for the
    /// scissor rectangle that cuts periodic images at the box edge).
    pub fn box_rect(&self, size: DVec2) -> Option<PixelRect> {
        let a = self.to_pixels(DVec2::new(0.0, 1.0), size).max(DVec2::ZERO);
        let b = self.to_pixels(DVec2::new(1.0, 0.0), size).min(size);
        (b.x > a.x && b.y > a.y).then_some(PixelRect {
            x: a.x,
            y: a.y,
            width: b.x - a.x,
            height: b.y - a.y,
        })
    }

    /// Zooms by `factor` keeping the box point under pixel `q` fixed.
    pub fn zoom_about(&mut self, factor: f64, q: DVec2, size: DVec2) {
        let before = self.to_box(q, size);
        self.zoom = (self.zoom * factor).clamp(0.2, 200.0);
        let after = self.to_box(q, size);
        self.center += before - after;
    }

    /// Moves the view by `d` pixels (a drag; y down).
    pub fn pan_pixels(&mut self, d: DVec2, size: DVec2) {
        let s = self.pixels_per_unit(size);
        self.center += DVec2::new(-d.x, d.y) / s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_fills_the_shorter_side_centred() {
        let v = View::default();
        let size = DVec2::new(400.0, 200.0);
        let r = v.box_rect(size).unwrap();
        assert_eq!((r.x, r.y, r.width, r.height), (100.0, 0.0, 200.0, 200.0));
        let p = v.to_pixels(DVec2::splat(0.5), size);
        assert_eq!(p, DVec2::new(200.0, 100.0));
        let q = v.to_box(DVec2::new(100.0, 0.0), size);
        assert!(q.abs_diff_eq(DVec2::new(0.0, 1.0), 1e-12), "{q}");
    }

    #[test]
    fn zoom_keeps_the_point_under_the_cursor() {
        let mut v = View::default();
        let (q, size) = (DVec2::new(130.0, 70.0), DVec2::splat(300.0));
        let before = v.to_box(q, size);
        v.zoom_about(3.0, q, size);
        let after = v.to_box(q, size);
        assert!(before.abs_diff_eq(after, 1e-12), "{before} {after}");
        assert_eq!(v.zoom, 3.0);
        // a drag moves the box with the cursor
        let p = v.to_pixels(DVec2::splat(0.25), size);
        v.pan_pixels(DVec2::new(12.0, -5.0), size);
        let moved = v.to_pixels(DVec2::splat(0.25), size);
        assert!(
            moved.abs_diff_eq(p + DVec2::new(12.0, -5.0), 1e-9),
            "{p} {moved}"
        );
    }
}
