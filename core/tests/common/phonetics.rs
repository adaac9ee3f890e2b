//! The consonants as the tests hold them: an articulation from the phoneme table, the
//! measures of a fricative, a hum and a closure, and the bounds of
//! `assets/phonemes/SOURCES.md` for each voice. The same for a tract driven alone and for
//! the engine singing lyrics.

use fulcrum_core::VoiceType;
use fulcrum_core::offline::spectrum::{band_level_db, spectral_peak_hz};
use fulcrum_core::phoneme::{Phoneme, PhonemeTable};
use fulcrum_core::tract::{Articulation, Constriction};
use fulcrum_core::voice_type::TRACT_LENGTHS_CM;

/// The voices every consonant test holds.
pub const VOICES: [VoiceType; 3] = [VoiceType::MAN, VoiceType::WOMAN, VoiceType::CHILD];

/// The voice's tract over a man's (17 cm), the `s` of the table's scaling rule.
pub fn size(voice: VoiceType) -> f64 {
    voice.tract_length_cm() / TRACT_LENGTHS_CM[0]
}

/// The articulation of phoneme `p` held by `voice`, reached to `degree`: the table's
/// constriction (place, extent, area × s²) and velum (× s²).
pub fn articulation(p: Phoneme, voice: VoiceType, degree: f64) -> Articulation {
    let t = PhonemeTable::builtin().expect("the phoneme table parses");
    let s2 = size(voice).powi(2);
    let constriction = t.number(p, "place_frac").map(|place| Constriction {
        place,
        extent: t.number(p, "extent_frac").unwrap_or(0.0),
        area_m2: t.number(p, "min_area_cm2").unwrap_or(0.0) * 1e-4 * s2,
        substrate_m2: 0.0,
    });
    let velum_m2 = t.number(p, "velum_cm2").unwrap_or(0.0) * 1e-4 * s2;
    Articulation { constriction, velum_m2, phoneme: Some((p, degree)) }
}

/// `a` with its constriction's area set to `area_m2`.
pub fn with_area(a: Articulation, area_m2: f64) -> Articulation {
    let constriction = a.constriction.map(|c| Constriction { area_m2, ..c });
    Articulation { constriction, ..a }
}

/// The highest peak of a fricative's spectrum above 1 kHz (below the voicing), Hz.
pub fn fricative_peak_hz(x: &[f64], fs_hz: f64) -> f64 {
    spectral_peak_hz(x, fs_hz, 1000.0, (0.45 * fs_hz).min(20_000.0)).expect("a band")
}

/// The least peak of /s/, Hz: 4.5 kHz for a man (the 2 cm front cavity's pole, Stevens
/// 1998 [n]; Jongman et al. 2000 measured 6839 Hz), × 17/L for the others.
pub fn s_peak_min_hz(voice: VoiceType) -> f64 {
    4500.0 / size(voice)
}

/// The band of /ʃ/'s peak, Hz: 2.3–4.5 kHz for a man (Jongman et al. 2000: 3820 Hz),
/// × 17/L for the others.
pub fn sh_peak_band_hz(voice: VoiceType) -> (f64, f64) {
    (2300.0 / size(voice), 4500.0 / size(voice))
}

/// The hum's tilt: the level in 1–4 kHz less that in 50–500 Hz, dB.
pub fn hum_tilt_db(x: &[f64], fs_hz: f64) -> f64 {
    band_level_db(x, fs_hz, 1000.0, 4000.0) - band_level_db(x, fs_hz, 50.0, 500.0)
}

/// The band of the murmur's first resonance, Hz: 200–350 Hz for a man (Stevens 250–300
/// [n], Hattori 1958 ~250, Klatt's FNP 270), the top × 17/L for the others.
pub fn murmur_band_hz(voice: VoiceType) -> (f64, f64) {
    (200.0, 350.0 / size(voice))
}
