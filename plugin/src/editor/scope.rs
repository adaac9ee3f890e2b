//! The scope: the last cycles of U, X1 and X2 of the voice in focus, triggered on X1 so
//! that a steady note stands still.

use egui::{Color32, Pos2, Rect, Sense, Stroke, Ui, Vec2, pos2};
use fulcrum_core::monitor::ScopeFrame;
use fulcrum_core::voice::midi_to_hz;

use super::{ENTRY, EXIT, FLOW};

/// Frames kept: at 192 kHz, four cycles of a 100 Hz note.
const HISTORY: usize = 8192;

/// Cycles shown.
const CYCLES: f32 = 3.0;

/// The latest frames, oldest first once full (a ring).
pub struct History {
    frames: Vec<ScopeFrame>,
    next: usize,
    full: bool,
}

impl History {
    /// Empty.
    pub fn new() -> Self {
        Self { frames: vec![ScopeFrame::default(); HISTORY], next: 0, full: false }
    }

    /// Adds the newest frame.
    pub fn push(&mut self, f: ScopeFrame) {
        self.frames[self.next] = f;
        self.next = (self.next + 1) % HISTORY;
        self.full |= self.next == 0;
    }

    /// Frames held.
    fn len(&self) -> usize {
        if self.full { HISTORY } else { self.next }
    }

    /// Frame `i` counting from the oldest held.
    fn get(&self, i: usize) -> ScopeFrame {
        let start = if self.full { self.next } else { 0 };
        self.frames[(start + i) % HISTORY]
    }

    /// The newest frame, if any.
    pub fn latest(&self) -> Option<ScopeFrame> {
        (self.len() > 0).then(|| self.get(self.len() - 1))
    }

    /// The frames to show: about [`CYCLES`] cycles at `fs_hz`, starting at a rising
    /// crossing of X1 through the middle of its swing.
    fn window(&self, fs_hz: f32) -> Vec<ScopeFrame> {
        let n = self.len();
        let Some(last) = self.latest() else { return Vec::new() };
        let f0 = midi_to_hz(f64::from(last.key)) as f32;
        let period = if fs_hz > 0.0 && f0 > 0.0 { fs_hz / f0 } else { 256.0 };
        let want = ((CYCLES * period) as usize).clamp(32, n / 2 + 1).min(n);
        // Search one period before the window's end position for the trigger.
        let end = n - want;
        let start = end.saturating_sub(period as usize + 1);
        let (lo, hi) = (start..n)
            .map(|i| self.get(i).x1_m)
            .fold((f32::MAX, f32::MIN), |(l, h), x| (l.min(x), h.max(x)));
        let mid = 0.5 * (lo + hi);
        let trigger = (start + 1..=end)
            .rev()
            .find(|&i| self.get(i - 1).x1_m < mid && self.get(i).x1_m >= mid)
            .unwrap_or(end);
        (trigger..(trigger + want).min(n)).map(|i| self.get(i)).collect()
    }
}

/// Draws U above, X1 and X2 below, in `size`.
pub fn draw(ui: &mut Ui, history: &History, fs_hz: f32, size: Vec2) {
    let (response, painter) = ui.allocate_painter(size, Sense::hover());
    let rect = response.rect;
    painter.rect_filled(rect, 4.0, Color32::from_gray(18));
    let frames = history.window(fs_hz);
    let split = rect.top() + rect.height() * 0.5;
    let top = Rect::from_min_max(rect.min, pos2(rect.right(), split - 4.0)).shrink(6.0);
    let bottom = Rect::from_min_max(pos2(rect.left(), split + 4.0), rect.max).shrink(6.0);
    let text = |p: Pos2, s: String, c: Color32| {
        painter.text(p, egui::Align2::LEFT_TOP, s, egui::FontId::monospace(11.0), c);
    };
    if frames.len() < 2 {
        text(top.left_top(), "silent: play a note".to_owned(), Color32::GRAY);
        return;
    }
    let (u_max, x_max) = frames.iter().fold((1e-7f32, 1e-5f32), |(u, x), f| {
        (u.max(f.u_m3_per_s), x.max(f.x1_m.abs()).max(f.x2_m.abs()))
    });
    let n = frames.len() as f32 - 1.0;
    let to_x = |i: usize, r: &Rect| r.left() + r.width() * i as f32 / n;
    let u_line: Vec<Pos2> = frames
        .iter()
        .enumerate()
        .map(|(i, f)| pos2(to_x(i, &top), top.bottom() - top.height() * f.u_m3_per_s / u_max))
        .collect();
    let centre = bottom.center().y;
    let x_line = |g: fn(&ScopeFrame) -> f32| -> Vec<Pos2> {
        frames
            .iter()
            .enumerate()
            .map(|(i, f)| pos2(to_x(i, &bottom), centre - 0.5 * bottom.height() * g(f) / x_max))
            .collect()
    };
    let grid = Stroke::new(1.0, Color32::from_gray(50));
    painter.line_segment([top.left_bottom(), top.right_bottom()], grid);
    painter.line_segment([pos2(bottom.left(), centre), pos2(bottom.right(), centre)], grid);
    painter.line(u_line, Stroke::new(1.6, FLOW));
    painter.line(x_line(|f| f.x1_m), Stroke::new(1.4, ENTRY));
    painter.line(x_line(|f| f.x2_m), Stroke::new(1.4, EXIT));
    let ms = if fs_hz > 0.0 { 1e3 * n / fs_hz } else { 0.0 };
    text(top.left_top(), format!("U  peak {:.0} cm³/s", u_max * 1e6), FLOW);
    text(bottom.left_top(), format!("X1  ±{:.2} mm", x_max * 1e3), ENTRY);
    text(bottom.left_top() + egui::vec2(110.0, 0.0), "X2".to_owned(), EXIT);
    text(bottom.right_bottom() - egui::vec2(70.0, 12.0), format!("{ms:.1} ms"), Color32::GRAY);
}
