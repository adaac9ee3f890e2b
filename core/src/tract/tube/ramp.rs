//! A gliding tube's coefficients at control rate: the shape glides once per period of
//! [`GLIDE_PERIOD`] host samples, and its junctions' coefficients and the scalars that
//! follow the shape ramp linearly, sample by sample, to the values at the period's end.
//!
//! Recomputing every junction (a division and a square root each) on every host sample
//! was most of what a moving vowel cost. The shape's glide itself is a one-pole per
//! section (time constant [`crate::tract::SMOOTHING_TIME_S`]), stepped once per period by the
//! period's coefficient, so the areas at each period's end are those of the per-sample
//! glide. Between two ends each coefficient moves on a straight line: a convex mix of
//! two junctions is passive (`k² + t²` stays at most the loss gain's square) and a mix of
//! two stable lip filters is stable.

use super::JUNCTION_GROUP as GROUP;
use super::coefficients::{Coefficients, EndCoefficients, junctions};
use crate::dsp::simd::Lanes;

/// Host samples per glide period of a tube's shape: a small part of the shape's glide
/// time constant, so that the straight lines between the periods' ends stay close to
/// the one-pole's curve.
pub(super) const GLIDE_PERIOD: usize = 32;

/// The end of the junctions `1..n` rounded up to whole groups: the ramp steps them in
/// whole groups, so that no junction is left to a scalar remainder; those from `n` on
/// have k = t = 0 and steps of 0.
const fn whole_groups_end(n: usize) -> usize {
    1 + (n.saturating_sub(1)).div_ceil(GROUP) * GROUP
}

/// The ramp of one tube's coefficients over a glide period.
#[derive(Clone, Debug)]
pub(super) struct CoefficientRamp {
    /// The junctions' coefficients at the period's end, and their steps per host sample
    /// (index 0 unused, as in the tube's).
    k_end: Vec<f32>,
    t_end: Vec<f32>,
    k_step: Vec<f32>,
    t_step: Vec<f32>,
    /// The areas the targets were computed from, rounded to f32 (a scratch buffer).
    areas_f32: Vec<f32>,
    /// The ends' coefficients at the period's end, and their steps per host sample.
    ends_end: EndCoefficients,
    ends_step: EndCoefficients,
    /// Host samples left in the period's ramp; 0 when none runs.
    left: usize,
}

impl CoefficientRamp {
    /// A ramp for junction arrays of length `len`; none runs.
    pub(super) fn new(len: usize) -> Self {
        let zeros = || vec![0.0f32; len];
        Self {
            k_end: zeros(),
            t_end: zeros(),
            k_step: zeros(),
            t_step: zeros(),
            areas_f32: zeros(),
            ends_end: EndCoefficients::default(),
            ends_step: EndCoefficients::default(),
            left: 0,
        }
    }

    /// Whether a period's ramp runs.
    #[inline(always)]
    pub(super) const fn is_running(&self) -> bool {
        self.left > 0
    }

    /// The junctions' coefficients at the end of the next period (or of an immediate
    /// update): those of the sections `areas`, section 0 sounding with `first_area_m2`,
    /// with the per-step loss gain `g`.
    #[inline(always)]
    pub(super) fn aim(&mut self, areas: &[f64], first_area_m2: f64, g: f64) {
        let n = areas.len();
        for (a32, &a) in self.areas_f32[..n].iter_mut().zip(areas) {
            *a32 = a as f32;
        }
        self.areas_f32[0] = first_area_m2 as f32;
        junctions(&self.areas_f32[..n], g as f32, &mut self.k_end[1..n], &mut self.t_end[1..n]);
    }

    /// Where a test writes the junctions' targets.
    #[cfg(test)]
    fn targets_mut(&mut self) -> (&mut [f32], &mut [f32]) {
        (&mut self.k_end, &mut self.t_end)
    }

    /// Stops the ramp where it is: the coefficients keep their present values.
    pub(super) fn stop(&mut self) {
        self.left = 0;
    }

    /// Jumps to the targets: the junctions `1..n` of `c` take them, and its ends take
    /// `ends`. No ramp runs after it.
    pub(super) fn jump(&mut self, c: &mut Coefficients, n: usize, ends: EndCoefficients) {
        c.k[1..n].copy_from_slice(&self.k_end[1..n]);
        c.t[1..n].copy_from_slice(&self.t_end[1..n]);
        c.set_ends(ends);
        self.left = 0;
    }

    /// Starts the ramp of the junctions `1..n` and the ends of `c` to the targets and
    /// `ends_end` over [`GLIDE_PERIOD`] host samples.
    #[inline(always)]
    pub(super) fn start(&mut self, c: &Coefficients, n: usize, ends_end: EndCoefficients) {
        let (k, t) = (&c.k, &c.t);
        let steps = GLIDE_PERIOD as f32;
        let junctions = self.k_end[1..n].iter().zip(&k[1..n]);
        for (step, (&end, &now)) in self.k_step[1..n].iter_mut().zip(junctions) {
            *step = (end - now) / steps;
        }
        let junctions = self.t_end[1..n].iter().zip(&t[1..n]);
        for (step, (&end, &now)) in self.t_step[1..n].iter_mut().zip(junctions) {
            *step = (end - now) / steps;
        }
        let end = whole_groups_end(n);
        self.k_step[n..end].fill(0.0);
        self.t_step[n..end].fill(0.0);
        self.ends_end = ends_end;
        self.ends_step = ends_end.zip(c.ends, |end, now| (end - now) / GLIDE_PERIOD as f64);
        self.left = GLIDE_PERIOD;
    }

    /// One host sample of the ramp of the junctions `1..n` and the ends of `c`. The
    /// period's last sample lands on the targets exactly.
    #[inline(always)]
    pub(super) fn advance<L: Lanes>(&mut self, c: &mut Coefficients, n: usize, lanes: L) {
        self.left -= 1;
        if self.left == 0 {
            self.jump(c, n, self.ends_end);
            return;
        }
        let end = whole_groups_end(n);
        let k = (&mut c.k[1..end], &self.k_step[1..end]);
        lanes.add_assign_pair(k, (&mut c.t[1..end], &self.t_step[1..end]));
        c.set_ends(c.ends.zip(self.ends_step, |now, step| now + step));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsp::simd::BaselineLanes;

    #[test]
    fn a_ramp_moves_in_equal_steps_and_lands_on_its_targets() {
        let n = 5;
        // A tube's buffers hold a group of lanes beyond its junctions.
        let len = 8 + GROUP;
        let mut ramp = CoefficientRamp::new(len);
        let mut c = Coefficients::new(len, &crate::tract::TubeParams::default());
        let want_k: Vec<f32> = (1..n).map(|j| 0.1 * j as f32).collect();
        let want_t: Vec<f32> = (1..n).map(|j| 1.0 - 0.05 * j as f32).collect();
        let (k_end, t_end) = ramp.targets_mut();
        k_end[1..n].copy_from_slice(&want_k);
        t_end[1..n].copy_from_slice(&want_t);
        let end = EndCoefficients {
            inject: 2.0,
            z_first: 3.0,
            inv_sqrt_z_last: 4.0,
            lips: (-0.5, 0.1, -0.2),
            velum_sides_m2: (1e-4, 2e-4),
        };
        ramp.start(&c, n, end);
        let mut last = c.ends;
        for i in 1..=GLIDE_PERIOD {
            assert!(ramp.is_running());
            ramp.advance(&mut c, n, BaselineLanes);
            let (ends, k2) = (c.ends, c.k[2]);
            let share = i as f64 / GLIDE_PERIOD as f64;
            assert!((ends.inject - 2.0 * share).abs() < 1e-12, "{i}: {ends:?}");
            assert!((f64::from(k2) - 0.2 * share).abs() < 1e-6, "{i}: {k2}");
            assert!(ends.z_first > last.z_first);
            assert_eq!(c.z_first.z, ends.z_first);
            last = ends;
        }
        assert!(!ramp.is_running());
        assert_eq!(last, end);
        assert_eq!(c.k[1..n], want_k[..]);
        assert_eq!(c.t[1..n], want_t[..]);
        // The junctions past the active ones are left alone.
        assert!(c.k[n..].iter().chain(&c.t[n..]).all(|&x| x == 0.0));
    }
}
