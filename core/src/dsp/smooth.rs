//! One-pole smoothing of control values, so that a jump becomes a short glide with no
//! zipper noise or click.

/// Per-sample coefficient of a one-pole smoother of time constant `tau_s` at `rate_hz`
/// (1 for `tau_s` ≤ 0: no smoothing).
pub fn smoothing_coefficient(tau_s: f64, rate_hz: f64) -> f64 {
    if tau_s > 0.0 { 1.0 - (-1.0 / (tau_s * rate_hz)).exp() } else { 1.0 }
}

/// A value gliding exponentially towards its target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnePole {
    value: f64,
    coefficient: f64,
}

impl OnePole {
    /// Starts at `value`, with time constant `tau_s` at `rate_hz`.
    pub fn new(value: f64, tau_s: f64, rate_hz: f64) -> Self {
        Self { value, coefficient: smoothing_coefficient(tau_s, rate_hz) }
    }

    /// One step towards `target`; returns the new value.
    #[inline]
    pub fn next(&mut self, target: f64) -> f64 {
        self.value += self.coefficient * (target - self.value);
        self.value
    }

    /// The current value.
    pub const fn value(&self) -> f64 {
        self.value
    }

    /// Jumps to `value`.
    pub fn set(&mut self, value: f64) {
        self.value = value;
    }
}
