//! The shape's glide: the areas the tube sounds with move towards their targets, the
//! laid shapes mixed at the morph position, with a one-pole smoother of time constant
//! [`SMOOTHING_TIME_S`], stepped once per glide period (see `ramp`), so that a jump of
//! vowel or length is a short, click-free sweep.

use super::layout::Layout;
use super::ramp::GLIDE_PERIOD;
use crate::dsp::period_coefficient;
use crate::tract::SMOOTHING_TIME_S;

/// The areas of the sections and of the lips, where they are and where they glide to.
#[derive(Clone, Debug)]
pub(super) struct Glide {
    /// The areas sounding, m².
    area: Vec<f64>,
    /// The areas they glide to, m².
    target: Vec<f64>,
    lip_area: f64,
    lip_target: f64,
    /// The mix of the two laid shapes, 0 = the first, 1 = the second.
    morph: f64,
    /// Whether the areas are still on their way.
    gliding: bool,
    /// The one-pole coefficient per glide period of [`GLIDE_PERIOD`] host samples:
    /// `1 − (1 − β)^P` for the per-sample β of [`SMOOTHING_TIME_S`].
    beta_period: f64,
}

impl Glide {
    /// Still areas for up to `len` sections at the host rate `fs_hz`.
    pub fn new(len: usize, fs_hz: f64) -> Self {
        Self {
            area: vec![0.0; len],
            target: vec![0.0; len],
            lip_area: 0.0,
            lip_target: 0.0,
            morph: 0.0,
            gliding: false,
            beta_period: period_coefficient(SMOOTHING_TIME_S, fs_hz, GLIDE_PERIOD),
        }
    }

    /// The areas sounding, m² (the first `n` of the grid's).
    pub fn areas(&self) -> &[f64] {
        &self.area
    }

    pub const fn lip_area_m2(&self) -> f64 {
        self.lip_area
    }

    pub const fn morph(&self) -> f64 {
        self.morph
    }

    pub const fn gliding(&self) -> bool {
        self.gliding
    }

    /// Starts the areas on their way (to targets that moved).
    pub fn start(&mut self) {
        self.gliding = true;
    }

    /// Takes the mix `x` between the two shapes, clamped to 0–1 (0 if not a number).
    pub fn set_morph(&mut self, x: f64) {
        self.morph = if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.0 };
    }

    /// The targets: the layout's two shapes mixed at the morph position; and the areas
    /// start towards them.
    #[inline(always)]
    pub fn aim(&mut self, layout: &Layout) {
        let x = self.morph;
        let [a, b] = layout.laid();
        let sections = a.sections_m2.iter().zip(b.sections_m2);
        for (t, (&va, &vb)) in self.target.iter_mut().zip(sections) {
            *t = (1.0 - x) * va + x * vb;
        }
        self.lip_target = (1.0 - x) * a.lips_m2 + x * b.lips_m2;
        self.gliding = true;
    }

    /// Jumps to the targets of the first `n` sections.
    pub fn snap(&mut self, n: usize) {
        self.area[..n].copy_from_slice(&self.target[..n]);
        self.lip_area = self.lip_target;
        self.gliding = false;
    }

    /// Moves the first `n` areas one glide period towards their targets; whether any is
    /// still on its way.
    #[inline(always)]
    pub fn period(&mut self, n: usize) -> bool {
        let b = self.beta_period;
        let mut moving = false;
        // Without branches, so that the loop runs in lanes.
        for (a, &t) in self.area[..n].iter_mut().zip(&self.target[..n]) {
            let d = t - *a;
            let far = d.abs() > 1e-7 * t;
            *a = if far { *a + b * d } else { t };
            moving |= far;
        }
        let d = self.lip_target - self.lip_area;
        if d.abs() > 1e-7 * self.lip_target {
            self.lip_area += b * d;
            moving = true;
        } else {
            self.lip_area = self.lip_target;
        }
        self.gliding = moving;
        moving
    }

    /// A section added at the glottis end of `n`: the areas move up one, and the new
    /// first section continues the old one.
    pub fn add_section(&mut self, n: usize) {
        self.area.copy_within(0..n, 1);
    }

    /// Section 0 of `n` dropped: the areas move down one.
    pub fn drop_section(&mut self, n: usize) {
        self.area.copy_within(1..n, 0);
    }
}
