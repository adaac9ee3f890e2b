//! One-pole smoothing of control values, so that a jump becomes a short glide with no
//! zipper noise or click.

/// Per-sample coefficient of a one-pole smoother of time constant `tau_s` at `rate_hz`
/// (1 for `tau_s` ≤ 0: no smoothing).
pub fn smoothing_coefficient(tau_s: f64, rate_hz: f64) -> f64 {
    if tau_s > 0.0 { 1.0 - (-1.0 / (tau_s * rate_hz)).exp() } else { 1.0 }
}

/// The coefficient of the same one-pole stepped once per `period` samples at `rate_hz`:
/// `period` of its steps in one, `1 − (1 − β)^period`.
pub fn period_coefficient(tau_s: f64, rate_hz: f64, period: usize) -> f64 {
    1.0 - (1.0 - smoothing_coefficient(tau_s, rate_hz)).powi(period as i32)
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

/// A one-pole glide evaluated once per control period, with a straight ramp across each
/// period, that settles exactly on its target.
///
/// [`advance`](Self::advance) moves the period's end value one period's worth of a
/// one-pole of time constant `tau_s` towards the target (the one-pole's exact decay over
/// the period, so the glide's shape does not depend on the period), and snaps it to the
/// target once within `tolerance`: a control that has arrived costs nothing, where a
/// one-pole would creep on for ever. [`at`](Self::at) reads the ramp from the previous
/// period's end to this one's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Glide {
    start: f64,
    end: f64,
    coefficient: f64,
    tolerance: f64,
}

impl Glide {
    /// At rest at `value`, with time constant `tau_s` (0: jumps), a period of
    /// `period_samples` at `rate_hz`, settling within `tolerance`.
    pub fn new(
        value: f64,
        tau_s: f64,
        period_samples: usize,
        rate_hz: f64,
        tolerance: f64,
    ) -> Self {
        let coefficient = if tau_s > 0.0 {
            1.0 - (-(period_samples as f64) / (tau_s * rate_hz)).exp()
        } else {
            1.0
        };
        Self { start: value, end: value, coefficient, tolerance }
    }

    /// Starts the next period towards `target`; returns whether the value moves in it.
    #[inline]
    pub fn advance(&mut self, target: f64) -> bool {
        self.start = self.end;
        let gap = target - self.end;
        if gap.abs() <= self.tolerance {
            self.end = target;
        } else {
            self.end += self.coefficient * gap;
        }
        self.start != self.end
    }

    /// The value `fraction` (0 exclusive to 1 inclusive) of the way through the period.
    #[inline]
    pub fn at(&self, fraction: f64) -> f64 {
        if self.start == self.end {
            self.end
        } else {
            self.start + (self.end - self.start) * fraction
        }
    }

    /// The value at the end of the period.
    pub const fn end(&self) -> f64 {
        self.end
    }

    /// Whether the value stands still in this period.
    pub fn is_still(&self) -> bool {
        self.start == self.end
    }

    /// Jumps to `value` and stays there.
    pub fn jump(&mut self, value: f64) {
        self.start = value;
        self.end = value;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_glide_follows_the_one_pole_at_period_ends_and_settles_exactly() {
        let (fs, period) = (48_000.0, 32);
        let mut glide = Glide::new(0.0, 0.01, period, fs, 1e-9);
        let mut pole = OnePole::new(0.0, 0.01, fs);
        for _ in 0..20 {
            assert!(glide.advance(1.0));
            for _ in 0..period {
                pole.next(1.0);
            }
            assert!((glide.end() - pole.value()).abs() < 1e-12);
            // Straight between the ends.
            assert!((glide.at(0.5) - 0.5 * (glide.start + glide.end)).abs() < 1e-15);
        }
        let mut periods = 0;
        while glide.advance(1.0) {
            periods += 1;
            assert!(periods < 1000);
        }
        assert_eq!(glide.end(), 1.0);
        assert!(glide.is_still());
        assert_eq!(glide.at(0.3), 1.0);
    }

    #[test]
    fn no_time_constant_jumps() {
        let mut glide = Glide::new(2.0, 0.0, 32, 48_000.0, 0.0);
        assert!(glide.advance(5.0));
        assert_eq!(glide.end(), 5.0);
        assert!(!glide.advance(5.0));
    }
}
