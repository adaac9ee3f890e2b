//! An on-screen keyboard, played with the mouse or the computer's keys (the bottom
//! letter rows as a piano: A W S E D F T G Y H U J K O L P; Z and X shift the octave).

use egui::{Color32, Key, Rect, Sense, Stroke, Ui, pos2, vec2};

use crate::monitor::{EditorLink, KeyEvent};

/// Height of the keyboard, points.
pub const HEIGHT: f32 = 84.0;

/// Octaves drawn.
const OCTAVES: u8 = 4;

/// Velocity of the keyboard's notes.
const VELOCITY: f32 = 0.8;

/// Computer keys and their semitones above the playing octave's C.
const LETTERS: [(Key, u8); 17] = [
    (Key::A, 0),
    (Key::W, 1),
    (Key::S, 2),
    (Key::E, 3),
    (Key::D, 4),
    (Key::F, 5),
    (Key::T, 6),
    (Key::G, 7),
    (Key::Y, 8),
    (Key::H, 9),
    (Key::U, 10),
    (Key::J, 11),
    (Key::K, 12),
    (Key::O, 13),
    (Key::L, 14),
    (Key::P, 15),
    (Key::Semicolon, 16),
];

/// Whether a semitone within the octave is a black key.
const fn is_black(semitone: u8) -> bool {
    matches!(semitone % 12, 1 | 3 | 6 | 8 | 10)
}

/// The keyboard's state: the keys it holds down.
pub struct Keyboard {
    /// MIDI key of the lowest C drawn.
    lowest: u8,
    /// MIDI key of the C the letters play from.
    letters_c: u8,
    /// Keys down, from either input.
    down: [bool; 128],
    /// The key the mouse holds.
    mouse: Option<u8>,
}

impl Keyboard {
    /// Two octaves from C2, letters from C3.
    pub fn new() -> Self {
        Self { lowest: 36, letters_c: 48, down: [false; 128], mouse: None }
    }

    fn press(&mut self, key: u8, link: &EditorLink) {
        if !self.down[usize::from(key)] && link.send_key(KeyEvent::On(key, VELOCITY)) {
            self.down[usize::from(key)] = true;
        }
    }

    fn release(&mut self, key: u8, link: &EditorLink) {
        if self.down[usize::from(key)] {
            // A release that does not fit waits for the next frame.
            if link.send_key(KeyEvent::Off(key)) {
                self.down[usize::from(key)] = false;
            }
        }
    }

    /// Releases every key (the window closes).
    pub fn release_all(&mut self, link: &EditorLink) {
        for key in 0..128u8 {
            self.release(key, link);
        }
        self.mouse = None;
    }

    /// Draws the keyboard and plays what the mouse and the letters press.
    pub fn ui(&mut self, ui: &mut Ui, link: &EditorLink) {
        self.letters(ui, link);
        ui.horizontal(|ui| {
            ui.vertical(|ui| {
                ui.label(format!("Octave C{}", i32::from(self.letters_c) / 12 - 1));
                ui.label("Z ↓  X ↑");
            });
            let size = vec2(ui.available_width(), HEIGHT);
            let (response, painter) = ui.allocate_painter(size, Sense::click_and_drag());
            let rect = response.rect;
            let whites = 7 * usize::from(OCTAVES) + 1;
            let w = rect.width() / whites as f32;
            let keys = self.lowest..=self.lowest + 12 * OCTAVES;
            let white_rect = |i: usize| {
                Rect::from_min_size(
                    pos2(rect.left() + w * i as f32, rect.top()),
                    vec2(w - 1.0, HEIGHT),
                )
            };
            let black_rect = |i: usize| {
                Rect::from_min_size(
                    pos2(rect.left() + w * (i as f32 + 0.65), rect.top()),
                    vec2(0.7 * w, 0.6 * HEIGHT),
                )
            };
            // Rectangles in drawing order (white first) with their keys.
            let mut rects = Vec::with_capacity(64);
            let mut white = 0;
            for key in keys.clone() {
                if is_black(key) {
                    continue;
                }
                rects.push((key, white_rect(white), false));
                if is_black(key + 1) && key < *keys.end() {
                    rects.push((key + 1, black_rect(white), true));
                }
                white += 1;
            }
            let hover = response.interact_pointer_pos().and_then(|p| {
                // Black keys lie on top.
                rects
                    .iter()
                    .filter(|r| r.2)
                    .chain(rects.iter().filter(|r| !r.2))
                    .find(|r| r.1.contains(p))
                    .map(|r| r.0)
            });
            for (key, r, black) in rects.iter().filter(|r| !r.2).chain(rects.iter().filter(|r| r.2))
            {
                let lit = self.down[usize::from(*key)];
                let fill = match (black, lit) {
                    (_, true) => super::ACCENT,
                    (false, false) => Color32::from_gray(230),
                    (true, false) => Color32::from_gray(25),
                };
                painter.rect_filled(*r, 2.0, fill);
                painter.rect_stroke(
                    *r,
                    2.0,
                    Stroke::new(1.0, Color32::from_gray(60)),
                    egui::StrokeKind::Inside,
                );
                if key % 12 == 0 && !black {
                    painter.text(
                        r.center_bottom() - vec2(0.0, 4.0),
                        egui::Align2::CENTER_BOTTOM,
                        format!("C{}", i32::from(*key) / 12 - 1),
                        egui::FontId::proportional(10.0),
                        Color32::from_gray(90),
                    );
                }
            }
            // The mouse plays one key at a time, sliding from key to key.
            let pressed = response.is_pointer_button_down_on();
            let want = if pressed { hover } else { None };
            if want != self.mouse {
                if let Some(old) = self.mouse {
                    self.release(old, link);
                }
                if let Some(new) = want {
                    self.press(new, link);
                }
                self.mouse = want;
            }
        });
    }

    /// The computer keys.
    fn letters(&mut self, ui: &mut Ui, link: &EditorLink) {
        // Text fields (a typed parameter value) keep their keys.
        if ui.ctx().egui_wants_keyboard_input() {
            return;
        }
        let (shift_down, shift_up, held): (bool, bool, Vec<(u8, bool)>) = ui.input(|i| {
            (
                i.key_pressed(Key::Z),
                i.key_pressed(Key::X),
                LETTERS.iter().map(|(k, s)| (*s, i.key_down(*k))).collect(),
            )
        });
        let old_c = self.letters_c;
        if shift_down && self.letters_c >= 12 {
            self.letters_c -= 12;
        }
        if shift_up && self.letters_c <= 96 {
            self.letters_c += 12;
        }
        for (semitone, down) in held {
            let key = old_c + semitone;
            let key_now = self.letters_c + semitone;
            if key > 127 || key_now > 127 {
                continue;
            }
            if Some(key) != self.mouse && (!down || key != key_now) {
                self.release(key, link);
            }
            if down {
                self.press(key_now, link);
            }
        }
    }
}
