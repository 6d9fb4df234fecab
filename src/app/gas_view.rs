//! The gas views of the window's centre: one, or two side by side in
//! the compare view, each under a caption naming its side, its δ, r and
//! H_dr; zoom about the cursor and pan act on both alike.

use super::simulation_thread::{Snapshot, Status};
use super::ui::{Controls, SIDE_NAMES};
use crate::render::View;

/// The gas views in `rect`: one, or two side by side of the same size
/// (the compare view), each under a caption naming its side; zoom and pan
/// act on both alike. Writes each side's drawing area into `areas`.
pub(super) fn gas_views(
    ui: &mut egui::Ui,
    rect: egui::Rect,
    latest: &[Option<&Snapshot>],
    controls: &Controls,
    areas: &mut [egui::Rect],
    view: &mut View,
) {
    let n = areas.len().max(1);
    let gap = if n > 1 { 8.0 } else { 0.0 };
    let width = (rect.width() - gap * (n - 1) as f32) / n as f32;
    let caption = if n > 1 { 36.0 } else { 0.0 };
    for (k, area) in areas.iter_mut().enumerate() {
        let x = rect.min.x + k as f32 * (width + gap);
        *area = if n > 1 {
            // a square under its caption, the pair centred in height
            let side = width.min(rect.height() - caption).max(1.0);
            let y = rect.min.y + 0.5 * (rect.height() - caption - side).max(0.0) + caption;
            egui::Rect::from_min_size(egui::pos2(x, y), egui::vec2(width, side))
        } else {
            egui::Rect::from_min_max(egui::pos2(x, rect.min.y), egui::pos2(x + width, rect.max.y))
        };
    }
    let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
    let under = response
        .hover_pos()
        .and_then(|p| areas.iter().find(|a| a.contains(p)))
        .unwrap_or(&areas[0]);
    let size = glam::DVec2::new(under.width() as f64, under.height() as f64);
    if response.dragged() {
        let d = response.drag_delta();
        view.pan_pixels(glam::DVec2::new(d.x as f64, d.y as f64), size);
    }
    if response.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0
            && let Some(p) = response.hover_pos()
        {
            let q = glam::DVec2::new((p.x - under.min.x) as f64, (p.y - under.min.y) as f64);
            view.zoom_about((scroll as f64 / 200.0).exp(), q, size);
        }
    }
    for (k, area) in areas.iter().enumerate() {
        let snap = latest.get(k).copied().flatten();
        if n > 1 {
            let name = controls
                .sides
                .get(k)
                .and_then(|c| c.preset.clone())
                .unwrap_or_default();
            let text = match snap {
                Some(s) => {
                    let crystal = s
                        .crystalline_fraction
                        .map(|f| format!(" · crystalline {:.1}%", 100.0 * f))
                        .unwrap_or_default();
                    // "left: fig1a · crystalline 3%", or "right: crystalline 0%"
                    let head = if name.is_empty() {
                        crystal.trim_start_matches(" · ").to_string()
                    } else {
                        format!("{name}{crystal}")
                    };
                    format!(
                        "{}: {head}\nδ = {}, r = {}, H_dr = {} /s",
                        SIDE_NAMES[k],
                        s.params.delta,
                        s.params.r,
                        crate::app::ui::three_digits(s.params.h_dr)
                    )
                }
                None => format!("{}: {name}\nstarting", SIDE_NAMES[k]),
            };
            ui.painter().text(
                egui::pos2(area.min.x + 4.0, area.min.y - caption + 2.0),
                egui::Align2::LEFT_TOP,
                text,
                egui::FontId::proportional(13.0),
                ui.visuals().strong_text_color(),
            );
        }
        let mut child = ui.new_child(egui::UiBuilder::new().max_rect(area.shrink(6.0)));
        if let Some(Snapshot {
            status: Status::Failed(message),
            ..
        }) = snap
        {
            egui::Frame::new()
                .fill(egui::Color32::from_rgb(150, 20, 20))
                .inner_margin(12.0)
                .show(&mut child, |ui| {
                    ui.label(
                        egui::RichText::new(format!(
                            "The simulation stopped: {message}\nChange the parameters and press Reset (R)."
                        ))
                        .color(egui::Color32::WHITE)
                        .strong(),
                    );
                });
        }
        if snap.is_none() {
            child.label("building and equilibrating the gas…");
        }
    }
}
