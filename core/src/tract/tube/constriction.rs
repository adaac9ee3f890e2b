//! A consonant's constriction over the tube's vowel, and where its turbulence noise
//! enters the tube.
//!
//! The areas a period sounds with are the vowel substrate (the glided morph) with the
//! constriction superposed in the manner of Story (2005, JASA 117:3231): a place, an
//! extent and the narrowest area reached, all scaled with the tract (the place and the
//! extent are fractions of its length). Along the tract the constriction's weight `w(x)`
//! is 1 over its extent and falls linearly to 0 over a skirt as long as the extent behind
//! it, towards the glottis, where the tongue or the lips rise to the constriction; in
//! front of it the tract opens at once, at the tongue tip's edge or the lips' (this
//! module's choice: Story's function is smooth, its skirts are not in the phoneme table;
//! with a skirt in front as well, the long one of /ʃ/ reached as far forwards as /s/'s
//! and the two front cavities were one). The area follows `1/A = w/Ac + (1 − w)/Av`,
//! interpolated in the inverse area, so that a section takes the area with the same
//! acoustic inertance (`ρ·l/A`) as the profile over it, whatever the grid: a narrowing
//! shorter than a section still chokes it, and a closure closes the section it falls in
//! at every rate. A constriction only narrows (the smaller of it and the vowel's own
//! area).
//!
//! A constriction whose noise is made at the teeth (the coronal obstruents) raises the
//! jaw: the mouth in front of it is narrowed to at most [`FRONT_CAVITY_M2`] (× s²), by
//! the constriction's degree, so that the front cavity that shapes the noise is the
//! small one of a raised jaw and not the open vowel's (see there).
//!
//! The turbulence source enters as a pressure source at a junction (VocalTractLab's rule,
//! `assets/phonemes/phonemes.csv`'s `noise_place_frac`): at the teeth when the jet leaves
//! the constriction within 2 cm of them (/s ʃ t d/), one section downstream of the
//! constriction otherwise (/k g/), and in the middle of a constriction at or in front of
//! the teeth (the lips: /p b f v/).

use super::layout::Grid;
use crate::tract::Constriction;

/// The smallest area a section closes to, m²: 0.03 mm² (3·10⁻⁴ cm²). Not 0, since a
/// junction's coefficients divide by the sum of its two areas; and not much less: the
/// glottis goes on pushing air into a voiced closure, and this rigid tube has no yielding
/// walls to take it (the lumped airflow, `voice::articulation::aero`, carries the
/// closure's pressure Po), so the floor lets the tube's own pressure leak instead of
/// building up and clicking at the release. With 0.01 mm² (VocalTractLab's closed port)
/// the release of `[AA B AA B]` stepped 1.5 times the vowel's largest step, with 0.03 mm²
/// 1.01; with 0.1 mm² the closure of `[AA P AA]` leaked above −30 dB for its first 23 ms
/// (`consonants_do_not_click` and `a_voiceless_closure_is_silent_for_at_least_40_ms` in
/// `core/tests/consonants.rs`). A closed section lets through about `4·A_floor/A` of a
/// wave's amplitude from a section of area A, −58 dB from 1 cm².
pub(super) const CLOSURE_FLOOR_M2: f64 = 3e-8;

/// Where the teeth are, a fraction of the tract's length from the glottis: 1 cm behind
/// the lips of the man's 17 cm tract (the phoneme table's noise place for the sibilants).
const TEETH_FRAC: f64 = 0.94;

/// How close to the teeth a jet must end for its noise to be made there, a fraction of
/// the tract: VocalTractLab's 2 cm, of the man's 17 cm.
const JET_TO_TEETH_FRAC: f64 = 2.0 / 17.0;

/// The skirt of a constriction behind its extent, in extents.
const SKIRT_EXTENTS: f64 = 1.0;

/// The widest the mouth stays in front of a constriction that makes its noise at the
/// teeth, for the man's tract, m² (× s² for the others): 1.3 cm². This module's choice
/// for the jaw that the coronal fricatives and stops raise, which a vowel substrate does
/// not have: with the open /ɑ/'s 4–7 cm² in front of it, the front cavity of /s/ and /ʃ/
/// was one wide cavity and both peaked near 3.5 kHz and at 12–14 kHz; with 1.3 cm² the
/// man's /s/ peaks at 6.8 kHz and /ʃ/ at 2.5 kHz (`core/tests/consonants.rs`).
pub(super) const FRONT_CAVITY_M2: f64 = 1.3e-4;

/// The jaw a constriction raises: the widest the mouth in front of it stays, m², and how
/// far it is reached (0–1, the constriction's degree).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Jaw {
    pub front_m2: f64,
    pub degree: f64,
}

/// The integral of the constriction's weight from its place to `d` (a signed distance
/// from the place towards the lips, a fraction of the tract), for a half extent `h` and
/// a skirt `s` behind it.
fn weight_integral(d: f64, h: f64, s: f64) -> f64 {
    if d >= 0.0 {
        return d.min(h);
    }
    let x = d.abs();
    let one_sided = if x <= h {
        x
    } else if x <= h + s {
        let y = x - h;
        h + y - y * y / (2.0 * s)
    } else {
        h + 0.5 * s
    };
    -one_sided
}

/// The constriction's weight at `d` from its place.
fn weight(d: f64, h: f64, s: f64) -> f64 {
    if d >= 0.0 {
        // Within rounding of the edge, inside: a constriction that ends at the lips
        // (0.985 ± 0.015) closes them.
        return if d <= h + 1e-9 { 1.0 } else { 0.0 };
    }
    if s <= 0.0 {
        return if d.abs() <= h { 1.0 } else { 0.0 };
    }
    ((h + s - d.abs()) / s).clamp(0.0, 1.0)
}

/// An area `av` under the weight `w` of a constriction of narrowest area `ac`: the
/// inverse areas mixed, and never wider than `av`.
fn narrowed(av: f64, ac: f64, w: f64) -> f64 {
    if w <= 0.0 {
        return av;
    }
    (1.0 / (w / ac + (1.0 - w) / av)).min(av)
}

/// Lays `c` (and the `jaw` it raises, if any) over the areas `substrate` of the sections
/// of `grid` into `out`, and returns the lip opening that the substrate's `lip_m2`
/// narrows to.
pub(super) fn superpose(
    c: &Constriction,
    jaw: Option<Jaw>,
    grid: Grid,
    substrate: &[f64],
    lip_m2: f64,
    out: &mut [f64],
) -> f64 {
    let Grid { n, frac } = grid;
    let exact = n as f64 + frac;
    let h = 0.5 * c.extent.max(0.0);
    let s = SKIRT_EXTENTS * c.extent.max(0.0);
    let ac = c.area_m2.max(CLOSURE_FLOOR_M2);
    out[..n].copy_from_slice(&substrate[..n]);
    if let Some(Jaw { front_m2, degree }) = jaw {
        // Geometrically from the vowel's areas to the capped ones, by the degree.
        let d = degree.clamp(0.0, 1.0);
        let front = ((c.place + h) * exact - frac).ceil().max(0.0) as usize;
        for area in out.iter_mut().take(n).skip(front) {
            if *area > front_m2 {
                *area *= (front_m2 / *area).powf(d);
            }
        }
    }
    let reach = h + s;
    // The sections the constriction reaches: section 0 spans [0, (1 + frac)/exact],
    // section i ≥ 1 [(i + frac)/exact, (i + 1 + frac)/exact].
    let first = ((c.place - reach) * exact - frac).floor().max(0.0) as usize;
    let last = (((c.place + h) * exact - frac).ceil().max(0.0) as usize).min(n - 1);
    for (i, area) in out.iter_mut().enumerate().take(last + 1).skip(first) {
        let from = if i == 0 { 0.0 } else { (i as f64 + frac) / exact };
        let to = (i as f64 + 1.0 + frac) / exact;
        let w = if s <= 0.0 && h <= 0.0 {
            0.0
        } else {
            let integral = weight_integral(to - c.place, h, s.max(1e-12))
                - weight_integral(from - c.place, h, s.max(1e-12));
            integral / (to - from)
        };
        *area = narrowed(*area, ac, w.clamp(0.0, 1.0));
    }
    narrowed(lip_m2, ac, weight(1.0 - c.place, h, s))
}

/// Whether `c` makes its noise at the teeth (and so raises the jaw).
pub(super) fn at_the_teeth(c: &Constriction) -> bool {
    noise_place(c).0 == TEETH_FRAC
}

/// Where the turbulence noise of `c` enters the tube, a fraction of its length (see the
/// module docs), and whether one section further downstream (past the jet's end).
pub(super) fn noise_place(c: &Constriction) -> (f64, bool) {
    let jet_end = c.place + 0.5 * c.extent;
    if c.place >= TEETH_FRAC {
        (c.place, false)
    } else if TEETH_FRAC - jet_end <= JET_TO_TEETH_FRAC {
        (TEETH_FRAC, false)
    } else {
        (jet_end, true)
    }
}

/// The junction nearest the place `x` (a fraction of the tract) on `grid`, one section
/// further towards the lips with `downstream`: junction `j` joins sections `j − 1` and
/// `j`, at `(j + frac)/exact`. Within 1 to n − 1.
pub(super) fn junction_at(x: f64, grid: Grid, downstream: bool) -> usize {
    let Grid { n, frac } = grid;
    let j = (x * (n as f64 + frac) - frac).round().max(1.0) as usize + usize::from(downstream);
    j.min(n - 1)
}

/// The pressure source of the noise at one junction, in the tube's power-normalised
/// waves: `+p/2` into the wave leaving towards the lips and `−p/2` into the one leaving
/// towards the glottis (a series pressure source, a dipole), each over the √Z of its
/// section.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct NoiseSite {
    /// The junction, between sections `junction − 1` and `junction`; 0: no noise.
    pub junction: usize,
    /// `½·√(A/ρc)` of the section on the lips' side and on the glottis's side.
    pub to_lips: f64,
    pub to_glottis: f64,
}

impl NoiseSite {
    /// The site of `c`'s noise on `grid` with the sections `areas`, for `ρc`.
    pub fn of(c: &Constriction, grid: Grid, areas: &[f64], rho_c: f64) -> Self {
        let (x, downstream) = noise_place(c);
        let j = junction_at(x, grid, downstream);
        Self {
            junction: j,
            to_lips: 0.5 * (areas[j] / rho_c).sqrt(),
            to_glottis: 0.5 * (areas[j - 1] / rho_c).sqrt(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> Grid {
        Grid { n: 46, frac: 0.6 }
    }

    /// The weight's integral over the whole constriction is its extent plus half its
    /// skirt's length (a triangle behind it), and its derivative is the weight.
    #[test]
    fn the_weight_integrates_to_the_extent_and_a_skirt() {
        let (h, s) = (0.015, 0.03);
        let total = weight_integral(1.0, h, s) - weight_integral(-1.0, h, s);
        assert!((total - (2.0 * h + 0.5 * s)).abs() < 1e-12, "{total}");
        for d in [-0.05, -0.03, -0.01, 0.0, 0.02, 0.04] {
            let e = 1e-7;
            let slope = (weight_integral(d + e, h, s) - weight_integral(d - e, h, s)) / (2.0 * e);
            assert!((slope - weight(d, h, s)).abs() < 1e-6, "{d}: {slope}");
        }
    }

    /// A closure closes the sections it falls in to the floor's order at every grid, and
    /// leaves the sections away from it as they were; a narrowing never widens.
    #[test]
    fn a_closure_closes_and_a_narrowing_only_narrows() {
        let substrate = [3e-4; 128];
        let mut out = [0.0; 128];
        for n in [40, 46, 53, 90] {
            for frac in [0.0, 0.3, 0.9] {
                let g = Grid { n, frac };
                let c = Constriction { place: 0.88, extent: 0.03, area_m2: 0.0, substrate_m2: 0.0 };
                let lip = superpose(&c, None, g, &substrate, 3e-4, &mut out);
                let narrowest = out[..n].iter().copied().fold(f64::MAX, f64::min);
                assert!(narrowest < 3.0 * CLOSURE_FLOOR_M2, "{n} {frac}: {narrowest:e}");
                assert_eq!(out[5], 3e-4);
                assert_eq!(lip, 3e-4);
                let wide = Constriction { area_m2: 5e-4, ..c };
                superpose(&wide, None, g, &substrate, 3e-4, &mut out);
                assert!(out[..n].iter().all(|&a| a == 3e-4));
            }
        }
        // A bilabial closure closes the lips too.
        let c = Constriction { place: 0.985, extent: 0.03, area_m2: 0.0, substrate_m2: 0.0 };
        let lip = superpose(&c, None, grid(), &substrate, 3e-4, &mut out);
        assert!(lip < 2.0 * CLOSURE_FLOOR_M2, "{lip:e}");
    }

    /// VocalTractLab's rule: /s/ and /ʃ/ make their noise at the teeth, /k/ past its
    /// constriction, /p/ and /f/ in theirs.
    #[test]
    fn the_noise_enters_where_the_jet_ends() {
        let at = |place, extent| {
            noise_place(&Constriction { place, extent, area_m2: 1e-5, substrate_m2: 0.0 })
        };
        assert_eq!(at(0.91, 0.03), (TEETH_FRAC, false));
        assert_eq!(at(0.82, 0.06), (TEETH_FRAC, false));
        assert_eq!(at(0.88, 0.03), (TEETH_FRAC, false));
        let (k, downstream) = at(0.68, 0.09);
        assert!((k - 0.725).abs() < 1e-12 && downstream);
        assert_eq!(at(0.985, 0.03), (0.985, false));
        assert_eq!(at(0.95, 0.03), (0.95, false));
        let k = Constriction { place: 0.68, extent: 0.09, area_m2: 1e-5, substrate_m2: 0.0 };
        let site = NoiseSite::of(&k, grid(), &[1e-4; 64], 400.0);
        let g = grid();
        let x = (site.junction as f64 + g.frac) / (g.n as f64 + g.frac);
        assert!(x > 0.725 && x < 0.725 + 2.0 / g.n as f64, "{x}");
    }
}
