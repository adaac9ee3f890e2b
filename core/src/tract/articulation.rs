//! What a voice's phoneme timeline sets in its tract once per control period, beyond the
//! vowel morph: a consonant's constriction, the velum's opening, and the phoneme the
//! formant filter's parallel branch sings. A vowel has the default, which changes nothing.

use crate::phoneme::Phoneme;

/// The tract's shape for one control period beyond the vowel morph.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Articulation {
    /// A narrowing over the vowel substrate, if a consonant makes one.
    pub constriction: Option<Constriction>,
    /// The velopharyngeal port's area, m² (0: the nose closed).
    pub velum_m2: f64,
    /// The phoneme whose articulation this is, and how far it is reached (0–1): what the
    /// formant filter reads for its per-phoneme parallel branch.
    pub phoneme: Option<(Phoneme, f64)>,
}

impl Articulation {
    /// The articulation of a vowel: no constriction, the nose closed.
    pub const VOWEL: Self = Self { constriction: None, velum_m2: 0.0, phoneme: None };
}

/// A consonant's constriction over the vowel substrate, in the manner of Story (2005, "A
/// parametric model of the vocal tract area function for vowel and consonant
/// simulation", JASA 117:3231): a place, an extent and the narrowest area reached.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Constriction {
    /// Its centre, a fraction of the tract's length from the glottis (0–1): the same for
    /// every voice type, since it scales with the tract.
    pub place: f64,
    /// Its length, a fraction of the tract's length.
    pub extent: f64,
    /// The narrowest area it reaches, m², already scaled to the voice (0: a closure).
    pub area_m2: f64,
    /// The vowel's own area over its span, m²: what it narrows from (0 where not known).
    pub substrate_m2: f64,
}
