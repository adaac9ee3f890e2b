//! The consonants' airflow, lumped (Stevens 1998, *Acoustic Phonetics*, ch. 2): the lungs
//! (Ps) push air through the glottis into the oral cavity, whose pressure Po rises as far
//! as the constriction and the nose let it out; the walls yield, so the cavity stores air
//! as a compliance C. Per sample, backward Euler on
//!
//! ```text
//! C·dPo/dt = Ug − Uc − Un,   Ug = Ag·√(2(Ps − Po)/(kt·ρ)),   Uc = Ac·√(2Po/ρ),   Un = An·√(2Po/ρ)
//! ```
//!
//! (Bernoulli's law through each orifice, the glottis's with the fold's kt as eq. 13 has
//! it). The fold then feels `Ps − Po` across it: behind a closure Po rises towards Ps in
//! the time C sets, the flow and the voicing die, and they return when the release lets
//! the air out. The same flows give the noise: frication at the constriction and
//! aspiration at the glottis, from Stevens' law for the turbulence source, `p ∝ ρ·v³·√A`
//! (Stevens 1998 ch. 8, as VocalTractLab writes it, `gain·|v|³·√A`), with
//! VocalTractLab's gains, tapers and source filters, the frication high-passed at 1 kHz
//! in the second order ([`FRICATION_HIGH_PASS_HZ`]).
//!
//! Only the consonant's narrowing is counted: `Ac` is the orifice whose resistance is what
//! the constriction adds to the vowel's own at its place (`1/Ac² = 1/At² − 1/Asub²`, At
//! the area the constriction reaches and Asub the vowel's there), so that as the
//! constriction lets go the orifice opens to no resistance and Po returns to the 0 a vowel
//! has, whatever the vowel's own narrowings (which the vowels leave to the tract alone).

use crate::dsp::Noise;
use crate::period::CONTROL_PERIOD;

/// The vocal tract's compliance for the man, m³/Pa: about 1 cm³ per cmH₂O, nearly all of
/// it the yielding walls' (the air in a 50 cm³ tract adds 0.036 cm³/cmH₂O). The figure of
/// Rothenberg (1968, *The breath-stream dynamics of simple-released-plosive production*)
/// and Stevens (1998, ch. 2), as quoted (unverified against them). It scales with the
/// tract's volume (s³, the phoneme table's rule for volumes).
pub(super) const COMPLIANCE_M3_PER_PA: f64 = 1e-6 / 98.0665;

/// Newton's steps at most for Po (bisection where a step leaves the bracket).
const MAX_STEPS: usize = 32;

/// Po is solved to this, Pa.
const TOLERANCE_PA: f64 = 1e-7;

/// The speed of sound for the conversion of the glottal noise into flow, m/s (the tube's
/// default, `tract::DEFAULT_SPEED_OF_SOUND_M_PER_S`).
const SPEED_OF_SOUND_M_PER_S: f64 = crate::tract::DEFAULT_SPEED_OF_SOUND_M_PER_S;

/// The rate VocalTractLab's noise gains hold at, Hz: its sources are drawn at 44.1 kHz,
/// and white noise drawn at another rate is scaled by √(fs/44.1 kHz) to keep the same
/// spectral level.
const NOISE_REFERENCE_RATE_HZ: f64 = 44_100.0;

/// The spread of VocalTractLab's noise draws, 1/√12 (a uniform's over [−½, ½]).
const NOISE_SPREAD: f64 = 0.288_675_134_594_812_9;

/// How fast a noise source may grow: its amplitude's square root follows a rise with this
/// time constant, s, and falls at once (VocalTractLab's 3 ms): at a closure's implosion
/// the jet's short, fast rise makes no noise.
const NOISE_RISE_S: f64 = 0.003;

/// The corner of a second-order high-pass on the frication source (two first-order
/// sections), Hz. The noise of a turbulent jet falls off below a broad peak set by the
/// jet's speed over its width (Stevens 1998, ch. 3), which a white source low-passed at
/// its corner lacks; 1 kHz and the order are this module's choice. Without it, the flat
/// source rang the tract's lowest resonance behind the constriction (near 330 Hz: the
/// tube's rigid walls do not damp it) 14.5 dB under /s/'s frication peak; one section
/// brought that to 24.5 dB with a 2 cm front cavity, but only 17.6 dB once /s/'s front
/// cavity was 1.3 cm and its peak near 6.8 kHz; two sections give the figure that
/// `sibilants_carry_little_below_1_khz` in `core/tests/consonants.rs` prints.
const FRICATION_HIGH_PASS_HZ: f64 = 1000.0;

/// A turbulence noise source: Stevens' amplitude law with VocalTractLab's gain, tapers,
/// rise limit and one-pole source filter.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct NoiseSource {
    /// The amplitude after the rise limit, Pa.
    amplitude_pa: f64,
    /// The one-pole low-pass's state and coefficient.
    state: f64,
    coefficient: f64,
    /// The white noise's scale for the filter's corner and the rate.
    scale: f64,
}

impl NoiseSource {
    const fn new() -> Self {
        Self { amplitude_pa: 0.0, state: 0.0, coefficient: 1.0, scale: 0.0 }
    }

    /// The source filter's corner, Hz, at `fs_hz`: a one-pole low-pass, and the level
    /// VocalTractLab keeps for it, `(1 kHz/fc)^1.5` (its gain-bandwidth rule).
    fn set_corner(&mut self, corner_hz: f64, fs_hz: f64) {
        let fc = corner_hz.max(1.0);
        self.coefficient = 1.0 - (-core::f64::consts::TAU * fc / fs_hz).exp();
        let factor = 1000.0 / fc;
        self.scale =
            factor * factor.sqrt() * NOISE_SPREAD * (fs_hz / NOISE_REFERENCE_RATE_HZ).sqrt();
    }

    /// One sample of the source for the target amplitude `target_pa`, with `rise` the
    /// rise limit's coefficient and `white` a unit Gaussian draw.
    #[inline]
    fn sample(&mut self, target_pa: f64, rise: f64, white: f64) -> f64 {
        self.amplitude_pa = if target_pa > self.amplitude_pa {
            let root = self.amplitude_pa.sqrt();
            let r = root + rise * (target_pa.sqrt() - root);
            r * r
        } else {
            target_pa
        };
        self.state += self.coefficient * (self.amplitude_pa * self.scale * white - self.state);
        self.state
    }

    fn reset(&mut self) {
        self.amplitude_pa = 0.0;
        self.state = 0.0;
    }
}

/// What a control period sets for the aerodynamics: each quantity at its start and end,
/// interpolated sample by sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct AeroPeriod {
    /// Whether a constriction is made (else Po is 0 and only the glottis makes noise).
    pub constricted: bool,
    /// The area the constriction reaches, At, m².
    pub reached_m2: (f64, f64),
    /// The vowel's area at the constriction, Asub, m².
    pub substrate_m2: f64,
    /// The velopharyngeal port, m².
    pub velum_m2: (f64, f64),
    /// The frication gain of the phoneme making the constriction, Pa·s³/m⁴ (0: no noise).
    pub frication_gain: f64,
    /// Its source filter's corner, Hz.
    pub frication_corner_hz: f64,
    /// The aspiration's weight, 0–1 (the glottis's abduction over the area where the
    /// folds voice again): from none to full as the glottis opens.
    pub aspiration: (f64, f64),
    /// The tract's area just above the glottis, m² (where the aspiration enters).
    pub glottal_end_m2: f64,
    /// The tract's size over the man's, `s`.
    pub scale: f64,
    /// The fold's kt and ρ.
    pub kt: f64,
    pub rho_kg_per_m3: f64,
}

impl AeroPeriod {
    /// What the period's settings give each of its samples, worked out once.
    fn constants(&self) -> PeriodConstants {
        let rho = self.rho_kg_per_m3;
        PeriodConstants {
            root2_rho: (2.0 / rho).sqrt(),
            root2_kt_rho: (2.0 / (self.kt * rho)).sqrt(),
            kt_rho: self.kt * rho,
            two_rho_c: 2.0 * rho * SPEED_OF_SOUND_M_PER_S,
            s2: self.scale * self.scale,
        }
    }
}

/// The constants of a period's samples ([`AeroPeriod::constants`]).
#[derive(Clone, Copy, Debug)]
struct PeriodConstants {
    /// √(2/ρ) and √(2/(kt·ρ)): the flow through an orifice and through the glottis per m²
    /// of area and per √Pa of the pressure across it.
    root2_rho: f64,
    root2_kt_rho: f64,
    /// kt·ρ.
    kt_rho: f64,
    /// 2ρc: a pressure source between two sections of area A drives the flow p·A/(2ρc).
    two_rho_c: f64,
    /// The tract's size over the man's, squared.
    s2: f64,
}

/// One sample of the aerodynamics.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub(crate) struct AeroSample {
    /// The oral pressure, Pa.
    pub(crate) po_pa: f64,
    /// The flow out through the constriction, m³/s.
    pub(crate) constriction_m3_per_s: f64,
    /// The frication source's pressure, Pa.
    pub(crate) frication_pa: f64,
    /// The aspiration, as a flow at the glottis, m³/s.
    pub(crate) aspiration_m3_per_s: f64,
}

/// What the samples of a piece take from the constriction's and the port's geometry
/// alone, which does not hang on the pressures ([`Aero::geometry`]), by sample: worked out
/// before the samples themselves, in a loop of its own whose square roots and divisions
/// run in lanes, so that they stay off the chain from one sample's Po to the next.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Geometry {
    /// The area the constriction reaches, At, m², and its jet's speed over Bernoulli's
    /// `√(2Po/ρ)`, `Asub/√(Asub² − At²)`.
    reached_m2: [f64; CONTROL_PERIOD],
    speedup: [f64; CONTROL_PERIOD],
    /// The outlets' (the constriction's own orifice, `At·Asub/√(Asub² − At²)`, see the
    /// module docs, and the port's) `A·√(2/ρ)`.
    outlets: [f64; CONTROL_PERIOD],
}

impl Default for Geometry {
    fn default() -> Self {
        let zeros = [0.0; CONTROL_PERIOD];
        Self { reached_m2: zeros, speedup: zeros, outlets: zeros }
    }
}

/// The per-sample state; see the [module](self) docs.
#[derive(Clone, Debug)]
pub(super) struct Aero {
    fs_hz: f64,
    po_pa: f64,
    /// The last sample's change of Po and the change before it, Pa: the next solve starts
    /// from Po carried on in the second order (quadratic extrapolation), nearer the root
    /// than the last change alone where Po moves smoothly.
    po_steps_pa: (f64, f64),
    period: AeroPeriod,
    constants: PeriodConstants,
    /// The geometry of the piece of the period being sampled ([`geometry`](Self::geometry)).
    geometry: Geometry,
    /// C/dt of the period, m³/(Pa·s).
    compliance_rate: f64,
    /// The rise limit's coefficient per sample.
    rise: f64,
    frication: NoiseSource,
    /// The frication's high-pass ([`FRICATION_HIGH_PASS_HZ`]): the coefficient of its
    /// sections' one-pole low-passes and their states, each section's output its input
    /// less its state.
    frication_high_pass: (f64, [f64; 2]),
    aspiration: NoiseSource,
    noise: Noise,
    last: AeroSample,
}

/// VocalTractLab's frication gain by place and manner, converted from its CGS units
/// (dyn/cm² from cm/s and cm²) to SI (Pa from m/s and m²): ×10⁷. Lips: /f v/ 2.0·10⁻⁶
/// (flat, Badin 1989), /p b/ bursts 0.5·10⁻⁶; at the teeth: fricatives and affricates
/// 1.0·10⁻⁶, /t d/ bursts 0.8·10⁻⁶; velar /k g/ 0.4·10⁻⁶; the glottis (aspiration) 10⁻⁶
/// at VocalTractLab's aspiration strength of −10 dB.
pub(super) mod gains {
    /// Pa·s³/m⁴ per VocalTractLab gain.
    const SI_PER_CGS: f64 = 1e7;
    pub const LABIAL_FRICATIVE: f64 = 2.0e-6 * SI_PER_CGS;
    pub const LABIAL_STOP: f64 = 0.5e-6 * SI_PER_CGS;
    pub const TEETH_FRICATIVE: f64 = 1.0e-6 * SI_PER_CGS;
    pub const TEETH_STOP: f64 = 0.8e-6 * SI_PER_CGS;
    pub const VELAR: f64 = 0.4e-6 * SI_PER_CGS;
    /// 10⁻⁶ · 10^(−10/20).
    pub const GLOTTIS: f64 = 3.162_277_660_168_379e-7 * SI_PER_CGS;
    /// VocalTractLab's corner for the glottal source (flat, after Badin et al.), Hz.
    pub const GLOTTIS_CORNER_HZ: f64 = 10_000.0;
}

/// VocalTractLab's tapers of the frication gain, for the man's tract (areas scale with
/// s²), m²: to 0 as the constriction narrows below 0.15 cm² (no noise at an implosion),
/// and from full at 0.5 cm² to none at 1 cm², where a narrowing no longer counts as a
/// constriction.
const TAPER_LOW_M2: f64 = 0.15e-4;
const TAPER_START_M2: f64 = 0.5e-4;
const TAPER_END_M2: f64 = 1.0e-4;

impl Aero {
    /// At rest (Po = 0), at `fs_hz`, its noise seeded by `seed`.
    pub(super) fn new(fs_hz: f64, seed: u64) -> Self {
        let period = AeroPeriod {
            constricted: false,
            reached_m2: (0.0, 0.0),
            substrate_m2: 1.0,
            velum_m2: (0.0, 0.0),
            frication_gain: 0.0,
            frication_corner_hz: 1000.0,
            aspiration: (0.0, 0.0),
            glottal_end_m2: 1e-4,
            scale: 1.0,
            kt: 1.1,
            rho_kg_per_m3: 1.15,
        };
        Self {
            fs_hz,
            po_pa: 0.0,
            po_steps_pa: (0.0, 0.0),
            period,
            constants: period.constants(),
            geometry: Geometry::default(),
            compliance_rate: COMPLIANCE_M3_PER_PA * fs_hz,
            rise: 1.0 - (-1.0 / (NOISE_RISE_S * fs_hz)).exp(),
            frication: NoiseSource::new(),
            frication_high_pass: (
                1.0 - (-core::f64::consts::TAU * FRICATION_HIGH_PASS_HZ / fs_hz).exp(),
                [0.0; 2],
            ),
            aspiration: NoiseSource::new(),
            noise: Noise::new(seed),
            last: AeroSample::default(),
        }
    }

    /// Back to rest: no pressure, no noise.
    pub(super) fn reset(&mut self) {
        self.po_pa = 0.0;
        self.po_steps_pa = (0.0, 0.0);
        self.frication.reset();
        self.frication_high_pass.1 = [0.0; 2];
        self.aspiration.reset();
        self.last = AeroSample::default();
    }

    /// The latest sample.
    pub(super) const fn last(&self) -> AeroSample {
        self.last
    }

    /// Takes a control period's settings.
    pub(super) fn begin_period(&mut self, p: &AeroPeriod) {
        if p.frication_corner_hz != self.period.frication_corner_hz || self.frication.scale == 0.0 {
            self.frication.set_corner(p.frication_corner_hz, self.fs_hz);
        }
        if self.aspiration.scale == 0.0 {
            self.aspiration.set_corner(gains::GLOTTIS_CORNER_HZ, self.fs_hz);
        }
        let s = p.scale;
        self.compliance_rate = COMPLIANCE_M3_PER_PA * s * s * s * self.fs_hz;
        self.period = *p;
        self.constants = p.constants();
    }

    /// The geometry of the next piece of the period, whose samples lie `w` of the way
    /// through it (each 0 exclusive to 1 inclusive, at most [`CONTROL_PERIOD`]).
    #[inline]
    pub(super) fn geometry(&mut self, w: &[f64]) {
        let (p, g) = (&self.period, &mut self.geometry);
        let ((r0, r1), (v0, v1)) = (p.reached_m2, p.velum_m2);
        let (sub, root2_rho) = (p.substrate_m2, self.constants.root2_rho);
        let samples = g.reached_m2.iter_mut().zip(&mut g.speedup).zip(&mut g.outlets);
        for (((reached, speedup), outlets), &w) in samples.zip(w) {
            *reached = (r0 + (r1 - r0) * w).max(0.0);
            let excess = (sub * sub - *reached * *reached).max(0.0).sqrt();
            *speedup = if excess > 1e-3 * sub { sub / excess } else { 1e3 };
            let velum = (v0 + (v1 - v0) * w).max(0.0);
            *outlets = (*reached * *speedup + velum) * root2_rho;
        }
    }

    /// [`sample_at`](Self::sample_at) the sample `w` of the way through the period.
    #[cfg(test)]
    fn sample(&mut self, ps_pa: f64, ag_m2: f64, w: f64) -> AeroSample {
        self.geometry(&[w]);
        self.sample_at(ps_pa, ag_m2, 0, w)
    }

    /// One sample, the `s`-th of the piece's geometry ([`geometry`](Self::geometry)), `w`
    /// of the way through the period, with the subglottal pressure `ps_pa` and the
    /// glottis's exit area `ag_m2` (the fold's latest): the oral pressure, the flow out,
    /// and the noise sources.
    #[inline]
    pub(super) fn sample_at(&mut self, ps_pa: f64, ag_m2: f64, s: usize, w: f64) -> AeroSample {
        let s = s.min(CONTROL_PERIOD - 1);
        let g = &self.geometry;
        let (reached, speedup, outlets) = (g.reached_m2[s], g.speedup[s], g.outlets[s]);
        let p = &self.period;
        let lerp = |(a, b): (f64, f64)| a + (b - a) * w;
        let orifice = reached * speedup;
        let k = &self.constants;
        let root2_rho = k.root2_rho;
        if p.constricted {
            let out = outlets;
            let glottis = ag_m2.max(0.0) * k.root2_kt_rho;
            // Po carried on in the second order: its last change and that change's change.
            let (step, before) = self.po_steps_pa;
            let start = self.po_pa + 2.0 * step - before;
            let po = solve(self.po_pa, start, ps_pa, glottis, out, self.compliance_rate);
            self.po_steps_pa = (po - self.po_pa, step);
            self.po_pa = po;
        } else {
            self.po_pa = 0.0;
            self.po_steps_pa = (0.0, 0.0);
        }
        let po = self.po_pa;
        let bernoulli = po.max(0.0).sqrt() * root2_rho;
        let frication_pa = if p.constricted && p.frication_gain > 0.0 {
            let v = bernoulli * speedup;
            let target = p.frication_gain * v * v * v * reached.sqrt() * taper(reached / k.s2);
            let white = self.noise.gaussian();
            let mut y = self.frication.sample(target, self.rise, white);
            let (c, lows) = &mut self.frication_high_pass;
            for low in lows {
                *low += *c * (y - *low);
                y -= *low;
            }
            y
        } else {
            self.frication_high_pass.1 = [0.0; 2];
            0.0
        };
        let weight = lerp(p.aspiration);
        let aspiration_m3_per_s = if weight > 0.0 {
            // The jet's speed through the glottis, from the flow through it.
            let drop = (ps_pa - po).max(0.0);
            let v2 = 2.0 * drop / k.kt_rho;
            let target = weight * gains::GLOTTIS * v2 * v2.sqrt() * ag_m2.max(0.0).sqrt();
            let white = self.noise.gaussian();
            let pa = self.aspiration.sample(target, self.rise, white);
            // A pressure source between two sections of impedance ρc/A drives the flow
            // p·A/(2ρc) through them.
            pa * p.glottal_end_m2 / k.two_rho_c
        } else {
            0.0
        };
        self.last = AeroSample {
            po_pa: po,
            constriction_m3_per_s: orifice * bernoulli,
            frication_pa,
            aspiration_m3_per_s,
        };
        self.last
    }
}

/// VocalTractLab's taper of the frication gain at the man's area `a_m2`.
#[inline]
fn taper(a_m2: f64) -> f64 {
    if a_m2 < TAPER_LOW_M2 {
        a_m2 / TAPER_LOW_M2
    } else if a_m2 > TAPER_START_M2 {
        ((TAPER_END_M2 - a_m2) / (TAPER_END_M2 - TAPER_START_M2)).max(0.0)
    } else {
        1.0
    }
}

/// `sign(x)·√|x|`.
#[inline]
fn signed_root(x: f64) -> f64 {
    x.abs().sqrt().copysign(x)
}

/// The oral pressure after one backward-Euler step from `p0_pa`, Newton's steps starting
/// from `start_pa` (the caller's guess: Po carried on from its last changes, which saves a
/// step where Po moves smoothly): the root of
/// `f(P) = c·(P − P0) − g·√(Ps − P) + k·√P` (each root signed), which increases
/// monotonically in P, so that its root is unique and lies between min(0, Ps, P0) and
/// max(0, Ps, P0). `g` and `k` are the glottis's and the outlets' `A·√(2/(kt·ρ))` and
/// `A·√(2/ρ)`, `c` is C/dt.
///
/// With P0 in [0, Ps], as it is while the lungs push (f(0) ≤ 0 ≤ f(Ps), so the root is
/// there too), the root is found in the square root of whichever pressure is nearer to P0
/// (see [`root_in_square_root`]); otherwise by [`bracketed_root`].
#[inline]
fn solve(p0_pa: f64, start_pa: f64, ps_pa: f64, g: f64, k: f64, c: f64) -> f64 {
    if !(p0_pa >= 0.0 && p0_pa <= ps_pa) {
        return bracketed_root(p0_pa, ps_pa, g, k, c);
    }
    // The start lies in P0's half of [0, Ps], where its variable's square root is smooth:
    // started near Ps in √P, a step would see the steep √(Ps − P) and barely move.
    let start = if start_pa.is_finite() { start_pa.clamp(0.0, ps_pa) } else { p0_pa };
    let half = 0.5 * ps_pa;
    if 2.0 * p0_pa <= ps_pa {
        // x = √P: c·(x² − P0) + k·x − g·√(Ps − x²).
        let x = root_in_square_root(p0_pa, start.min(half), ps_pa, k, g, c);
        x * x
    } else {
        // x = √(Ps − P): c·(x² − (Ps − P0)) + g·x − k·√(Ps − x²), the same form.
        let x = root_in_square_root(ps_pa - p0_pa, (ps_pa - start).min(half), ps_pa, g, k, c);
        ps_pa - x * x
    }
}

/// The root x in [0, √Ps] of `F(x) = c·(x² − q0) + a·x − b·√(Ps − x²)`, from
/// `x = √start` (`start` in [0, Ps]).
/// [`solve`]'s equation in the square root of the oral pressure (`q0` = P0) or of the drop
/// across the glottis (`q0` = Ps − P0). In P the equation's square roots are steep at the
/// pressure that is near zero, so that Newton's steps there overshoot and fall back on
/// bisection (about seven steps a sample in a nasal's murmur); in its square root the
/// near end is smooth, F is increasing and convex (each term is), and Newton's steps
/// converge from either side, from the right monotonically. Bisection remains only where a
/// step would leave the bracket. Converged when the step just taken leaves x² within
/// [`TOLERANCE_PA`] of the root by Newton's quadratic convergence (the error after a step
/// `d` is about `F''/(2F')·d²`), or the bracket has closed to it: no step is taken only to
/// see that the one before was small enough.
#[inline(always)]
fn root_in_square_root(q0: f64, start: f64, ps: f64, a: f64, b: f64, c: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, ps.sqrt());
    let mut x = start.sqrt();
    for _ in 0..MAX_STEPS {
        let rest = (ps - x * x).max(0.0).sqrt();
        let f = c * (x * x - q0) + a * x - b * rest;
        if f > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        // With r = √(Ps − x²): F'·r = (2cx + a)·r + b·x and F''·r³ = 2c·r³ + b·Ps, the
        // step and the error's test taken in these, so that a step divides once.
        let r = rest.max(1e-9);
        let inv_slope = r / ((2.0 * c * x + a) * r + b * x);
        let next = x - f * inv_slope;
        let d = next - x;
        let r3 = r * r * r;
        let error_r3 = 0.5 * (2.0 * c * r3 + b * ps) * inv_slope * d * d;
        if error_r3 * (next.abs() + x) <= TOLERANCE_PA * r3 {
            return next.clamp(lo, hi);
        }
        x = if next > lo && next < hi { next } else { 0.5 * (lo + hi) };
        if (hi - lo) * (hi + lo) <= TOLERANCE_PA {
            break;
        }
    }
    x
}

/// [`solve`] where P0 lies outside [0, Ps] (the lungs' pressure fallen below the mouth's,
/// or a negative P0): Newton's steps in P from P0, bisecting where a step leaves the
/// bracket.
fn bracketed_root(p0_pa: f64, ps_pa: f64, g: f64, k: f64, c: f64) -> f64 {
    let (mut lo, mut hi) = (p0_pa.min(ps_pa).min(0.0), p0_pa.max(ps_pa).max(0.0));
    let mut p = p0_pa;
    for _ in 0..MAX_STEPS {
        let (a, b) = ((ps_pa - p).abs().sqrt(), p.abs().sqrt());
        let f = c * (p - p0_pa) - g * signed_root(ps_pa - p) + k * signed_root(p);
        if f > 0.0 {
            hi = p;
        } else {
            lo = p;
        }
        let slope = c + 0.5 * g / a.max(1e-9) + 0.5 * k / b.max(1e-9);
        let mut next = p - f / slope;
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        let done = (next - p).abs() <= TOLERANCE_PA || hi - lo <= TOLERANCE_PA;
        p = next;
        if done {
            break;
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    const FS: f64 = 48_000.0;

    fn period(reached_m2: f64, substrate_m2: f64) -> AeroPeriod {
        AeroPeriod {
            constricted: true,
            reached_m2: (reached_m2, reached_m2),
            substrate_m2,
            velum_m2: (0.0, 0.0),
            frication_gain: gains::TEETH_FRICATIVE,
            frication_corner_hz: 5000.0,
            aspiration: (0.0, 0.0),
            glottal_end_m2: 1e-4,
            scale: 1.0,
            kt: 1.1,
            rho_kg_per_m3: 1.15,
        }
    }

    /// The steady state of two orifices in series, `Po = Ps·Ag²/(kt·Ac² + Ag²)`.
    #[test]
    fn a_steady_constriction_holds_the_bernoulli_pressure() {
        let mut a = Aero::new(FS, 1);
        a.begin_period(&period(0.1e-4, 1e9));
        let ag = 0.4e-4;
        for _ in 0..(0.2 * FS) as usize {
            a.sample(800.0, ag, 1.0);
        }
        let want = 800.0 * ag * ag / (1.1 * 0.1e-4 * 0.1e-4 + ag * ag);
        let po = a.last().po_pa;
        assert!((po - want).abs() < 1e-6 * want, "{po} vs {want}");
        let u = a.last().constriction_m3_per_s;
        let ug = ag * (2.0 * (800.0 - po) / (1.1 * 1.15)).sqrt();
        assert!((u - ug).abs() < 1e-9, "flow in {ug}, out {u}");
    }

    /// Behind a closure Po rises towards Ps by C·dPo/dt = Ug: with an open glottis of
    /// 0.1 cm², it crosses 90% of Ps in the time the compliance sets, and stays below Ps.
    #[test]
    fn behind_a_closure_po_rises_towards_ps_in_the_time_the_compliance_sets() {
        let mut a = Aero::new(FS, 1);
        a.begin_period(&period(0.0, 2e-4));
        let (ps, ag): (f64, f64) = (800.0, 0.1e-4);
        let g = ag * (2.0 / (1.1 * 1.15f64)).sqrt();
        // C·dPo/dt = g·√(Ps − Po): √(Ps − Po) falls linearly, reaching √(0.1·Ps) at
        // t = 2C(√Ps − √(0.1·Ps))/g.
        let expected_s = 2.0 * COMPLIANCE_M3_PER_PA * (ps.sqrt() - (0.1 * ps).sqrt()) / g;
        let n = (0..(0.5 * FS) as usize).position(|_| a.sample(ps, ag, 1.0).po_pa > 0.9 * ps);
        let t = n.unwrap() as f64 / FS;
        println!("Po reaches 90% of Ps in {:.1} ms (analytic {:.1})", t * 1e3, expected_s * 1e3);
        assert!((t - expected_s).abs() < 2.0 / FS + 0.002 * expected_s);
        assert_eq!(a.last().constriction_m3_per_s, 0.0);
        for _ in 0..(0.5 * FS) as usize {
            assert!(a.sample(ps, ag, 1.0).po_pa <= ps);
        }
    }

    /// At a release Po falls and the flow out spikes, and so does the frication source:
    /// the burst, from the aerodynamics.
    #[test]
    fn a_release_gives_a_flow_spike_and_a_burst() {
        let mut a = Aero::new(FS, 7);
        a.begin_period(&period(0.0, 2e-4));
        for _ in 0..(0.1 * FS) as usize {
            a.sample(800.0, 0.3e-4, 1.0);
        }
        assert!(a.last().po_pa > 790.0);
        assert_eq!(a.last().frication_pa, 0.0);
        // The lips open at 0.2 cm² per ms.
        let (mut peak_u, mut peak_noise, mut after_u) = (0.0f64, 0.0f64, 0.0);
        for i in 0..(0.03 * FS) as usize {
            let area = (i as f64 / FS * 20e-3).min(2e-4 * 0.99);
            a.begin_period(&period(area, 2e-4));
            let s = a.sample(800.0, 0.3e-4, 1.0);
            peak_u = peak_u.max(s.constriction_m3_per_s);
            peak_noise = peak_noise.max(s.frication_pa.abs());
            after_u = s.constriction_m3_per_s;
        }
        println!(
            "release: peak flow {:.0} cm³/s, then {:.0}; noise peak {peak_noise:.1} Pa",
            peak_u * 1e6,
            after_u * 1e6
        );
        assert!(peak_u > 2.0 * after_u, "a spike: {peak_u} then {after_u}");
        assert!(peak_noise > 1.0);
        assert!(a.last().po_pa < 5.0, "the pressure is let out: {}", a.last().po_pa);
    }

    #[test]
    fn the_solver_finds_the_root_in_every_corner() {
        for (p0, ps, g, k) in [
            (0.0, 800.0, 1e-5, 0.0),
            (800.0, 800.0, 1e-5, 1e-2),
            (800.0, 0.0, 0.0, 1e-6),
            (0.0, 0.0, 1e-5, 1e-5),
            (400.0, 3000.0, 1e-3, 1e-7),
            (-5.0, 100.0, 1e-6, 1e-3),
            (0.5, 800.0, 1e-5, 1e-4),
            (799.9, 800.0, 1e-5, 1e-9),
            (400.0, 800.0, 1e-5, 1e-5),
        ] {
            let c = COMPLIANCE_M3_PER_PA * FS;
            let p = solve(p0, p0, ps, g, k, c);
            let f = |p: f64| c * (p - p0) - g * signed_root(ps - p) + k * signed_root(p);
            let tol = 1e-6;
            assert!(f(p - tol) <= 0.0 && f(p + tol) >= 0.0, "{p0} {ps} {g} {k}: P = {p}");
        }
    }

    /// The root in the square root of the near pressure is the root, within a micropascal,
    /// over the range of areas and pressures the consonants reach, from every P0 in
    /// [0, Ps] and Newton's steps started anywhere in it. (Newton's steps in P, from which
    /// [`solve`] now falls back only outside [0, Ps], stopped early in corners of this
    /// range: where the square root of P is steep a step below the tolerance ended them
    /// short of a nasal's tiny Po, and where a step lands on the bracket's end they
    /// bisected; here they missed by up to 9 Pa.)
    #[test]
    fn the_root_in_the_square_root_is_the_root() {
        let c = COMPLIANCE_M3_PER_PA * FS;
        let mut noise = Noise::new(3);
        let draw = |n: &mut Noise, lo: f64, hi: f64| lo * (hi / lo).powf(n.uniform().abs());
        let mut worst = 0.0f64;
        for _ in 0..20_000 {
            let ps = draw(&mut noise, 1.0, 3000.0);
            let p0 = ps * (noise.uniform() + 0.5).clamp(0.0, 1.0);
            let start = ps * (noise.uniform() + 0.5).clamp(0.0, 1.0);
            let (g, k) = (draw(&mut noise, 1e-7, 1e-4), draw(&mut noise, 1e-9, 1e-3));
            let p = solve(p0, start, ps, g, k, c);
            let f = |p: f64| c * (p - p0) - g * signed_root(ps - p) + k * signed_root(p);
            let tol = 1e-6;
            assert!(f(p - tol) <= 0.0 && f(p + tol) >= 0.0, "{p0} {ps} {g} {k}: P = {p}");
            worst = worst.max((p - bracketed_root(p0, ps, g, k, c)).abs());
        }
        println!("Newton's steps in P differ by at most {worst:.1e} Pa");
    }
}
