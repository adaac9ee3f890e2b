//! The waves in the tube and one step of them at the internal rate: the glottal end
//! (with the fractional delay of the first section's extra length), the scattering of
//! every junction, the lips and the radiation of the flow out of them.

use super::JUNCTION_GROUP;
use super::coefficients::Coefficients;
use super::coupling::GlottalEnd;
use super::layout::Grid;
use super::nose::Nose;
use crate::dsp::simd::Lanes;
use crate::tract::radiation::{Differentiator, LipReflection, Radiation};

/// The state of the tube's waves.
#[derive(Clone, Debug)]
pub(super) struct Waves {
    /// Right-going wave arriving at the lip end of each section (f32, as the junctions'
    /// coefficients; see [`Steps::step`]).
    fwd: Vec<f32>,
    /// Left-going wave arriving at the glottis end of each section.
    bwd: Vec<f32>,
    ends: Ends,
    /// The glottal end when the glottis hears the tract (see `super::Tube::set_coupled`).
    pub glottal_end: GlottalEnd,
    /// The nasal branch at the velum, boxed so that a tube is not much larger than the
    /// other tracts.
    pub nose: Box<Nose>,
    /// The noise's low-pass (see [`NoiseFilter`]).
    pub noise_filter: NoiseFilter,
}

/// The low-pass the turbulence noise enters the tube through: a one-pole at
/// [`NOISE_CORNER_HZ`] × 17/L, where the tract stops being a plane-wave tube. The first
/// cross-mode of a duct of diameter d cuts on at about `1.84·c/(π·d)` (a circular duct's
/// (1, 1) mode), 8.2 kHz for the 2.5 cm of a man's mouth: above it the noise excites
/// modes this tube does not have, and the small front cavity's higher plane-wave modes
/// (at 12–14 kHz for a 2 cm front cavity) would carry it instead (with that cavity and
/// this filter /s/ peaked at 4.6 kHz at every host rate from 48 to 192 kHz, without the
/// filter at 13 kHz from 96 kHz on). The tube's choice, for the noise alone: the vowels are left as they were.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct NoiseFilter {
    state_pa: f64,
    coefficient: f64,
}

/// The man's corner of [`NoiseFilter`], Hz.
pub(super) const NOISE_CORNER_HZ: f64 = 8_000.0;

impl NoiseFilter {
    /// The filter for a tract `tract_length_cm` long at the host rate `fs_hz`.
    pub fn new(tract_length_cm: f64, fs_hz: f64) -> Self {
        let corner = NOISE_CORNER_HZ * super::DEFAULT_TRACT_LENGTH_CM / tract_length_cm;
        let coefficient = 1.0 - (-core::f64::consts::TAU * corner / fs_hz).exp();
        Self { state_pa: 0.0, coefficient }
    }

    /// Takes `other`'s corner, keeping its own state (a tract whose length moved).
    pub fn set_corner_of(&mut self, other: &Self) {
        self.coefficient = other.coefficient;
    }

    /// One host sample of the noise, Pa.
    #[inline(always)]
    fn filter(&mut self, noise_pa: f64) -> f64 {
        self.state_pa += self.coefficient * (noise_pa - self.state_pa);
        self.state_pa
    }
}

/// What the ends carry from one step to the next.
#[derive(Clone, Copy, Debug)]
struct Ends {
    /// The fractional section's delays: the wave that last arrived at the glottis end
    /// from the first junction, and the one that last left the glottis.
    glottis_in_prev: f64,
    glottis_out_prev: f64,
    lips: LipReflection,
    radiate: Differentiator,
}

impl Waves {
    /// Silence in wave arrays of length `len`, radiating as `radiation` at `rate_hz`, with
    /// the nose `nose` and the noise's filter `noise_filter`.
    pub fn new(
        len: usize,
        radiation: Radiation,
        rate_hz: f64,
        nose: Nose,
        noise_filter: NoiseFilter,
    ) -> Self {
        Self {
            fwd: vec![0.0; len],
            bwd: vec![0.0; len],
            ends: Ends {
                glottis_in_prev: 0.0,
                glottis_out_prev: 0.0,
                lips: LipReflection::default(),
                radiate: Differentiator::new(radiation, rate_hz),
            },
            glottal_end: GlottalEnd::default(),
            nose: Box::new(nose),
            noise_filter,
        }
    }

    /// Silence (the glottal end keeps its coupling and Ps).
    pub fn reset(&mut self) {
        self.fwd.fill(0.0);
        self.bwd.fill(0.0);
        let ends = &mut self.ends;
        ends.lips.reset();
        ends.radiate.reset();
        ends.glottis_in_prev = 0.0;
        ends.glottis_out_prev = 0.0;
        self.glottal_end.reset();
        self.nose.reset();
        self.noise_filter.state_pa = 0.0;
    }

    /// Silence from section `n` on.
    pub fn silence_from(&mut self, n: usize) {
        self.fwd[n..].fill(0.0);
        self.bwd[n..].fill(0.0);
    }

    /// Adds a section at the glottis end of `n`: the fractional section, grown to a whole
    /// one, becomes section 0 (its delays, the last wave that left the glottis and the
    /// last that arrived from the first junction, become its waves), and the sections
    /// move up one.
    pub fn add_section(&mut self, n: usize) {
        for waves in [&mut self.fwd, &mut self.bwd] {
            waves.copy_within(0..n, 1);
        }
        self.fwd[0] = self.ends.glottis_out_prev as f32;
        self.bwd[0] = self.ends.glottis_in_prev as f32;
    }

    /// Drops section 0 of `n`: the sections move down one, and the fractional section's
    /// delays take what section 0 held, the wave on its way to the glottis and the wave
    /// the first junction (`k1`, `t1`, loss gain `g` included) sends on into section 1.
    pub fn drop_section(&mut self, n: usize, (k1, t1): (f32, f32), g: f64) {
        let (k1, t1) = (f64::from(k1), f64::from(t1));
        let (to_lips, from_lips) = (f64::from(self.fwd[0]), f64::from(self.bwd[1]));
        self.ends.glottis_in_prev = f64::from(self.bwd[0]);
        self.ends.glottis_out_prev = (t1 * to_lips - k1 * from_lips) / g;
        for waves in [&mut self.fwd, &mut self.bwd] {
            waves.copy_within(1..n, 0);
            waves[n - 1] = 0.0;
        }
    }

    /// The waves ready for steps on `grid`, their state in locals until the [`Steps`] is
    /// dropped.
    #[inline(always)]
    pub fn steps(&mut self, grid: Grid) -> Steps<'_> {
        let n = grid.n;
        // The junctions in whole groups, so that no lane is left to a scalar remainder:
        // those from n on have k = t = 0 and write zeros beyond the active sections,
        // and into bwd[n − 1], which the lips overwrite.
        let m = (n - 1).div_ceil(JUNCTION_GROUP) * JUNCTION_GROUP;
        // m ≥ n − 1: the waves of every junction and of the last section.
        let len = m.max(n - 1) + 1;
        // Said once, so that the steps need not check their indices.
        assert!(n - 1 < len && m < len);
        Steps {
            fwd: &mut self.fwd[..len],
            bwd: &mut self.bwd[..len],
            junctions: m,
            last: n - 1,
            frac: grid.frac,
            ends: self.ends,
            glottal_end: self.glottal_end,
            home: (&mut self.ends, &mut self.glottal_end),
            nose: &mut self.nose,
            noise_filter: &mut self.noise_filter,
            noise_pa: 0.0,
        }
    }
}

/// [`Waves`] during a stretch of steps on one grid.
pub(super) struct Steps<'a> {
    fwd: &'a mut [f32],
    bwd: &'a mut [f32],
    /// The junctions scattered, in whole groups.
    junctions: usize,
    /// The last section.
    last: usize,
    frac: f64,
    ends: Ends,
    glottal_end: GlottalEnd,
    /// Where the state goes back when the stretch ends.
    home: (&'a mut Ends, &'a mut GlottalEnd),
    nose: &'a mut Nose,
    noise_filter: &'a mut NoiseFilter,
    /// The turbulence source's pressure of the host sample, Pa.
    noise_pa: f64,
}

/// The junctions' reflections and transmissions a step scatters with, from junction 1,
/// and the junction the nose joins at (within the sections).
#[derive(Clone, Copy)]
pub(super) struct Junctions<'a> {
    k: &'a [f32],
    t: &'a [f32],
    velum: usize,
}

impl Steps<'_> {
    /// The junctions of `c` that the steps scatter with (taken once for the steps with
    /// the same coefficients).
    #[inline(always)]
    pub fn junctions<'c>(&self, c: &'c Coefficients) -> Junctions<'c> {
        let m = self.junctions;
        Junctions { k: &c.k[1..=m], t: &c.t[1..=m], velum: 1 }
    }

    /// `junctions` with the junction of `c` the nose joins at, for a consonant's steps.
    #[inline(always)]
    pub fn with_velum<'c>(&self, c: &Coefficients, junctions: Junctions<'c>) -> Junctions<'c> {
        Junctions { velum: c.velum_junction.max(1).min(self.last), ..junctions }
    }

    /// The start of a host sample with the coefficients `c` and the turbulence source's
    /// pressures `noise_pa` (Pa, one per host sample, empty for none) at host sample `s`:
    /// whether the steps of this host sample are a consonant's (the nose sounds, or a
    /// noise source is set). The nose's port and junction move a step. A vowel's test is
    /// a load and a comparison of each, so that its steps cost what they did.
    #[inline(always)]
    pub fn host_sample(&mut self, c: &Coefficients, noise_pa: &[f64], s: usize) -> bool {
        if !self.consonant_possible(c) {
            return false;
        }
        let noise = noise_pa.get(s).copied().unwrap_or(0.0);
        let (noise_pa, consonant) = consonant_host_sample(self.nose, self.noise_filter, c, noise);
        self.noise_pa = noise_pa;
        consonant
    }

    /// Whether a consonant may sound with the coefficients `c`: a noise site is set, or
    /// the nose sounds.
    #[inline(always)]
    pub fn consonant_possible(&self, c: &Coefficients) -> bool {
        c.noise.junction > 0 || self.nose.sounding()
    }

    /// One step at the internal rate with the coefficients `c`, their junctions `(k, t)`
    /// (from [`junctions`](Self::junctions)) and the flow `u` at the glottis; returns the
    /// radiated pressure, Pa.
    ///
    /// The waves and the junctions run in f32, eight junctions at a time with AVX2 (four
    /// with SSE2, see [`crate::dsp::Simd`]); the glottal end, the lips and the radiation,
    /// one value each per step, stay f64. f32's rounding, 6e−8 of each wave per
    /// junction, stays far below the sound: the output differs from the f64 tube's golden
    /// render by at least 70 dB less than the signal (`golden_tube` in
    /// `core/tests/vowels.rs`), and the resonances of the impulse response match the f64
    /// frequency-domain model (`offline::tube_response`).
    ///
    /// A `consonant`'s step (see [`host_sample`](Self::host_sample)) adds the nose and the
    /// noise ([`consonant_step`](Self::consonant_step)) and radiates the nostrils' flow
    /// with the lips'. Inline, as everything that takes the steps' state: a call that took
    /// it would keep that state out of registers in a vowel's steps too.
    #[inline(always)]
    pub fn step<L: Lanes>(
        &mut self,
        c: &Coefficients,
        junctions: Junctions<'_>,
        lanes: L,
        u: f64,
        consonant: bool,
    ) -> f64 {
        if !consonant {
            let u_lips = self.tube_step(c, junctions, lanes, u);
            return self.ends.radiate.tick(u_lips);
        }
        // The waves arriving at the velum's junction, for the nose's three-port junction,
        // before the tube's junctions overwrite them.
        let velum = junctions.velum;
        let at_velum = (f64::from(self.fwd[velum - 1]), f64::from(self.bwd[velum]));
        let u_lips = self.tube_step(c, junctions, lanes, u);
        let u_nose = self.consonant_step(c, lanes, velum, at_velum);
        self.ends.radiate.tick(u_lips + u_nose)
    }

    /// The tube's part of a step: the glottal end, the junctions and the lips; returns
    /// the flow out of the lips, m³/s.
    #[inline(always)]
    fn tube_step<L: Lanes>(
        &mut self,
        c: &Coefficients,
        Junctions { k, t, .. }: Junctions<'_>,
        lanes: L,
        u: f64,
    ) -> f64 {
        let entering = self.glottal_end(c, f64::from(self.bwd[0]), u);
        // What arrives at the lips, before the junctions overwrite it.
        let arriving = f64::from(self.fwd[self.last]);
        // Junction j (between sections j − 1 and j) scatters the wave arriving from the
        // left, fwd[j − 1], and the one arriving from the right, bwd[j].
        lanes.scatter_in_place(k, t, self.fwd, self.bwd);
        self.fwd[0] = entering as f32;
        let reflected =
            if c.open_lips { -arriving } else { self.ends.lips.tick(arriving, c.ends.lips) };
        self.bwd[self.last] = (c.loss_gain * reflected) as f32;
        (arriving - reflected) * c.ends.inv_sqrt_z_last
    }

    /// What a consonant adds to a step, after the tube's junctions: the nose (the
    /// three-port junction at `velum`, from the waves `at_velum` that arrived there, in
    /// place of the tube's two-port one), and the noise source's pressure at its junction.
    /// Returns the nostrils' flow, m³/s.
    #[inline(always)]
    fn consonant_step<L: Lanes>(
        &mut self,
        c: &Coefficients,
        lanes: L,
        velum: usize,
        at_velum: (f64, f64),
    ) -> f64 {
        let u = if self.nose.open() {
            let (to_lips, to_glottis, u) = self.nose.step_joined(lanes, at_velum.0, at_velum.1);
            self.fwd[velum] = to_lips as f32;
            self.bwd[velum - 1] = to_glottis as f32;
            u
        } else if self.nose.sounding() {
            self.nose.step_alone(lanes)
        } else {
            0.0
        };
        let site = c.noise;
        if self.noise_pa != 0.0 && site.junction > 0 && site.junction <= self.last {
            let j = site.junction;
            self.fwd[j] += (self.noise_pa * site.to_lips) as f32;
            self.bwd[j - 1] -= (self.noise_pa * site.to_glottis) as f32;
        }
        u
    }

    /// The glottal end of one step: from the wave arriving at the first junction's
    /// glottis side (`bwd[0]` of the previous step) and the glottal flow `u`, the wave
    /// that enters section 0 at this step (`fwd[0]`).
    ///
    /// The extra `frac` of a section at the glottis end is a linearly interpolated delay
    /// each way between the glottis and the first junction; at the glottis the arriving
    /// wave reflects with the glottal reflection and the flow is injected
    /// (`p⁺ = r·p⁻ + Z0·(1 + r)/2·U`, see [`super::coefficients::EndCoefficients::of`]),
    /// or, coupled, the glottal end solves the flow from the arriving wave.
    #[inline(always)]
    fn glottal_end(&mut self, c: &Coefficients, arriving_section: f64, u: f64) -> f64 {
        let (phi, ends) = (self.frac, &mut self.ends);
        let arriving_glottis = (1.0 - phi) * arriving_section + phi * ends.glottis_in_prev;
        ends.glottis_in_prev = arriving_section;
        let leaving = if self.glottal_end.coupled() {
            self.glottal_end.leaving(arriving_glottis, u, c.z_first)
        } else {
            c.glottal_reflection * arriving_glottis + c.ends.inject * u
        };
        let entering = c.loss_gain * ((1.0 - phi) * leaving + phi * ends.glottis_out_prev);
        ends.glottis_out_prev = leaving;
        entering
    }
}

/// [`Steps::host_sample`] of a consonant, on the nose and the noise's filter alone (out
/// of line, and without the steps' state, which stays in registers): the noise's pressure
/// for the host sample, Pa, and whether the steps are a consonant's.
#[inline(never)]
fn consonant_host_sample(
    nose: &mut Nose,
    filter: &mut NoiseFilter,
    c: &Coefficients,
    noise_pa: f64,
) -> (f64, bool) {
    // The filter runs while a constriction sets a noise site, and rests at 0 without.
    let noise_pa = if c.noise.junction > 0 {
        filter.filter(if noise_pa.is_finite() { noise_pa } else { 0.0 })
    } else {
        filter.state_pa = 0.0;
        0.0
    };
    if nose.sounding() {
        nose.host_sample(c.ends.velum_sides_m2, c.loss_gain);
    }
    (noise_pa, nose.sounding() || noise_pa != 0.0)
}

impl Drop for Steps<'_> {
    fn drop(&mut self) {
        *self.home.0 = self.ends;
        *self.home.1 = self.glottal_end;
    }
}
