//! A cross-section of the two folds as the seesaw rocks: the entry edge (X1, driven by
//! the mass M), the exit edge (X2 = −r(X1 − X0), eq. 4), the fulcrum P0 between them,
//! and the air passage.

use egui::{Color32, Pos2, Sense, Shape, Stroke, Ui, Vec2, pos2};
use fulcrum_core::monitor::ScopeFrame;

use super::{ACCENT, ENTRY, EXIT, FLOW};
use fulcrum_core::voice::Patch;

/// Half-opening shown at the widest, m: a little over the largest swings of the
/// factory presets.
const HALF_SPAN_M: f32 = 2.5e-3;

/// Draws the folds in `size`, at the state `frame` (at rest when `None`).
pub fn draw(ui: &mut Ui, frame: Option<ScopeFrame>, patch: &Patch, size: Vec2) {
    let (response, painter) = ui.allocate_painter(size, Sense::hover());
    let rect = response.rect;
    painter.rect_filled(rect, 4.0, Color32::from_gray(18));
    let g = &patch.glottis;
    let f = frame.unwrap_or_default();
    // Half-openings at the entry and the exit: the areas of eq. (5) are 2L times these.
    let h1 = g.x01_m as f32 + f.x1_m;
    let h2 = g.x02_m as f32 + f.x2_m;
    // The fulcrum divides the fold's depth as t:s with r = s/t, entry side t (Fig. 2).
    let depth_from_entry = 1.0 / (1.0 + g.r as f32);
    let area = rect.shrink2(egui::vec2(16.0, 24.0));
    let cx = area.center().x;
    let scale = 0.5 * area.width() / HALF_SPAN_M;
    // Entry (subglottal side) at the bottom, exit (supraglottal) at the top.
    let y_entry = area.bottom();
    let y_exit = area.top();
    let x_of = |h: f32, side: f32| cx + side * (h.max(0.0) * scale).min(0.5 * area.width());
    // The fold's surface from the entry to the exit: the straight seesaw line, cut off
    // at the midline where the folds touch.
    let mut surface = vec![(h1, y_entry)];
    if (h1 > 0.0) != (h2 > 0.0) {
        let t = h1 / (h1 - h2);
        surface.push((0.0, y_entry + (y_exit - y_entry) * t));
    }
    surface.push((h2, y_exit));
    for side in [-1.0f32, 1.0] {
        let outer = cx + side * 0.5 * area.width();
        // One convex piece per straight part of the surface.
        for pair in surface.windows(2) {
            let ((ha, ya), (hb, yb)) = (pair[0], pair[1]);
            let piece = vec![
                pos2(x_of(ha, side), ya),
                pos2(x_of(hb, side), yb),
                pos2(outer, yb),
                pos2(outer, ya),
            ];
            painter.add(Shape::convex_polygon(
                piece,
                Color32::from_rgb(0xB8, 0x5C, 0x6A),
                Stroke::NONE,
            ));
        }
        let line: Vec<Pos2> = surface.iter().map(|&(h, y)| pos2(x_of(h, side), y)).collect();
        painter.add(Shape::line(line, Stroke::new(1.5, Color32::from_rgb(0xE8, 0x9C, 0xA8))));
        let edge =
            |h: f32, y: f32, c: Color32| painter.circle_filled(pos2(x_of(h, side), y), 4.0, c);
        edge(h1, y_entry, ENTRY);
        edge(h2, y_exit, EXIT);
        let y0 = y_entry + (y_exit - y_entry) * depth_from_entry;
        let h0 = h1 + (h2 - h1) * depth_from_entry;
        let p0 = pos2(x_of(h0, side), y0);
        painter.circle_stroke(p0, 6.0, Stroke::new(2.0, ACCENT));
        painter.line_segment(
            [p0 - egui::vec2(0.0, 8.0), p0 + egui::vec2(0.0, 8.0)],
            Stroke::new(1.0, ACCENT),
        );
    }
    // The air between the folds.
    if h1 > 0.0 && h2 > 0.0 {
        let arrow = |y: f32| pos2(cx, y);
        painter.arrow(
            arrow(y_entry - 4.0),
            egui::vec2(0.0, -(y_entry - y_exit) * 0.8),
            Stroke::new(1.5, FLOW),
        );
    }
    let label = |p: Pos2, s: String, c: Color32| {
        painter.text(p, egui::Align2::LEFT_TOP, s, egui::FontId::monospace(11.0), c);
    };
    label(
        rect.left_top() + egui::vec2(6.0, 4.0),
        format!("exit  X2 {:+.3} mm", f.x2_m * 1e3),
        EXIT,
    );
    label(
        rect.left_bottom() - egui::vec2(-6.0, 16.0),
        format!("entry X1 {:+.3} mm", f.x1_m * 1e3),
        ENTRY,
    );
    label(
        rect.right_top() - egui::vec2(150.0, -4.0),
        format!("P0: X0 {:.2} mm, r {:.2}", g.x0_m * 1e3, g.r),
        ACCENT,
    );
    label(
        rect.right_bottom() - egui::vec2(150.0, 16.0),
        format!("U {:.0} cm³/s", f.u_m3_per_s * 1e6),
        FLOW,
    );
}
