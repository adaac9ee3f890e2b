//! What the source takes on each sample of a piece, worked out for the whole piece before
//! the fold steps through it: the subglottal pressure, the swing the regulated seesaw
//! aims for, the breath on the flow, and the samples before which a fold that fell silent
//! is started again.

use super::source::target_amplitude_m;
use super::{Stage, Voice};
use crate::period::CONTROL_PERIOD;

/// 0, 1, 2, …: a sample's place in a piece as a float, so that a loop over the piece
/// computes its ramps without an integer conversion per sample.
pub(super) const INDEX: [f64; CONTROL_PERIOD] = {
    let mut index = [0.0; CONTROL_PERIOD];
    let mut i = 0;
    while i < CONTROL_PERIOD {
        index[i] = i as f64;
        i += 1;
    }
    index
};

/// The source's inputs for the samples of a piece (at most a control period).
#[derive(Clone, Copy, Debug)]
pub(super) struct PieceInputs {
    /// The subglottal pressure of each sample, Pa.
    pub ps_pa: [f64; CONTROL_PERIOD],
    /// The swing the regulated seesaw aims for on each sample, m.
    pub swing_m: [f64; CONTROL_PERIOD],
    /// The samples (bit `i` for the piece's sample `i`) before which the fold is started
    /// ([`VoiceSource::start`](super::VoiceSource::start)): the pressure of a held note
    /// rose above the phonation threshold.
    pub starts: u64,
}

impl PieceInputs {
    pub(super) const fn new() -> Self {
        Self { ps_pa: [0.0; CONTROL_PERIOD], swing_m: [0.0; CONTROL_PERIOD], starts: 0 }
    }
}

/// The note's pressure through a piece, before the envelope: Ps ramping through the
/// engine's period, at the note's velocity, with the modulation's shimmer ramping through
/// the voice's own period. `k` is a sample's place in the piece.
#[derive(Clone, Copy, Debug)]
pub(super) struct PressureRamp {
    /// Where the piece's first sample lies in the engine's period and in the voice's,
    /// counted from 1, and one over each period's length.
    in_period: f64,
    per_period: f64,
    in_span: f64,
    per_span: f64,
    shimmer: (f64, f64),
    ps: (f64, f64),
    ps_moves: bool,
    velocity_scale: f64,
}

impl PressureRamp {
    /// The ramp of the piece from the voice's next sample.
    pub(super) fn of(voice: &Voice) -> Self {
        let p = &voice.period;
        let c = &p.controls;
        // Where each sample lies in the engine's period (the controls' ramps) and in the
        // voice's own (the modulation's): one over powers of two and the span, exactly;
        // the sample's place counted in floating point (whole numbers, exactly).
        let (ps_a, ps_b) = (c.glottis_start.ps_pa, c.glottis.ps_pa);
        Self {
            in_period: (p.pos + 1) as f64,
            per_period: 1.0 / CONTROL_PERIOD as f64,
            in_span: (p.pos - p.offset + 1) as f64,
            per_span: 1.0 / (CONTROL_PERIOD - p.offset) as f64,
            shimmer: p.pressure_factor,
            ps: (ps_a, ps_b),
            ps_moves: ps_a != ps_b,
            velocity_scale: voice.velocity_scale,
        }
    }

    /// How far sample `k` lies through the voice's own period (the modulation's ramp).
    #[inline]
    pub(super) fn w(&self, k: f64) -> f64 {
        (self.in_span + k) * self.per_span
    }

    /// The shimmer's factor on sample `k`.
    #[inline]
    pub(super) fn shimmer(&self, k: f64) -> f64 {
        let (a, b) = self.shimmer;
        a + (b - a) * self.w(k)
    }

    /// The note's pressure on sample `k` before the envelope, with the shimmer `shimmer`,
    /// Pa: Ps as it is now, at the note's velocity.
    #[inline]
    pub(super) fn ps_note(&self, k: f64, shimmer: f64) -> f64 {
        if !self.ps_moves {
            return self.ps_standing(shimmer);
        }
        let fraction = (self.in_period + k) * self.per_period;
        let (a, b) = self.ps;
        (a + (b - a) * fraction) * self.velocity_scale * shimmer
    }

    /// [`ps_note`](Self::ps_note) of a piece whose Ps stands.
    #[inline]
    fn ps_standing(&self, shimmer: f64) -> f64 {
        self.ps.1 * self.velocity_scale * shimmer
    }

    /// The breath's factor on each sample's flow into `gain` (the voice's aspiration at
    /// the period's glottal length).
    pub(super) fn breath(&self, voice: &mut Voice, gain: &mut [f64]) {
        let ratio = voice.period.length_ratio;
        voice.aspiration.gains(self.in_period, self.per_period, ratio, gain);
    }
}

/// The swing the regulated seesaw aims for on a sample whose pressure across the glottis
/// stands `above_pa` above the phonation threshold, at the envelope's `level`, m: in full
/// while the note is `held`, falling with the level in its release.
#[inline]
pub(super) fn aimed_swing_m(above_pa: f64, level: f64, held: bool) -> f64 {
    target_amplitude_m(above_pa) * if held { 1.0 } else { level }
}

impl Voice {
    /// The source's inputs for the next `n` samples of the period (at most what is left
    /// of it) into `inputs`, and the breath's factor on each sample's flow into `gain`:
    /// the envelope, the pressure at the note's velocity with its ramp and shimmer, the
    /// swing aimed for, and whether the fold is to start. Steps the envelope and the
    /// breath's noise through the samples; the period's place is left to the caller.
    pub(super) fn piece_inputs(&mut self, n: usize, inputs: &mut PieceInputs, gain: &mut [f64]) {
        let ramp = PressureRamp::of(self);
        let threshold_pa = self.period.threshold_pa;
        let index = &INDEX[..n];
        // Pressure: Ps as it is now, at the note's velocity, shaped by the envelope
        // (U ∝ √Ps, so Ps ∝ level² makes the flow follow the level), with shimmer.
        let ps_note = |k: f64| ramp.ps_note(k, ramp.shimmer(k));
        // The regulated seesaw swings in proportion to how far the pressure stands above
        // the phonation threshold, falls silent below it and starts again above.
        let mut voiced = 0u64;
        let held;
        if self.envelope.stage() == Stage::Sustain {
            // A sustained note stays sustained through a piece: its level is 1. Its loop
            // is taken apart for a Ps that stands, so that it runs in lanes whatever the
            // compiler makes of the rest of the function.
            if ramp.ps_moves {
                sustained(inputs, index, threshold_pa, ps_note);
            } else {
                sustained(inputs, index, threshold_pa, |k| ramp.ps_standing(ramp.shimmer(k)));
            }
            for (i, &ps) in inputs.ps_pa[..n].iter().enumerate() {
                voiced |= u64::from(ps - threshold_pa > 0.0) << i;
            }
            held = u64::MAX;
        } else {
            let mut level = [0.0; CONTROL_PERIOD];
            held = self.envelope.levels(&mut level[..n]);
            let samples =
                inputs.ps_pa.iter_mut().zip(&mut inputs.swing_m).zip(index.iter().zip(level));
            for (i, ((ps, swing), (&k, level))) in samples.enumerate() {
                let ps_note = ps_note(k);
                *ps = ps_note * level * level;
                let above_pa = ps_note - threshold_pa;
                *swing = aimed_swing_m(above_pa, level, held >> i & 1 != 0);
                voiced |= u64::from(above_pa > 0.0) << i;
            }
        }
        let voiced_before = (voiced << 1) | u64::from(self.voiced);
        inputs.starts = held & voiced & !voiced_before;
        if n > 0 {
            self.voiced = voiced & (1 << (n - 1)) != 0;
        }
        ramp.breath(self, &mut gain[..n]);
    }
}

/// A sustained piece's pressure and swing on each sample, from `ps_note` of each sample's
/// place `index`.
#[inline(always)]
fn sustained(
    inputs: &mut PieceInputs,
    index: &[f64],
    threshold_pa: f64,
    ps_note: impl Fn(f64) -> f64,
) {
    for ((ps, swing), &k) in inputs.ps_pa.iter_mut().zip(&mut inputs.swing_m).zip(index) {
        *ps = ps_note(k);
        *swing = target_amplitude_m(*ps - threshold_pa);
    }
}
