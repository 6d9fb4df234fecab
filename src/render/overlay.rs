//! Text and legends drawn onto a finished image on the CPU: a colour bar
//! with its scale and a caption, for headless snapshots. Uses the font
//! shipped in `assets/` (DejaVu Sans), so nothing depends on system fonts.

use ab_glyph::{Font, FontRef, PxScale, ScaleFont, point};
use image::{Rgba as Pixel, RgbaImage};

use super::scene::Rgba;

const FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// A colour scale to explain: `colormap(t)` for `t ∈ [0, 1]` stands for
/// values from `lo` to `hi` of the quantity `title`.
pub struct ColorBar<'a> {
    /// What the colours mean, with its unit.
    pub title: String,
    /// Value at `t = 0`.
    pub lo: f64,
    /// Value at `t = 1`.
    pub hi: f64,
    /// The colormap.
    pub colormap: &'a dyn Fn(f64) -> Rgba,
}

fn to_pixel(c: Rgba) -> Pixel<u8> {
    Pixel([
        (c[0].clamp(0.0, 1.0) * 255.0).round() as u8,
        (c[1].clamp(0.0, 1.0) * 255.0).round() as u8,
        (c[2].clamp(0.0, 1.0) * 255.0).round() as u8,
        (c[3].clamp(0.0, 1.0) * 255.0).round() as u8,
    ])
}

/// Draws `text` with its top-left corner at `(x, y)`, `size` pixels high.
pub fn draw_text(img: &mut RgbaImage, text: &str, x: f32, y: f32, size: f32, ink: Rgba) {
    let font = FontRef::try_from_slice(FONT).expect("the shipped font parses");
    let scaled = font.as_scaled(PxScale::from(size));
    let mut caret = x;
    let baseline = y + scaled.ascent();
    let mut last = None;
    for ch in text.chars() {
        let id = scaled.glyph_id(ch);
        if let Some(prev) = last {
            caret += scaled.kern(prev, id);
        }
        let glyph = id.with_scale_and_position(PxScale::from(size), point(caret, baseline));
        caret += scaled.h_advance(id);
        last = Some(id);
        if let Some(outline) = font.outline_glyph(glyph) {
            let bounds = outline.px_bounds();
            outline.draw(|gx, gy, coverage| {
                let px = bounds.min.x as i64 + gx as i64;
                let py = bounds.min.y as i64 + gy as i64;
                if px < 0 || py < 0 || px >= img.width() as i64 || py >= img.height() as i64 {
                    return;
                }
                let p = img.get_pixel_mut(px as u32, py as u32);
                for (channel, &over) in p.0.iter_mut().zip(&ink[..3]) {
                    let over = over * 255.0;
                    *channel = (*channel as f32 * (1.0 - coverage) + over * coverage).round() as u8;
                }
            });
        }
    }
}

/// Width in pixels of `text` at `size`.
pub fn text_width(text: &str, size: f32) -> f32 {
    let font = FontRef::try_from_slice(FONT).expect("the shipped font parses");
    let scaled = font.as_scaled(PxScale::from(size));
    text.chars()
        .map(|c| scaled.h_advance(scaled.glyph_id(c)))
        .sum()
}

/// Fills the rectangle `[x0, x1) × [y0, y1)` with `color`.
pub fn fill_rect(img: &mut RgbaImage, x0: u32, y0: u32, x1: u32, y1: u32, color: Rgba) {
    let p = to_pixel(color);
    for y in y0..y1.min(img.height()) {
        for x in x0..x1.min(img.width()) {
            img.put_pixel(x, y, p);
        }
    }
}

/// Number formatting for scale labels: at most 3 significant digits.
fn label(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if (1e-2..1e4).contains(&v.abs()) {
        let s = format!("{v:.3}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{v:.2e}")
    }
}

/// Tick values for a scale from `lo` to `hi`: multiples of 1, 2, 2.5 or 5
/// times a power of ten, four to eight of them.
pub fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return vec![lo];
    }
    let base = 10f64.powf((span / 5.0).log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * base)
        .find(|s| span / s <= 7.0)
        .unwrap_or(10.0 * base);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// Draws the legend strip occupying rows `top..` of `img`: the caption on
/// its first line, and (if given) below it the colour bar with labelled
/// ticks, its title to its left.
pub fn draw_strip(
    img: &mut RgbaImage,
    top: u32,
    caption: &str,
    legend: Option<&ColorBar<'_>>,
    paper: Rgba,
    ink: Rgba,
) {
    let (w, h) = (img.width(), img.height());
    fill_rect(img, 0, top, w, h, paper);
    fill_rect(img, 0, top, w, top + 1, ink);
    let strip = (h - top) as f32;
    let size = (strip * 0.24).clamp(8.0, 36.0);
    let margin = (w as f32 * 0.02).max(4.0);
    // shrink the caption to fit the width
    let room = w as f32 - 2.0 * margin;
    let caption_size = size * (room / text_width(caption, size)).min(1.0);
    draw_text(
        img,
        caption,
        margin,
        top as f32 + 0.08 * strip,
        caption_size,
        ink,
    );
    let Some(legend) = legend else {
        return;
    };
    let x0 = (w as f32 * 0.42) as u32;
    let x1 = (w as f32 - 2.0 * margin) as u32;
    let y0 = top + (0.45 * strip) as u32;
    let y1 = top + (0.65 * strip) as u32;
    for x in x0..x1 {
        let t = (x - x0) as f64 / (x1 - x0 - 1).max(1) as f64;
        fill_rect(img, x, y0, x + 1, y1, (legend.colormap)(t));
    }
    let label_size = size * 0.85;
    for v in ticks(legend.lo, legend.hi) {
        let t = ((v - legend.lo) / (legend.hi - legend.lo)) as f32;
        let x = x0 as f32 + t * (x1 - x0 - 1) as f32;
        fill_rect(
            img,
            x as u32,
            y1,
            x as u32 + 1,
            y1 + (0.05 * strip) as u32,
            ink,
        );
        let text = label(v);
        let tw = text_width(&text, label_size);
        let tx = (x - 0.5 * tw).min(w as f32 - tw - 1.0);
        draw_text(img, &text, tx, y1 as f32 + 0.06 * strip, label_size, ink);
    }
    let tw = text_width(&legend.title, size);
    let ty = 0.5 * (y0 + y1) as f32 - 0.6 * size;
    draw_text(
        img,
        &legend.title,
        (x0 as f32 - tw - margin).max(margin),
        ty,
        size,
        ink,
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_leaves_ink_and_labels_are_short() {
        let mut img = RgbaImage::from_pixel(200, 40, Pixel([255, 255, 255, 255]));
        draw_text(&mut img, "T = 0.5", 2.0, 2.0, 20.0, [0.0, 0.0, 0.0, 1.0]);
        let dark = img.pixels().filter(|p| p.0[0] < 100).count();
        assert!(dark > 30, "{dark} dark pixels");
        assert!(text_width("ab", 20.0) > text_width("a", 20.0));
        assert_eq!(label(0.5), "0.5");
        assert_eq!(label(2.5), "2.5");
        assert_eq!(label(1.0), "1");
        assert_eq!(label(0.0), "0");
        assert_eq!(label(1.25e-5), "1.25e-5");
        assert_eq!(ticks(0.0, 2.5), vec![0.0, 0.5, 1.0, 1.5, 2.0, 2.5]);
        let labels: Vec<String> = ticks(0.0, 1.0).into_iter().map(label).collect();
        assert_eq!(labels, ["0", "0.2", "0.4", "0.6", "0.8", "1"]);
    }
}
