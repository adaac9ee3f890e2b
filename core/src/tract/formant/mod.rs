//! The formant filter: a cascade of resonators at a vowel's formant frequencies, fed by
//! the glottal flow, followed by lip radiation.
//!
//! Each resonator is a state-variable filter discretised with the trapezoidal rule
//! (topology-preserving transform; Zavalishin 2012, *The Art of VA Filter Design*, ch. 4),
//! used as a two-pole low-pass: unity gain at DC and a resonance of bandwidth B at F, like
//! the resonators of a cascade formant synthesiser (Klatt 1980), so the cascade gives the
//! relative formant levels of an all-pole vowel spectrum by itself. Why this topology:
//! its two states are the integrator outputs of the analogue filter, so a coefficient
//! change moves the filter to another analogue filter with the same stored energy; a
//! direct-form biquad keeps past outputs instead, which no longer fit the new
//! coefficients and can swell or blow up under fast modulation. The frequency is
//! pre-warped (`g = tan(πF/fs)`), so the resonance sits at F at every sample rate.

mod consonant;
mod klatt;
mod resonator;

use super::radiation::{Differentiator, Radiation};
use super::{Articulation, SMOOTHING_TIME_S, TractError, check_rate, smoothing_coefficient};
use crate::dsp::{Decimator, period_coefficient};
use crate::period::CONTROL_PERIOD;
use crate::voice_type::VoiceType;
use crate::vowel::FormantTarget;
use consonant::Consonant;
use resonator::{Resonator, Tuning};

/// The formant filter runs at the smallest integer multiple of the host rate of at least
/// this rate, Hz: at the host rate from 8 kHz up, and at 8 to 16 kHz below it (8.64 kHz,
/// 7 × 1234.57 Hz), where the flow is interpolated linearly up to it and the output
/// decimated ([`Decimator`]). At a host rate of a few kilohertz the resonators of F2–F5
/// would otherwise all sit at the highest frequency the rate allows (they are held below
/// 0.45 of it), piled on one another.
pub const MIN_FORMANT_RATE_HZ: f64 = 8_000.0;

/// Resonators in the cascade: F1–F3 from the vowel table and two fixed higher ones.
pub const RESONATORS: usize = 5;

pub use crate::voice_type::DEFAULT_HIGHER_FORMANTS_HZ;

/// Formant bandwidth from Hawks & Miller (1995), J. Acoust. Soc. Am. 97(2):1343–1344,
/// eq. (1): a fifth-order polynomial in the formant frequency `f_hz`, one below and one
/// from 500 Hz, scaled by `S = 1 + 0.25·(F0 − 132)/88`. Hz.
pub fn hawks_miller_bandwidth_hz(f_hz: f64, f0_hz: f64) -> f64 {
    const LOW: [f64; 6] =
        [165.327516, -6.73636734e-1, 1.80874446e-3, -4.52201682e-6, 7.49514000e-9, -4.70219241e-12];
    const HIGH: [f64; 6] =
        [15.8146139, 8.10159009e-2, -9.79728215e-5, 5.28725064e-8, -1.07099364e-11, 7.91528509e-16];
    let c = if f_hz < 500.0 { &LOW } else { &HIGH };
    let poly = c.iter().rev().fold(0.0, |acc, &ci| acc * f_hz + ci);
    (1.0 + 0.25 * (f0_hz - 132.0) / 88.0) * poly
}

/// The reference F0 of the Hawks & Miller formula, Hz (scale factor 1); the vowel table's
/// bandwidths are evaluated there.
pub const HAWKS_MILLER_REFERENCE_F0_HZ: f64 = 132.0;

/// Parameters of the formant filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FormantParams {
    /// F4 and F5, Hz (bandwidths from [`hawks_miller_bandwidth_hz`] at the reference F0).
    pub higher_formants_hz: [f64; 2],
    /// How the filtered flow becomes the output pressure.
    pub radiation: Radiation,
}

impl Default for FormantParams {
    fn default() -> Self {
        Self { higher_formants_hz: DEFAULT_HIGHER_FORMANTS_HZ, radiation: Radiation::default() }
    }
}

/// ln F1–F3 and ln B1–B3 of `t` (each at least 1 Hz), the coordinates of the morph.
fn log_formants(t: &FormantTarget) -> [f64; 6] {
    let f = t.frequencies_hz;
    let b = t.bandwidths_hz;
    [f[0], f[1], f[2], b[0], b[1], b[2]].map(|v| v.max(1.0).ln())
}

/// A cascade formant filter fed by the glottal flow.
///
/// [`tick`](Self::tick) takes U in m³/s and returns the radiated pressure, Pa; it and the
/// setters never allocate, lock or panic.
#[derive(Clone, Debug)]
pub struct FormantFilter {
    params: FormantParams,
    fs_hz: f64,
    /// The internal rate over the host rate (see [`MIN_FORMANT_RATE_HZ`]).
    factor: usize,
    /// The last host sample of flow, m³/s (the interpolation up starts from it).
    u_prev: f64,
    /// Down to the host rate, if `factor` > 1.
    decimator: Option<Decimator>,
    /// The formants' glide per host sample and per glide period of [`CONTROL_PERIOD`]
    /// host samples (a one-pole of time constant [`SMOOTHING_TIME_S`], stepped once a
    /// period).
    beta_sample: f64,
    beta: f64,
    freq: [f64; RESONATORS],
    bw: [f64; RESONATORS],
    target_freq: [f64; RESONATORS],
    target_bw: [f64; RESONATORS],
    /// The two ends of the last morph, and the logarithms of their F1–F3 and B1–B3: a
    /// voice sets the morph on every sample while it moves, between the same two vowels.
    morph_ends: [FormantTarget; 2],
    log_ends: [[f64; 6]; 2],
    /// The formants glide or their resonators ramp (the tick's one test), and the
    /// formants are still on their way after the present glide period.
    gliding: bool,
    formants_moving: bool,
    /// The resonators' tunings now and at the end of the glide period, and what they
    /// approach on the way (see [`glide`](Self::glide)); the host samples left in the
    /// period's ramp (0: none runs).
    tuning: [Tuning; RESONATORS],
    tuning_end: [Tuning; RESONATORS],
    tuning_asymptote: [Tuning; RESONATORS],
    ramp_left: usize,
    resonators: [Resonator; RESONATORS],
    radiate: Differentiator,
    /// The consonant the articulation sets: the loci, the closure, the nose and the
    /// parallel branch ([`set_articulation`](Self::set_articulation)); boxed, since a
    /// vowel does not touch it.
    consonant: Box<Consonant>,
    /// The last host sample of the frication source, Pa (as `u_prev`).
    p_prev: f64,
}

impl FormantFilter {
    /// A formant filter at `fs_hz` set to `target`.
    pub fn new(
        fs_hz: f64,
        params: FormantParams,
        target: &FormantTarget,
    ) -> Result<Self, TractError> {
        check_rate(fs_hz)?;
        let [f4, f5] = params.higher_formants_hz;
        if !(f4.is_finite() && f5.is_finite() && 1000.0 <= f4 && f4 < f5 && f5 <= 10_000.0) {
            return Err(TractError::Param { name: "higher_formants_hz", value: f4 });
        }
        if !params.radiation.is_valid() {
            return Err(TractError::Param {
                name: "radiation",
                value: params.radiation.listener_distance_m,
            });
        }
        let factor = internal_factor(fs_hz);
        let rate_hz = fs_hz * factor as f64;
        let consonants = klatt::table()?;
        let mut filter = Self {
            params,
            fs_hz,
            factor,
            u_prev: 0.0,
            decimator: (factor > 1).then(|| Decimator::new(factor)),
            beta_sample: smoothing_coefficient(SMOOTHING_TIME_S, fs_hz),
            beta: period_coefficient(SMOOTHING_TIME_S, fs_hz, CONTROL_PERIOD),
            freq: [0.0; RESONATORS],
            bw: [0.0; RESONATORS],
            target_freq: [0.0; RESONATORS],
            target_bw: [0.0; RESONATORS],
            morph_ends: [*target; 2],
            log_ends: [log_formants(target); 2],
            gliding: false,
            formants_moving: false,
            tuning: [(0.0, 0.0); RESONATORS],
            tuning_end: [(0.0, 0.0); RESONATORS],
            tuning_asymptote: [(0.0, 0.0); RESONATORS],
            ramp_left: 0,
            resonators: [Resonator::default(); RESONATORS],
            radiate: Differentiator::new(params.radiation, rate_hz),
            consonant: Box::new(Consonant::new(
                consonants,
                rate_hz,
                params.radiation.listener_distance_m,
            )),
            p_prev: 0.0,
        };
        filter.set_morph(target, target, 0.0);
        filter.freq = filter.target_freq;
        filter.bw = filter.target_bw;
        filter.update();
        filter.gliding = false;
        Ok(filter)
    }

    /// Host sample rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.fs_hz
    }

    /// Rate the filter runs at (an integer multiple of the host rate), Hz.
    pub fn internal_rate_hz(&self) -> f64 {
        self.fs_hz * self.factor as f64
    }

    /// What the discretisation delays the sound by at low frequencies, host samples: the
    /// half step (at the internal rate) of the first difference that radiates the flow,
    /// and the decimator's group delay where there is one. The resonators, discretised
    /// with the trapezoidal rule, add no delay of their own (the rule maps the analogue
    /// filter's phase onto a warped frequency axis; their group delay is the resonances'),
    /// nor does the linear interpolation up (its last step of each host sample is that
    /// sample).
    pub fn delay_samples(&self) -> f64 {
        let decimator = self.decimator.as_ref().map_or(0.0, Decimator::delay_samples);
        (decimator + 0.5) / self.factor as f64
    }

    /// Current resonator frequencies F1–F5 of the vowel, Hz (a consonant's loci move the
    /// resonators from them: [`set_articulation`](Self::set_articulation)).
    pub fn frequencies_hz(&self) -> [f64; RESONATORS] {
        self.freq
    }

    /// Current resonator bandwidths B1–B5 of the vowel, Hz.
    pub fn bandwidths_hz(&self) -> [f64; RESONATORS] {
        self.bw
    }

    /// Changes the sample rate, keeping the formants (and the filter states). Allocates
    /// if the internal rate's factor changes.
    pub fn set_sample_rate(&mut self, fs_hz: f64) -> Result<(), TractError> {
        check_rate(fs_hz)?;
        let factor = internal_factor(fs_hz);
        if factor != self.factor {
            self.factor = factor;
            self.decimator = (factor > 1).then(|| Decimator::new(factor));
        }
        self.fs_hz = fs_hz;
        self.beta_sample = smoothing_coefficient(SMOOTHING_TIME_S, fs_hz);
        self.beta = period_coefficient(SMOOTHING_TIME_S, fs_hz, CONTROL_PERIOD);
        self.ramp_left = 0;
        self.radiate = Differentiator::new(self.params.radiation, self.internal_rate_hz());
        self.consonant.set_rate(self.internal_rate_hz());
        self.update();
        Ok(())
    }

    /// Sets the voice whose consonants the filter sings: Klatt's frequencies (a man's)
    /// scaled by the voice's over a man's (17 cm over its tract length, as
    /// [`VoiceType::higher_formants_hz`] scales F4 and F5), its tract's lengths, areas and
    /// volume scaled with it; from the next [`set_articulation`](Self::set_articulation).
    pub fn set_voice(&mut self, voice: VoiceType) {
        self.consonant.set_voice(voice);
    }

    /// Takes the articulation of the control period beginning (see [`Articulation`] and
    /// the `consonant` module): the phoneme's loci (by the degree it is reached), the
    /// constriction's share of the flow and the walls' voice bar, the velum's nasal pair
    /// and the closed mouth's antiresonance, and the phoneme's frication spectrum for the
    /// source given to [`tick_with_frication`](Self::tick_with_frication). Gains ramp over
    /// [`CONTROL_PERIOD`](crate::period::CONTROL_PERIOD) host samples. With
    /// [`Articulation::VOWEL`] nothing runs beyond the vowel's cascade. Never allocates.
    pub fn set_articulation(&mut self, articulation: &Articulation) {
        if self.consonant.set(articulation, self.params.higher_formants_hz) {
            self.update();
        }
    }

    /// Glides to `target` (over [`SMOOTHING_TIME_S`]).
    pub fn set_target(&mut self, target: &FormantTarget) {
        self.set_morph(target, target, 0.0);
    }

    /// Glides to formants interpolated between `a` and `b`: `x` = 0 gives `a`, 1 gives `b`
    /// (clamped). Frequencies and bandwidths are interpolated on a log scale (equal
    /// ratios per step, as pitch is heard).
    pub fn set_morph(&mut self, a: &FormantTarget, b: &FormantTarget, x: f64) {
        let x = if x.is_finite() { x.clamp(0.0, 1.0) } else { 0.0 };
        if [*a, *b] != self.morph_ends {
            self.morph_ends = [*a, *b];
            self.log_ends = [log_formants(a), log_formants(b)];
        }
        let [la, lb] = &self.log_ends;
        let mix = |i: usize| ((1.0 - x) * la[i] + x * lb[i]).exp();
        let [f4, f5] = self.params.higher_formants_hz;
        let hm = |f| hawks_miller_bandwidth_hz(f, HAWKS_MILLER_REFERENCE_F0_HZ);
        for i in 0..3 {
            self.target_freq[i] = mix(i);
            self.target_bw[i] = mix(3 + i);
        }
        self.target_freq[3] = f4;
        self.target_freq[4] = f5;
        self.target_bw[3] = hm(f4);
        self.target_bw[4] = hm(f5);
        self.gliding = true;
    }

    /// Glides F4 and F5 to `hz` (clamped to the range [`FormantFilter::new`] accepts,
    /// 1–10 kHz, F5 above F4).
    pub fn set_higher_formants_hz(&mut self, hz: [f64; 2]) {
        let f4 = if hz[0].is_finite() { hz[0].clamp(1000.0, 9_000.0) } else { 3500.0 };
        let f5 = if hz[1].is_finite() { hz[1].clamp(f4 + 100.0, 10_000.0) } else { f4 + 1000.0 };
        self.params.higher_formants_hz = [f4, f5];
        let hm = |f| hawks_miller_bandwidth_hz(f, HAWKS_MILLER_REFERENCE_F0_HZ);
        self.target_freq[3..].copy_from_slice(&[f4, f5]);
        self.target_bw[3..].copy_from_slice(&[hm(f4), hm(f5)]);
        self.gliding = true;
    }

    /// Moves the mix between the two vowels of the last [`set_morph`](Self::set_morph),
    /// 0 = the first, 1 = the second.
    pub fn set_morph_position(&mut self, x: f64) {
        let [a, b] = self.morph_ends;
        self.set_morph(&a, &b, x);
    }

    /// Silence inside; the formants and the articulation's gains jump to their targets.
    pub fn reset(&mut self) {
        self.consonant.reset();
        self.p_prev = 0.0;
        self.resonators.iter_mut().for_each(Resonator::reset);
        self.radiate.reset();
        self.u_prev = 0.0;
        if let Some(d) = &mut self.decimator {
            d.clear();
        }
        self.freq = self.target_freq;
        self.bw = self.target_bw;
        self.gliding = false;
        self.ramp_left = 0;
        self.update();
    }

    /// One sample: glottal flow `u_m3_per_s` in, radiated pressure out, Pa.
    #[inline]
    pub fn tick(&mut self, u_m3_per_s: f64) -> f64 {
        if self.consonant.active() {
            return self.tick_consonant(u_m3_per_s, 0.0);
        }
        self.tick_vowel(u_m3_per_s)
    }

    /// One sample with the frication source `frication_pa` (the turbulence source's
    /// pressure at the constriction, Pa) beside the flow: it sounds through the parallel
    /// branch while the articulation's phoneme has a frication spectrum, and is ignored
    /// otherwise.
    #[inline]
    pub fn tick_with_frication(&mut self, u_m3_per_s: f64, frication_pa: f64) -> f64 {
        if self.consonant.active() {
            return self.tick_consonant(u_m3_per_s, frication_pa);
        }
        self.p_prev = frication_pa;
        self.tick_vowel(u_m3_per_s)
    }

    /// Renders `out.len()` samples from the flow and the frication source (see
    /// [`tick_with_frication`](Self::tick_with_frication)).
    #[inline]
    pub fn render_with_frication(
        &mut self,
        u_m3_per_s: &[f64],
        frication_pa: &[f64],
        out: &mut [f64],
    ) {
        // Only an articulation starts the consonant path, so a block that starts without
        // it is a vowel's throughout.
        if !self.consonant.active() {
            if let Some(&p) = frication_pa[..out.len().min(frication_pa.len())].last() {
                self.p_prev = p;
            }
            return self.render_vowel(u_m3_per_s, out);
        }
        for ((o, &u), &p) in out.iter_mut().zip(u_m3_per_s).zip(frication_pa) {
            *o = self.tick_consonant(u, p);
        }
    }

    /// [`render`](Self::render) of a vowel's block.
    #[inline]
    fn render_vowel(&mut self, u_m3_per_s: &[f64], out: &mut [f64]) {
        for (o, &u) in out.iter_mut().zip(u_m3_per_s) {
            *o = self.tick_vowel(u);
        }
    }

    /// A sample of the cascade alone: a vowel.
    #[inline(always)]
    fn tick_vowel(&mut self, u_m3_per_s: f64) -> f64 {
        if self.gliding {
            self.glide();
        }
        let u = if u_m3_per_s.is_finite() { u_m3_per_s } else { 0.0 };
        let Some(decimator) = &mut self.decimator else {
            return Self::step(&mut self.resonators, &mut self.radiate, u);
        };
        let step = 1.0 / self.factor as f64;
        for m in 1..=self.factor {
            // Linear interpolation up to the internal rate: its images lie above the host
            // band and the decimator removes them.
            let ui = self.u_prev + (u - self.u_prev) * (m as f64 * step);
            decimator.push(Self::step(&mut self.resonators, &mut self.radiate, ui));
        }
        self.u_prev = u;
        decimator.output()
    }

    /// A sample with the articulation's consonant: the flow through the nose's filters,
    /// the cascade and the outlets, and the frication source through the parallel branch.
    fn tick_consonant(&mut self, u_m3_per_s: f64, frication_pa: f64) -> f64 {
        if self.gliding {
            self.glide();
        }
        self.consonant.advance();
        let u = if u_m3_per_s.is_finite() { u_m3_per_s } else { 0.0 };
        let p = if frication_pa.is_finite() { frication_pa } else { 0.0 };
        let c = &mut self.consonant;
        let Some(decimator) = &mut self.decimator else {
            return Self::step_consonant(&mut self.resonators, &mut self.radiate, c, u, p);
        };
        let step = 1.0 / self.factor as f64;
        for m in 1..=self.factor {
            let w = m as f64 * step;
            let ui = self.u_prev + (u - self.u_prev) * w;
            let pi = self.p_prev + (p - self.p_prev) * w;
            decimator.push(Self::step_consonant(
                &mut self.resonators,
                &mut self.radiate,
                c,
                ui,
                pi,
            ));
        }
        self.u_prev = u;
        self.p_prev = p;
        decimator.output()
    }

    /// One step of [`tick_consonant`](Self::tick_consonant) at the internal rate.
    #[inline]
    fn step_consonant(
        resonators: &mut [Resonator; RESONATORS],
        radiate: &mut Differentiator,
        consonant: &mut Consonant,
        u: f64,
        p: f64,
    ) -> f64 {
        let mut y = consonant.nasalise(u);
        for r in resonators {
            y = r.tick(y);
        }
        radiate.tick(consonant.outlets(y, u)) + consonant.fricate(p)
    }

    /// Renders `out.len()` samples from the flow `u_m3_per_s` (see [`tick`](Self::tick)).
    #[inline]
    pub fn render(&mut self, u_m3_per_s: &[f64], out: &mut [f64]) {
        if !self.consonant.active() {
            return self.render_vowel(u_m3_per_s, out);
        }
        for (o, &u) in out.iter_mut().zip(u_m3_per_s) {
            *o = self.tick_consonant(u, 0.0);
        }
    }

    /// One step at the internal rate: the cascade, then the radiation.
    #[inline]
    fn step(resonators: &mut [Resonator; RESONATORS], radiate: &mut Differentiator, u: f64) -> f64 {
        let mut y = u;
        for r in resonators {
            y = r.tick(y);
        }
        radiate.tick(y)
    }

    /// One host sample of the glide: at a glide period's start the formants move one
    /// period towards their targets and the resonators' tunings aim at theirs; each
    /// sample the tunings take the one-pole's step of the formants' glide towards the
    /// asymptote that lands them on the period's end on its last sample, so that they
    /// follow the formants' curve within the period, not a straight line. Recomputing
    /// every resonator (a tangent each) on every sample was most of what a moving vowel
    /// cost.
    #[inline]
    fn glide(&mut self) {
        if self.ramp_left == 0 {
            self.glide_period();
        }
        self.ramp_left -= 1;
        if self.ramp_left == 0 {
            self.tuning = self.tuning_end;
            self.gliding = self.formants_moving;
        } else {
            let b = self.beta_sample;
            for (t, a) in self.tuning.iter_mut().zip(&self.tuning_asymptote) {
                *t = (t.0 + b * (a.0 - t.0), t.1 + b * (a.1 - t.1));
            }
        }
        for (r, &t) in self.resonators.iter_mut().zip(&self.tuning) {
            r.tune(t);
        }
    }

    /// The start of a glide period: the formants one period on, and the ramp to their
    /// tunings.
    fn glide_period(&mut self) {
        let b = self.beta;
        let mut moving = false;
        for i in 0..RESONATORS {
            for (cur, tgt) in
                [(&mut self.freq[i], self.target_freq[i]), (&mut self.bw[i], self.target_bw[i])]
            {
                let d = tgt - *cur;
                if d.abs() > 1e-6 * tgt {
                    *cur += b * d;
                    moving = true;
                } else {
                    *cur = tgt;
                }
            }
        }
        self.formants_moving = moving;
        self.tuning_end = self.tunings();
        self.ramp_left = CONTROL_PERIOD;
        self.aim_ramp();
    }

    /// The asymptote that the one-pole's steps from the tunings now reach the period's
    /// end on in the samples left, `L`: `(end − now·q^L)/(1 − q^L)`, `q = 1 − β`.
    fn aim_ramp(&mut self) {
        let q_left = (1.0 - self.beta_sample).powi(self.ramp_left as i32);
        let inv = 1.0 / (1.0 - q_left);
        let asymptote = |now: f64, end: f64| (end - now * q_left) * inv;
        let tunings = self.tuning_asymptote.iter_mut().zip(&self.tuning).zip(&self.tuning_end);
        for ((a, t), e) in tunings {
            *a = (asymptote(t.0, e.0), asymptote(t.1, e.1));
        }
    }

    /// The resonators for the present formants and the articulation's loci: at once, or,
    /// while a glide period's ramp runs, as the end it ramps to over the samples left.
    fn update(&mut self) {
        self.tuning_end = self.tunings();
        if self.ramp_left > 0 {
            self.aim_ramp();
            return;
        }
        self.tuning = self.tuning_end;
        for (r, &t) in self.resonators.iter_mut().zip(&self.tuning) {
            r.tune(t);
        }
    }

    /// The resonators' tunings for the present formants and the articulation's loci.
    fn tunings(&self) -> [Tuning; RESONATORS] {
        let rate_hz = self.internal_rate_hz();
        let mut tunings = [(0.0, 0.0); RESONATORS];
        if let Some(&(loci, d, opening)) = self.consonant.loci() {
            // F1–F3 and B1–B3 towards the consonant's: F1 as the cavity behind the opening
            // resonates (`consonant::first_formant_hz`), the rest in Hz.
            for i in 0..RESONATORS {
                let (f, b) = if i < 3 {
                    let f = if i == 0 {
                        consonant::first_formant_hz(self.freq[0], loci[0], opening)
                    } else {
                        self.freq[i] + d * (loci[i] - self.freq[i])
                    };
                    (f, self.bw[i] + d * (loci[3 + i] - self.bw[i]))
                } else {
                    (self.freq[i], self.bw[i])
                };
                tunings[i] = Resonator::tuning(f, b, rate_hz);
            }
            return tunings;
        }
        for (i, t) in tunings.iter_mut().enumerate() {
            *t = Resonator::tuning(self.freq[i], self.bw[i], rate_hz);
        }
        tunings
    }
}

/// The internal rate's factor at the host rate `fs_hz` (see [`MIN_FORMANT_RATE_HZ`]).
fn internal_factor(fs_hz: f64) -> usize {
    // The host rate is checked (1 kHz or more): at most 8.
    (MIN_FORMANT_RATE_HZ / fs_hz).ceil().max(1.0) as usize
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vowel::{Speaker, Vowel, VowelData};

    /// A glide from /ɑ/ to /i/ through the formant filter: on every sample the resonators'
    /// tunings lie within 0.1% of those of the formants a one-pole per sample gives (the
    /// glide stepped once a period, the tunings ramped along its curve in between; a
    /// formant's just-noticeable difference is 3–5%, Flanagan 1955, JASA 27:613), and on
    /// each period's last sample within 10⁻¹⁰ of them.
    #[test]
    fn the_glide_follows_the_formants_one_pole_on_every_sample() {
        let d = VowelData::builtin().unwrap();
        let (from, to) = (d.formants(Vowel::Aa), d.formants(Vowel::Iy));
        for fs in [44_100.0, 48_000.0, 96_000.0] {
            let mut f = FormantFilter::new(fs, FormantParams::default(), from).unwrap();
            f.set_target(to);
            let beta = smoothing_coefficient(SMOOTHING_TIME_S, fs);
            let (mut freq, mut bw) = (f.freq, f.bw);
            let (mut worst, mut worst_end) = (0.0f64, 0.0f64);
            for n in 1..=(0.1 * fs) as usize {
                f.tick(0.0);
                for i in 0..RESONATORS {
                    freq[i] += beta * (f.target_freq[i] - freq[i]);
                    bw[i] += beta * (f.target_bw[i] - bw[i]);
                    let (g, k) = Resonator::tuning(freq[i], bw[i], f.internal_rate_hz());
                    let (tg, tk) = f.tuning[i];
                    let off = ((tg / g - 1.0).abs()).max((tk / k - 1.0).abs());
                    worst = worst.max(off);
                    if n % CONTROL_PERIOD == 0 {
                        worst_end = worst_end.max(off);
                    }
                }
            }
            println!(
                "{fs} Hz: tunings within {worst:.1e} of the one-pole's, {worst_end:.1e} at the periods' ends"
            );
            assert!(worst < 1e-3 && worst_end < 1e-10, "{fs}: {worst:e} {worst_end:e}");
        }
    }

    #[test]
    fn table_bandwidths_are_the_hawks_miller_formula() {
        let d = VowelData::builtin().unwrap();
        // Each group at its F0: the formula's reference for the men, Peterson & Barney's
        // mean F0 for the women and the children.
        let groups = [(Speaker::Man, HAWKS_MILLER_REFERENCE_F0_HZ), (Speaker::Woman, 223.0)];
        for ((speaker, f0), v) in groups
            .into_iter()
            .chain([(Speaker::Child, 264.0)])
            .flat_map(|g| Vowel::ALL.map(|v| (g, v)))
        {
            let t = d.speaker_formants(speaker, v);
            for k in 0..3 {
                let b = hawks_miller_bandwidth_hz(t.frequencies_hz[k], f0);
                assert!(
                    (b - t.bandwidths_hz[k]).abs() <= 0.05 + 1e-9,
                    "{speaker} {v} B{}: {b} vs {}",
                    k + 1,
                    t.bandwidths_hz[k]
                );
            }
        }
    }
}
