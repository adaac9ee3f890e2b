//! The vocal tract as the voice hears it: the area function of the tube (glottis to
//! lips, as a profile of radii) or the formants of the filter, and a vowel pad on the
//! F1–F2 plane for the two vowels and the morph between them.

use egui::{Color32, Pos2, Rect, Sense, Shape, Stroke, Ui, Vec2, pos2};
use fulcrum_core::tract::TractKind;
use fulcrum_core::voice::Patch;
use fulcrum_core::vowel::{Vowel, VowelData};
use nice_plug::context::gui::GuiContext;

use super::{ACCENT, ENTRY, FLOW};
use fulcrum_core::params::Param;

use super::controls;
use crate::monitor::VoiceDot;
use crate::params::FulcrumParams;

/// Formant axis of the formant view, Hz.
const FORMANT_AXIS_HZ: f32 = 4000.0;
/// F2 range of the vowel pad, Hz (high F2 on the left, as in a vowel chart).
const PAD_F2_HZ: (f32, f32) = (2700.0, 600.0);
/// F1 range of the vowel pad, Hz (low F1 at the top).
const PAD_F1_HZ: (f32, f32) = (200.0, 900.0);

/// The tract of `patch`, in `size`.
pub fn draw_tract(ui: &mut Ui, patch: &Patch, size: Vec2) {
    let (response, painter) = ui.allocate_painter(size, Sense::hover());
    let rect = response.rect;
    painter.rect_filled(rect, 4.0, Color32::from_gray(18));
    let Ok(data) = VowelData::builtin() else { return };
    let area = rect.shrink2(egui::vec2(14.0, 22.0));
    let text = |p: Pos2, s: String, c: Color32| {
        painter.text(p, egui::Align2::LEFT_TOP, s, egui::FontId::monospace(11.0), c);
    };
    let x = patch.morph.clamp(0.0, 1.0) as f32;
    match patch.tract {
        TractKind::Tube => {
            let a = &data.area_function(patch.vowel_a).areas_m2;
            let b = &data.area_function(patch.vowel_b).areas_m2;
            let n = a.len().min(b.len());
            if n == 0 {
                return;
            }
            // Radii of the morphed shape, m (the tube mixes areas: radius = √(A/π)).
            let radii: Vec<f32> = (0..n)
                .map(|i| {
                    let area = (1.0 - x) * a[i] as f32 + x * b[i] as f32;
                    (area / std::f32::consts::PI).sqrt()
                })
                .collect();
            let r_max = radii.iter().fold(1e-3f32, |m, r| m.max(*r)) * 1.1;
            let cy = area.center().y;
            let px = |i: usize| area.left() + area.width() * i as f32 / n as f32;
            for (i, r) in radii.iter().enumerate() {
                let h = 0.5 * area.height() * r / r_max;
                let section = Rect::from_min_max(pos2(px(i), cy - h), pos2(px(i + 1), cy + h));
                painter.rect_filled(section, 0.0, Color32::from_rgb(0x3A, 0x6E, 0x96));
            }
            let wall = |sign: f32| -> Vec<Pos2> {
                radii
                    .iter()
                    .enumerate()
                    .flat_map(|(i, r)| {
                        let y = cy + sign * 0.5 * area.height() * r / r_max;
                        [pos2(px(i), y), pos2(px(i + 1), y)]
                    })
                    .collect()
            };
            painter.add(Shape::line(wall(-1.0), Stroke::new(1.5, FLOW)));
            painter.add(Shape::line(wall(1.0), Stroke::new(1.5, FLOW)));
            text(rect.left_top() + egui::vec2(6.0, 4.0), "glottis".to_owned(), ENTRY);
            text(rect.right_top() - egui::vec2(40.0, -4.0), "lips".to_owned(), FLOW);
            text(
                rect.left_bottom() - egui::vec2(-6.0, 16.0),
                format!(
                    "tube {:.1} cm · {} → {} {:.0}% · widest {:.2} cm²",
                    patch.tract_length_cm,
                    patch.vowel_a.ipa(),
                    patch.vowel_b.ipa(),
                    100.0 * x,
                    std::f32::consts::PI * (r_max / 1.1).powi(2) * 1e4,
                ),
                Color32::GRAY,
            );
        }
        TractKind::Formant => {
            let fa = data.formants(patch.vowel_a);
            let fb = data.formants(patch.vowel_b);
            let to_x = |hz: f32| area.left() + area.width() * (hz / FORMANT_AXIS_HZ).min(1.0);
            for k in 0..3 {
                let f = (1.0 - x) * fa.frequencies_hz[k] as f32 + x * fb.frequencies_hz[k] as f32;
                let bw = (1.0 - x) * fa.bandwidths_hz[k] as f32 + x * fb.bandwidths_hz[k] as f32;
                let band = Rect::from_min_max(
                    pos2(to_x(f - 0.5 * bw), area.top()),
                    pos2(to_x(f + 0.5 * bw), area.bottom()),
                );
                painter.rect_filled(
                    band,
                    0.0,
                    Color32::from_rgba_unmultiplied(0x5C, 0xC8, 0xFF, 50),
                );
                painter.line_segment(
                    [pos2(to_x(f), area.top()), pos2(to_x(f), area.bottom())],
                    Stroke::new(2.0, FLOW),
                );
                text(pos2(to_x(f) + 3.0, area.top()), format!("F{} {:.0} Hz", k + 1, f), FLOW);
            }
            for khz in 1..4 {
                let px = to_x(khz as f32 * 1000.0);
                painter.line_segment(
                    [pos2(px, area.bottom()), pos2(px, area.bottom() + 4.0)],
                    Stroke::new(1.0, Color32::GRAY),
                );
                text(pos2(px - 10.0, area.bottom() + 4.0), format!("{khz} kHz"), Color32::GRAY);
            }
        }
        TractKind::None => {
            text(
                area.left_top(),
                "no tract: the glottal flow's derivative is heard".to_owned(),
                Color32::GRAY,
            );
        }
    }
}

/// A key's name, as C4 for 60.
fn key_name(key: u8) -> String {
    const NAMES: [&str; 12] = ["C", "C♯", "D", "D♯", "E", "F", "F♯", "G", "G♯", "A", "A♯", "B"];
    format!("{}{}", NAMES[usize::from(key % 12)], i32::from(key / 12) - 1)
}

/// Where a vowel sits on the pad.
fn pad_point(rect: &Rect, f1_hz: f32, f2_hz: f32) -> Pos2 {
    let u = (f2_hz - PAD_F2_HZ.0) / (PAD_F2_HZ.1 - PAD_F2_HZ.0);
    let v = (f1_hz - PAD_F1_HZ.0) / (PAD_F1_HZ.1 - PAD_F1_HZ.0);
    pos2(
        rect.left() + rect.width() * u.clamp(0.0, 1.0),
        rect.top() + rect.height() * v.clamp(0.0, 1.0),
    )
}

/// The vowel pad: the ten vowels at their F1 and F2 (Peterson & Barney 1952, men); vowel
/// A and B joined by the morph line with its handle. Dragging moves the morph along the
/// line; a click on a vowel makes it vowel A, a right click vowel B. Each sounding voice
/// is a dot on the line at its own morph, as large as its pressure, as bright as its
/// level, with its key's name.
pub fn vowel_pad(
    ui: &mut Ui,
    patch: &Patch,
    params: &FulcrumParams,
    gui: &GuiContext,
    voices: &[VoiceDot],
    size: Vec2,
) {
    let (response, painter) = ui.allocate_painter(size, Sense::click_and_drag());
    let rect = response.rect;
    painter.rect_filled(rect, 4.0, Color32::from_gray(18));
    let Ok(data) = VowelData::builtin() else { return };
    let area = rect.shrink(18.0);
    let point = |v: Vowel| {
        let f = data.formants(v).frequencies_hz;
        pad_point(&area, f[0] as f32, f[1] as f32)
    };
    let (a, b) = (point(patch.vowel_a), point(patch.vowel_b));
    let x = patch.morph.clamp(0.0, 1.0) as f32;
    painter.line_segment([a, b], Stroke::new(2.0, ACCENT));
    painter.circle_filled(a + (b - a) * x, 7.0, ACCENT);
    for v in voices {
        let p = a + (b - a) * v.morph;
        let alpha = (80.0 + 175.0 * v.level) as u8;
        let colour = Color32::from_rgba_unmultiplied(0x5C, 0xC8, 0xFF, alpha);
        painter.circle_stroke(p, 5.0 + 9.0 * v.pressure, Stroke::new(2.0, colour));
        painter.text(
            p + egui::vec2(0.0, 8.0 + 9.0 * v.pressure),
            egui::Align2::CENTER_TOP,
            key_name(v.key),
            egui::FontId::monospace(10.0),
            colour,
        );
    }
    for v in Vowel::ALL {
        let p = point(v);
        let chosen = v == patch.vowel_a || v == patch.vowel_b;
        let colour = if chosen { Color32::WHITE } else { Color32::from_gray(150) };
        painter.circle_filled(p, 3.0, colour);
        painter.text(
            p + egui::vec2(5.0, -5.0),
            egui::Align2::LEFT_BOTTOM,
            v.ipa(),
            egui::FontId::proportional(15.0),
            colour,
        );
    }
    let corner = |p: Pos2, s: &str| {
        painter.text(p, egui::Align2::LEFT_TOP, s, egui::FontId::monospace(10.0), Color32::GRAY);
    };
    corner(rect.left_top() + egui::vec2(4.0, 2.0), "A: click · B: right-click");
    corner(rect.right_bottom() - egui::vec2(120.0, 14.0), "← F2   F1 ↓");
    let Some(pointer) = response.interact_pointer_pos() else { return };
    let nearest = Vowel::ALL
        .into_iter()
        .map(|v| (v, point(v).distance(pointer)))
        .min_by(|p, q| p.1.total_cmp(&q.1))
        .filter(|(_, d)| *d < 12.0)
        .map(|(v, _)| v);
    if response.clicked() || response.secondary_clicked() {
        if let Some(v) = nearest {
            let row = if response.clicked() { Param::VowelA } else { Param::VowelB };
            if let Some(ptr) = params.ptr(row) {
                controls::set_value(gui, ptr, v.index() as f64);
            }
        }
        return;
    }
    let Some(morph) = params.ptr(Param::Morph) else { return };
    // SAFETY: `morph` points into `params`, alive for this call.
    unsafe {
        if response.drag_started() {
            gui.raw_begin_set_parameter(morph);
        }
        if response.dragged() {
            let ab = b - a;
            let t = if ab.length_sq() > 1.0 { (pointer - a).dot(ab) / ab.length_sq() } else { 0.0 };
            // The morph's range is 0–1, linear: its normalised value is the value.
            gui.raw_set_parameter_normalized(morph, t.clamp(0.0, 1.0));
        }
        if response.drag_stopped() {
            gui.raw_end_set_parameter(morph);
        }
    }
}
