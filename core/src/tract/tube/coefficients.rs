//! What the tube's areas make of its waves: the reflection and transmission of each
//! junction, the ends' gains and filters and the per-step loss, as pure functions of the
//! areas and the parameters; and [`Coefficients`], the values one step reads.

use super::constriction::NoiseSite;
use super::coupling::FirstImpedance;
use super::params::TubeParams;
use crate::tract::radiation::{LipModel, lip_reflection};

/// The fraction of a section above a whole number of sections over which section 0's
/// own area fades in (see [`first_area_m2`]). A tube whose fractional section is at least
/// this long sounds as laid.
const FIRST_SECTION_FADE: f64 = 0.25;

/// Smallest glottal reflection whose loss the coupled tube moves to its walls (see
/// [`super::Tube::set_coupled`]): below it the bandwidth `−ln(r)·c/(2πL)` grows without
/// bound.
const MIN_COUPLED_REFLECTION: f64 = 0.05;

/// Reflection and transmission of the junction from a section of area `a` to one of area
/// `b`, each times the per-step loss gain `g`.
#[inline]
pub(super) fn junction(a: f64, b: f64, g: f64) -> (f64, f64) {
    let s = a + b;
    (g * ((a - b) / s), g * (2.0 * (a * b).sqrt() / s))
}

/// [`junction`] in f32 for every junction of the sections `areas`: junction `j` (between
/// sections `j` and `j + 1`) into `k[j]` and `t[j]`. One division (the gain over the sum)
/// and one square root per junction, and every slice cut to one length first so that the
/// loop runs in lanes: a gliding shape recomputes the junctions on every glide period, in
/// the kernel's lanes (`Shape::step`).
#[inline(always)]
pub(super) fn junctions(areas: &[f32], g: f32, k: &mut [f32], t: &mut [f32]) {
    let m = areas.len() - 1;
    let (left, right) = (&areas[..m], &areas[1..=m]);
    let (k, t) = (&mut k[..m], &mut t[..m]);
    for j in 0..m {
        let (a, b) = (left[j], right[j]);
        let gain = g / (a + b);
        k[j] = (a - b) * gain;
        t[j] = 2.0 * (a * b).sqrt() * gain;
    }
}

/// The area section 0 sounds with, m², from its own `own`, the next section's `next` and
/// the fraction `frac` that lengthens it: its own, or, while the fraction is within
/// [`FIRST_SECTION_FADE`] of a whole section, a geometric mix that reaches the next
/// section's at a whole number of sections. So a section added or dropped at the glottis
/// end (see [`super::Tube::move_tract_length_cm`]) comes and goes behind a transparent
/// junction, and the glottal end's impedance does not jump with it.
pub(super) fn first_area_m2(own: f64, next: f64, frac: f64) -> f64 {
    let weight = frac / FIRST_SECTION_FADE;
    if weight >= 1.0 { own } else { own.powf(weight) * next.powf(1.0 - weight) }
}

/// What a tube's shape sets besides its junctions: the glottal end's impedance and
/// injection gain, the last section's 1/√Z0 and the lips' reflection filter.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct EndCoefficients {
    /// Gain from U to the wave leaving the glottis.
    pub inject: f64,
    /// Z0 of the first section, Pa·s/m³.
    pub z_first: f64,
    /// 1/√Z0 of the last section.
    pub inv_sqrt_z_last: f64,
    /// The lip reflection `(b0, b1, a1)`.
    pub lips: (f64, f64, f64),
    /// The areas of the two sections beside the velum's junction, m²: the three-port
    /// junction of the nose reads them (see `nose`).
    pub velum_sides_m2: (f64, f64),
}

impl EndCoefficients {
    /// The ends of a tube whose first section sounds with `first_area_m2` and whose last
    /// has `last_area_m2` and opens through lips of `lip_area_m2`, at `rate_hz`.
    pub fn of(
        params: &TubeParams,
        first_area_m2: f64,
        last_area_m2: f64,
        lip_area_m2: f64,
        rate_hz: f64,
    ) -> Self {
        let c = params.speed_of_sound_m_per_s;
        let rho_c = params.radiation.air_density_kg_per_m3 * c;
        // A flow source in parallel with the glottal impedance: p⁺ = r·p⁻ + Z0·(1 + r)/2·U,
        // in waves normalised by √Z0.
        let z_first = rho_c / first_area_m2;
        Self {
            inject: z_first.sqrt() * (1.0 + params.glottal_reflection) / 2.0,
            z_first,
            inv_sqrt_z_last: 1.0 / (rho_c / last_area_m2).sqrt(),
            lips: lip_reflection(params.lips, last_area_m2, lip_area_m2, rate_hz, c),
            velum_sides_m2: (first_area_m2, first_area_m2),
        }
    }

    const fn to_array(self) -> [f64; 8] {
        let (left, right) = self.velum_sides_m2;
        let (b0, b1, a1) = self.lips;
        [self.inject, self.z_first, self.inv_sqrt_z_last, b0, b1, a1, left, right]
    }

    const fn from_array(a: [f64; 8]) -> Self {
        Self {
            inject: a[0],
            z_first: a[1],
            inv_sqrt_z_last: a[2],
            lips: (a[3], a[4], a[5]),
            velum_sides_m2: (a[6], a[7]),
        }
    }

    /// `f` of each coefficient and its namesake in `other` (for a ramp between two).
    #[inline]
    pub fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let (a, b) = (self.to_array(), other.to_array());
        Self::from_array(core::array::from_fn(|i| f(a[i], b[i])))
    }
}

/// The per-step loss gain at `rate_hz`: the walls' bandwidth, and when `coupled` the
/// glottal reflection's, which the coupled glottal end no longer applies (see
/// [`super::Tube::set_coupled`]).
pub(super) fn loss_gain(params: &TubeParams, coupled: bool, rate_hz: f64) -> f64 {
    let glottal_hz = if coupled {
        let r = params.glottal_reflection.max(MIN_COUPLED_REFLECTION);
        -r.ln() * params.speed_of_sound_m_per_s
            / (2.0 * core::f64::consts::PI * params.tract_length_cm / 100.0)
    } else {
        0.0
    };
    (-core::f64::consts::PI * (params.loss_bandwidth_hz + glottal_hz) / rate_hz).exp()
}

/// The coefficients one step of the waves reads. The junctions' are f32, as the waves.
#[derive(Clone, Debug)]
pub(super) struct Coefficients {
    /// Reflection `k[j]` and transmission `t[j]` of the junction between sections `j − 1`
    /// and `j` (index 0 unused), each times the per-step loss gain, so that a junction is
    /// four multiplications and two additions. Zero from the last section on.
    pub k: Vec<f32>,
    pub t: Vec<f32>,
    /// The per-step loss gain ([`loss_gain`]).
    pub loss_gain: f64,
    /// The glottal reflection of the uncoupled glottal end.
    pub glottal_reflection: f64,
    /// An ideal open end at the lips instead of the reflection filter.
    pub open_lips: bool,
    /// The ends' coefficients, and the first section's impedance they give.
    pub ends: EndCoefficients,
    pub z_first: FirstImpedance,
    /// Where a consonant's noise enters (junction 0: nowhere).
    pub noise: NoiseSite,
    /// The junction the nose joins at (see `nose`).
    pub velum_junction: usize,
}

impl Coefficients {
    /// Zeros for junction arrays of length `len`, and no loss until the shape sets it.
    pub fn new(len: usize, params: &TubeParams) -> Self {
        Self {
            k: vec![0.0; len],
            t: vec![0.0; len],
            loss_gain: 1.0,
            glottal_reflection: params.glottal_reflection,
            open_lips: params.lips == LipModel::Open,
            ends: EndCoefficients::default(),
            z_first: FirstImpedance::new(1.0),
            noise: NoiseSite::default(),
            velum_junction: 1,
        }
    }

    /// Takes the ends' coefficients.
    #[inline]
    pub fn set_ends(&mut self, ends: EndCoefficients) {
        self.ends = ends;
        self.z_first = FirstImpedance::new(ends.z_first);
    }

    /// No junction from section `n` on scatters anything.
    pub fn silence_from(&mut self, n: usize) {
        self.k[n..].fill(0.0);
        self.t[n..].fill(0.0);
    }

    /// A section added at the glottis end of `n`: the junctions move up one, and the new
    /// first junction is transparent (until the shape glides to the new layout).
    pub fn add_section(&mut self, n: usize) {
        self.k.copy_within(1..n, 2);
        self.t.copy_within(1..n, 2);
        self.k[1] = 0.0;
        self.t[1] = self.loss_gain as f32;
    }

    /// Section 0 of `n` dropped: the junctions move down one.
    pub fn drop_section(&mut self, n: usize) {
        self.k.copy_within(2..n, 1);
        self.t.copy_within(2..n, 1);
        self.k[n - 1] = 0.0;
        self.t[n - 1] = 0.0;
    }
}
