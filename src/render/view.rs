//! The box-to-viewport transform: the square box keeps its aspect ratio,
//! centred in the viewport, with zoom and pan.

use bytemuck::{Pod, Zeroable};

/// Which part of the box is shown.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// Magnification: 1 shows the whole box in the viewport's shorter side.
    pub zoom: f64,
    /// Point of the box (box units, `[0, 1]²`) at the viewport centre.
    pub center: [f64; 2],
}

impl Default for View {
    fn default() -> Self {
        View {
            zoom: 1.0,
            center: [0.5, 0.5],
        }
    }
}

/// The view as the shader reads it (std140-compatible, 32 bytes).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct ViewUniform {
    /// `clip = box · scale + offset`.
    pub scale: [f32; 2],
    /// See `scale`.
    pub offset: [f32; 2],
    /// Pixels per box unit.
    pub pixels_per_unit: f32,
    /// Padding (WGSL aligns the next field to 8 bytes).
    pub pad: f32,
    /// Top left corner of the box in the render target's pixels, whole
    /// pixels: where the density image's texel (0, 0) is drawn
    /// (`shaders/density.wgsl`). Set by the renderer, which knows the
    /// viewport's place in the target.
    pub image_origin: [f32; 2],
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
    /// Pixels per box unit in a viewport of `width × height` pixels.
    pub fn pixels_per_unit(&self, width: f64, height: f64) -> f64 {
        width.min(height) * self.zoom
    }

    /// The uniform for a viewport of `width × height` pixels.
    pub fn uniform(&self, width: f64, height: f64) -> ViewUniform {
        let s = self.pixels_per_unit(width, height);
        let sx = 2.0 * s / width;
        let sy = 2.0 * s / height;
        ViewUniform {
            scale: [sx as f32, sy as f32],
            offset: [(-self.center[0] * sx) as f32, (-self.center[1] * sy) as f32],
            pixels_per_unit: s as f32,
            pad: 0.0,
            image_origin: [0.0; 2],
        }
    }

    /// Pixel position (origin top left, y down) of box point `p`.
    pub fn to_pixels(&self, p: [f64; 2], width: f64, height: f64) -> [f64; 2] {
        let s = self.pixels_per_unit(width, height);
        [
            0.5 * width + (p[0] - self.center[0]) * s,
            0.5 * height - (p[1] - self.center[1]) * s,
        ]
    }

    /// Box point under pixel `q` (inverse of [`View::to_pixels`]).
    pub fn to_box(&self, q: [f64; 2], width: f64, height: f64) -> [f64; 2] {
        let s = self.pixels_per_unit(width, height);
        [
            self.center[0] + (q[0] - 0.5 * width) / s,
            self.center[1] - (q[1] - 0.5 * height) / s,
        ]
    }

    /// The box `[0, 1]²` in pixels, clipped to the viewport (for the
    /// scissor rectangle that cuts periodic images at the box edge).
    pub fn box_rect(&self, width: f64, height: f64) -> Option<PixelRect> {
        let a = self.to_pixels([0.0, 1.0], width, height);
        let b = self.to_pixels([1.0, 0.0], width, height);
        let x0 = a[0].max(0.0);
        let y0 = a[1].max(0.0);
        let x1 = b[0].min(width);
        let y1 = b[1].min(height);
        (x1 > x0 && y1 > y0).then_some(PixelRect {
            x: x0,
            y: y0,
            width: x1 - x0,
            height: y1 - y0,
        })
    }

    /// Zooms by `factor` keeping the box point under pixel `q` fixed.
    pub fn zoom_about(&mut self, factor: f64, q: [f64; 2], width: f64, height: f64) {
        let before = self.to_box(q, width, height);
        self.zoom = (self.zoom * factor).clamp(0.2, 200.0);
        let after = self.to_box(q, width, height);
        self.center[0] += before[0] - after[0];
        self.center[1] += before[1] - after[1];
    }

    /// Moves the view by `dx, dy` pixels (drag).
    pub fn pan_pixels(&mut self, dx: f64, dy: f64, width: f64, height: f64) {
        let s = self.pixels_per_unit(width, height);
        self.center[0] -= dx / s;
        self.center[1] += dy / s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_fills_the_shorter_side_centred() {
        let v = View::default();
        let r = v.box_rect(400.0, 200.0).unwrap();
        assert_eq!((r.x, r.y, r.width, r.height), (100.0, 0.0, 200.0, 200.0));
        let p = v.to_pixels([0.5, 0.5], 400.0, 200.0);
        assert_eq!(p, [200.0, 100.0]);
        let q = v.to_box([100.0, 0.0], 400.0, 200.0);
        assert_eq!(q, [0.0, 1.0]);
    }

    #[test]
    fn zoom_keeps_the_point_under_the_cursor() {
        let mut v = View::default();
        let q = [130.0, 70.0];
        let before = v.to_box(q, 300.0, 300.0);
        v.zoom_about(3.0, q, 300.0, 300.0);
        let after = v.to_box(q, 300.0, 300.0);
        assert!((before[0] - after[0]).abs() < 1e-12 && (before[1] - after[1]).abs() < 1e-12);
        assert_eq!(v.zoom, 3.0);
    }
}
