//! How a voice sings a syllable: its phonemes laid out in time ([`timeline`]), the
//! articulators moving towards each moment's targets, and the consonants' airflow
//! ([`aero`]). Once per control period the articulators move and hand the tracts their
//! [`Articulation`] and the fold its abduction; per sample the airflow gives the fold the
//! pressure across it and the tracts the noise of the constriction.
//!
//! Each articulator (the constriction's degree, place, extent and area, the velum's port,
//! the glottis's abduction) approaches its target by first-order target approximation,
//! `x → T + (x − T)·e^(−Δt/τ)` over each period, with the phoneme table's τ (12 ms,
//! VocalTractLab's). A consonant's constriction is superposed on the syllable's vowel
//! (Story 2005): the area it reaches moves from the vowel's own at its place towards its
//! target as its degree goes from 0 to 1 (past 1 for a closure, see
//! [`timeline::CLOSURE_AIM`]).

mod aero;
mod timeline;

use std::sync::OnceLock;

use crate::phoneme::PhonemeTable;
use crate::phoneme::targets::{PhonemeTargets, Substrate, TABLE_TRACT_LENGTH_CM};
use crate::phoneme::{Class, Phoneme, Syllable};
use crate::tract::{Articulation, Constriction, Tract};
use crate::vowel::{DataError, Vowel, VowelData};
pub(crate) use aero::AeroSample;
use aero::{Aero, AeroPeriod, gains};
pub(crate) use timeline::VowelMix;
use timeline::{Table, Timeline, VowelPath};

/// A constriction whose degree has fallen below this is gone: the tract is its vowel's.
const DEGREE_GONE: f64 = 1e-3;

/// A velum or glottis opening below this, with nothing asked of it, is closed, m² (0.01
/// mm², far below the 0.044 cm² of port where listeners hear a nasal, Story & Bunton
/// 2023).
const OPENING_GONE_M2: f64 = 1e-8;

/// The glottal area below which the folds vibrate again after a voiceless consonant, for
/// the man, m²: about 0.12 cm² (Stevens 1998, ch. 8, as the phoneme table quotes it).
const VOICING_AREA_M2: f64 = 0.12e-4;

/// Where the glottal noise enters and the tract's area there is measured, a fraction of
/// the tract: VocalTractLab's source 1.5 cm above the glottis (the table's HH noise
/// place), over ±1 cm.
const GLOTTAL_SOURCE_SPAN: (f64, f64) = (0.03, 0.15);

/// The tables a voice's timeline reads, built once.
#[derive(Debug)]
struct Tables {
    /// Each phoneme's targets, by [`Phoneme::index`].
    phonemes: [PhonemeTargets; 39],
    /// Each vowel's and diphthong's path, by [`Phoneme::index`].
    paths: [VowelPath; 39],
    /// The time a closure's approach takes from open, s.
    oral_lead_s: f64,
}

impl Table for Tables {
    fn targets(&self, p: Phoneme) -> &PhonemeTargets {
        &self.phonemes[p.index()]
    }

    fn vowel_path(&self, p: Phoneme) -> VowelPath {
        self.paths[p.index()]
    }

    fn oral_lead_s(&self) -> f64 {
        self.oral_lead_s
    }

    fn voicing_area_m2(&self) -> f64 {
        VOICING_AREA_M2
    }
}

/// The shipped tables, parsed and prepared on the first call.
fn tables() -> Result<&'static Tables, DataError> {
    static TABLES: OnceLock<Result<Tables, DataError>> = OnceLock::new();
    TABLES
        .get_or_init(|| {
            let phonemes = PhonemeTargets::all(PhonemeTable::builtin()?)?;
            let formants = VowelData::builtin()?;
            let mut paths = [VowelPath { start: VowelMix::of(Vowel::Aa), end_x: 0.0 }; 39];
            for p in Phoneme::ALL.into_iter().filter(|p| p.is_vowel()) {
                paths[p.index()] = vowel_path(&phonemes[p.index()], formants);
            }
            let tau = phonemes[Phoneme::P.index()].timing.tau_s;
            let aim = timeline::CLOSURE_AIM;
            Ok(Tables { phonemes, paths, oral_lead_s: tau * (aim / (aim - 1.0)).ln() })
        })
        .as_ref()
        .map_err(Clone::clone)
}

/// A vowel's or diphthong's path on the tracts' two-vowel morph. A diphthong glides from
/// its first vowel (or morph) to its second; where the second is neither vowel of the
/// first's morph (EY: a morph of iy and ae towards ih), it glides along that morph to the
/// point whose formants lie nearest the second vowel's, least squares in log frequency
/// over Peterson & Barney's men's F1–F3 (the table's EY weight was chosen the same way).
fn vowel_path(row: &PhonemeTargets, data: &VowelData) -> VowelPath {
    let (a, b, x) = match row.substrate {
        Substrate::Vowel { a, b } => b.map_or((a, a, 0.0), |(b, w)| (a, b, w)),
        Substrate::Context => (Vowel::Ah, Vowel::Ah, 0.0),
    };
    let Some(end) = row.end_vowel else {
        return VowelPath { start: VowelMix { a, b, x }, end_x: x };
    };
    if a == b {
        return VowelPath { start: VowelMix { a, b: end, x: 0.0 }, end_x: 1.0 };
    }
    let end_x = if end == b {
        1.0
    } else if end == a {
        0.0
    } else {
        let f = |v: Vowel| data.formants(v).frequencies_hz.map(f64::ln);
        let (fa, fb, fe) = (f(a), f(b), f(end));
        let (mut num, mut den) = (0.0, 0.0);
        for k in 0..3 {
            num += (fe[k] - fa[k]) * (fb[k] - fa[k]);
            den += (fb[k] - fa[k]) * (fb[k] - fa[k]);
        }
        (num / den).clamp(0.0, 1.0)
    };
    VowelPath { start: VowelMix { a, b, x }, end_x }
}

/// The frication a phoneme's constriction makes: VocalTractLab's gain for its place and
/// manner ([`gains`]) and the corner of its source filter (the table's `noise_fc_hz`);
/// none without a noise place in the table (sonorants, HH, whose noise is the
/// glottis's).
fn frication_of(row: &PhonemeTargets) -> (f64, f64) {
    let corner = row.noise_corner_hz.unwrap_or(1000.0);
    let (Some(_), Some(c)) = (row.noise_place, row.constriction) else {
        return (0.0, corner);
    };
    let lips = c.place >= 0.95;
    let velar = c.place <= 0.75;
    let gain = match row.phoneme.class() {
        Class::Stop if lips => gains::LABIAL_STOP,
        Class::Stop if velar => gains::VELAR,
        Class::Stop => gains::TEETH_STOP,
        Class::Fricative if lips => gains::LABIAL_FRICATIVE,
        Class::Fricative | Class::Affricate => gains::TEETH_FRICATIVE,
        _ => 0.0,
    };
    (gain, corner)
}

/// The constriction as it stands.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Oral {
    phoneme: Phoneme,
    place: f64,
    extent: f64,
    /// The area it aims at, m² (the voice's).
    area_m2: f64,
    /// How far it is made: 0 none, 1 its area reached, past 1 a closure held.
    degree: f64,
}

/// What a control period hands the voice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ArticulationPeriod {
    /// For the tracts, at the period's end.
    pub articulation: Articulation,
    /// The vowel the tract is shaped on (while a syllable is sung).
    pub substrate: Option<VowelMix>,
    /// The glottal abduction at the period's start and end, m².
    pub abduction_m2: (f64, f64),
    /// Whether the per-sample airflow runs (a constriction or an open glottis).
    pub aero: bool,
    /// The envelope may release now: the coda has been sung.
    pub release: bool,
}

/// A voice's articulation; see the [module](self) docs.
#[derive(Clone, Debug)]
pub(crate) struct Articulator {
    tables: &'static Tables,
    fs_hz: f64,
    timeline: Timeline,
    /// A syllable is being sung (the voice's vowel is the timeline's).
    engaged: bool,
    /// Anything is moving or held: the periods are worked out.
    active: bool,
    /// Samples since the syllable's note-on.
    elapsed: u64,
    /// The release is owed once the coda ends.
    release_owed: bool,
    oral: Option<Oral>,
    velum_m2: f64,
    abduction_m2: f64,
    abduction_for: Option<(Phoneme, f64)>,
    /// The area the constriction reached at the end of the last period, m².
    reached_m2: f64,
    /// The tract's size over the man's.
    scale: f64,
    aero: Aero,
    aero_on: bool,
}

impl Articulator {
    /// At rest, at `fs_hz`, its noise seeded by `seed`. Parses the phoneme table on the
    /// first call of any voice.
    pub(crate) fn new(fs_hz: f64, seed: u64) -> Result<Self, DataError> {
        Ok(Self {
            tables: tables()?,
            fs_hz,
            timeline: Timeline::new(),
            engaged: false,
            active: false,
            elapsed: 0,
            release_owed: false,
            oral: None,
            velum_m2: 0.0,
            abduction_m2: 0.0,
            abduction_for: None,
            reached_m2: 0.0,
            scale: 1.0,
            aero: Aero::new(fs_hz, seed),
            aero_on: false,
        })
    }

    /// The same with its noise seeded by `seed`.
    pub(crate) fn with_seed(&self, seed: u64) -> Self {
        Self { aero: Aero::new(self.fs_hz, seed), ..self.clone() }
    }

    /// Whether a syllable is being sung: the voice's vowel is the timeline's.
    pub(crate) const fn engaged(&self) -> bool {
        self.engaged
    }

    /// Whether anything is moving or held, so that the periods are worked out.
    pub(crate) const fn active(&self) -> bool {
        self.active
    }

    /// The latest sample of the airflow.
    pub(crate) const fn last_sample(&self) -> AeroSample {
        self.aero.last()
    }

    /// Starts `syllable` at a note-on: from silence, the mouth ready for its first phoneme
    /// (the articulators at their first targets); on a sounding voice, from where they
    /// are, singing first the coda the last syllable left unsung if its note was not
    /// released. `fallback` is the vowel a syllable without one is shaped on.
    pub(crate) fn start(&mut self, syllable: &Syllable, from_silence: bool, fallback: VowelMix) {
        let old = self.timeline;
        let leave = if self.engaged && !from_silence { old.unsung_coda() } else { &[] };
        let fallback =
            if self.engaged { old.final_substrate().unwrap_or(fallback) } else { fallback };
        let first_s = if from_silence { 0.0 } else { self.tables.oral_lead_s };
        self.timeline.start(self.tables, leave, syllable, first_s, fallback);
        self.engaged = true;
        self.active = true;
        self.elapsed = 0;
        self.release_owed = false;
        if from_silence {
            self.reset_state();
            let t = self.timeline.targets(self.tables, 0.0);
            let s2 = self.scale * self.scale;
            self.oral = t.oral.map(|c| Oral {
                phoneme: c.phoneme,
                place: c.target.place,
                extent: c.target.extent,
                area_m2: c.target.area_m2 * s2,
                degree: c.degree,
            });
            self.velum_m2 = t.velum_m2 * s2;
            self.abduction_m2 = t.abduction.0 * s2;
            self.abduction_for = t.abduction.1.map(|p| (p, t.abduction.0 * s2));
        }
    }

    /// A note without a syllable: the articulators return to rest, the vowel is the
    /// patch's again.
    pub(crate) fn stop(&mut self) {
        self.engaged = false;
        self.timeline = Timeline::new();
        self.release_owed = false;
    }

    /// The note-off: the coda is laid out from now. Returns whether the envelope's
    /// release waits for it ([`ArticulationPeriod::release`] says when it may go).
    pub(crate) fn release(&mut self) -> bool {
        if !self.engaged {
            return false;
        }
        let now = self.now_s();
        let end = self.timeline.release(self.tables, now);
        self.release_owed = end > now;
        self.release_owed
    }

    /// Silence at once: at rest, nothing sung.
    pub(crate) fn kill(&mut self) {
        self.stop();
        self.reset_state();
        self.active = false;
    }

    fn reset_state(&mut self) {
        self.oral = None;
        self.velum_m2 = 0.0;
        self.abduction_m2 = 0.0;
        self.abduction_for = None;
        self.reached_m2 = 0.0;
        self.aero.reset();
        self.aero_on = false;
    }

    fn now_s(&self) -> f64 {
        self.elapsed as f64 / self.fs_hz
    }

    /// Begins a control period of `span` samples for a tract of `tract_length_cm` sounding
    /// `tract`'s vowels, with the fold's `kt` and `ρ`: the articulators move towards the
    /// targets of the period's start. `None` when nothing moves or is held (and the
    /// tracts have the vowel's articulation). Never allocates.
    pub(crate) fn begin_period(
        &mut self,
        span: usize,
        tract: &Tract,
        tract_length_cm: f64,
        kt: f64,
        rho_kg_per_m3: f64,
    ) -> Option<ArticulationPeriod> {
        if !self.active {
            return None;
        }
        self.scale = tract_length_cm / TABLE_TRACT_LENGTH_CM;
        let s2 = self.scale * self.scale;
        let now = self.now_s();
        let tables = self.tables;
        let targets = if self.engaged {
            self.timeline.targets(tables, now)
        } else {
            timeline::Targets {
                oral: None,
                velum_m2: 0.0,
                abduction: (0.0, None),
                substrate: VowelMix::of(Vowel::Aa),
            }
        };
        let tau = tables.phonemes[Phoneme::Aa.index()].timing.tau_s;
        let k = 1.0 - (-(span as f64) / (self.fs_hz * tau)).exp();
        let approach = |x: &mut f64, target: f64| *x += k * (target - *x);
        match (targets.oral, &mut self.oral) {
            (Some(c), Some(o)) => {
                approach(&mut o.place, c.target.place);
                approach(&mut o.extent, c.target.extent);
                approach(&mut o.area_m2, c.target.area_m2 * s2);
                approach(&mut o.degree, c.degree);
                o.phoneme = c.phoneme;
            }
            (Some(c), None) => {
                self.oral = Some(Oral {
                    phoneme: c.phoneme,
                    place: c.target.place,
                    extent: c.target.extent,
                    area_m2: c.target.area_m2 * s2,
                    degree: k * c.degree,
                });
            }
            (None, Some(o)) => {
                approach(&mut o.degree, 0.0);
                if o.degree < DEGREE_GONE {
                    self.oral = None;
                }
            }
            (None, None) => {}
        }
        let velum_start = self.velum_m2;
        approach(&mut self.velum_m2, targets.velum_m2 * s2);
        if targets.velum_m2 == 0.0 && self.velum_m2 < OPENING_GONE_M2 {
            self.velum_m2 = 0.0;
        }
        let abduction_start = self.abduction_m2;
        let abduction_target = targets.abduction.0 * s2;
        approach(&mut self.abduction_m2, abduction_target);
        if let Some(p) = targets.abduction.1 {
            self.abduction_for = Some((p, abduction_target));
        }
        if abduction_target == 0.0 && self.abduction_m2 < OPENING_GONE_M2 {
            self.abduction_m2 = 0.0;
            self.abduction_for = None;
        }
        self.elapsed += span as u64;

        let substrate = targets.substrate;
        let mut articulation = Articulation { velum_m2: self.velum_m2, ..Articulation::VOWEL };
        let mut aero = None;
        if let Some(o) = self.oral {
            let from = o.place - 0.5 * o.extent;
            let to = o.place + 0.5 * o.extent;
            let sub = substrate_area_m2(tract, substrate, from, to);
            let reached = (sub + (o.area_m2 - sub) * o.degree).max(0.0);
            articulation.constriction = Some(Constriction {
                place: o.place,
                extent: o.extent,
                area_m2: reached,
                substrate_m2: sub,
            });
            articulation.phoneme = Some((o.phoneme, o.degree.min(1.0)));
            let start = if self.aero_on { self.reached_m2 } else { reached };
            self.reached_m2 = reached;
            let (gain, corner) = frication_of(tables.targets(o.phoneme));
            aero = Some((start, reached, sub, gain, corner));
        } else if let Some((p, target)) = self.abduction_for {
            articulation.phoneme = Some((p, (self.abduction_m2 / target).min(1.0)));
        }
        let voicing = VOICING_AREA_M2 * s2;
        let open_glottis = abduction_start > 0.0 || self.abduction_m2 > 0.0;
        let constricted = aero.is_some();
        let aero_on = constricted || open_glottis;
        if aero_on {
            let (start, reached, sub, gain, corner) = aero.unwrap_or((0.0, 0.0, 1.0, 0.0, 1000.0));
            let end_area =
                substrate_area_m2(tract, substrate, GLOTTAL_SOURCE_SPAN.0, GLOTTAL_SOURCE_SPAN.1);
            self.aero.begin_period(&AeroPeriod {
                constricted,
                reached_m2: (start, reached),
                substrate_m2: sub,
                velum_m2: (velum_start, self.velum_m2),
                frication_gain: gain,
                frication_corner_hz: corner,
                aspiration: (
                    (abduction_start / voicing).min(1.0),
                    (self.abduction_m2 / voicing).min(1.0),
                ),
                glottal_end_m2: end_area,
                scale: self.scale,
                kt,
                rho_kg_per_m3,
            });
        } else if self.aero_on {
            self.aero.reset();
        }
        self.aero_on = aero_on;
        let release =
            self.release_owed && self.elapsed as f64 / self.fs_hz >= self.timeline.end_s();
        if release {
            self.release_owed = false;
        }
        let at_rest = self.oral.is_none() && self.velum_m2 == 0.0 && self.abduction_m2 == 0.0;
        if !self.engaged && at_rest {
            self.active = false;
        }
        Some(ArticulationPeriod {
            articulation,
            substrate: self.engaged.then_some(substrate),
            abduction_m2: (abduction_start, self.abduction_m2),
            aero: aero_on,
            release,
        })
    }

    /// The airflow's geometry of the next piece of the period, whose samples lie `w` of
    /// the way through it (see [`aero`]).
    #[inline]
    pub(crate) fn geometry(&mut self, w: &[f64]) {
        self.aero.geometry(w);
    }

    /// One sample of the airflow (see [`aero`]), the `s`-th of the piece, `w` of the way
    /// through the period: the subglottal pressure `ps_pa` and the glottis's exit area
    /// `ag_m2`.
    #[inline]
    pub(crate) fn sample(&mut self, ps_pa: f64, ag_m2: f64, (s, w): (usize, f64)) -> AeroSample {
        self.aero.sample_at(ps_pa, ag_m2, s, w)
    }

    /// The glottal area below which the folds vibrate, for this voice, m².
    pub(crate) fn voicing_area_m2(&self) -> f64 {
        VOICING_AREA_M2 * self.scale * self.scale
    }

    /// Whether the glottis is spread past the area where the folds vibrate (a voiceless
    /// consonant's abduction): a syllable started from silence on one has it at once.
    pub(crate) fn spread_past_voicing(&self) -> bool {
        self.abduction_m2 >= self.voicing_area_m2()
    }
}

/// The area of the vowel mix `mix` between `from` and `to` (fractions of the tract), as
/// `tract`'s vowels have it: the mean of each vowel's sections there, mixed as the tube
/// mixes its shapes (geometrically).
fn substrate_area_m2(tract: &Tract, mix: VowelMix, from: f64, to: f64) -> f64 {
    let vowels = tract.vowels();
    let a = vowels.mean_area_m2(mix.a, from, to);
    if mix.x == 0.0 || mix.a == mix.b {
        return a;
    }
    let b = vowels.mean_area_m2(mix.b, from, to);
    (a.ln() * (1.0 - mix.x) + b.ln() * mix.x).exp()
}
