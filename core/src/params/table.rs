//! The rows of the parameter table, in the order hosts list them.
//!
//! Adding a parameter is one row here (with the field of [`Patch`](crate::voice::Patch) it reads and
//! writes); the plugin, presets, command line, README and editor follow from it. A row's
//! `id`, `key`, range, scale and choices never change once released: hosts and saved
//! states refer to them (ranges may only widen at the ends, choices only grow at the
//! end). Defaults cite their sources in `help`.

use super::{Choice, Display, Group, Kind, ParamInfo, Scale};
use crate::glottis::{Contact, Model};
use crate::tract::{DEFAULT_TRACT_LENGTH_CM, ShapeSet, TRACT_LENGTH_RANGE_CM, TractKind};
use crate::voice::{Drive, MAX_VOICES, Quality, VoiceMode};
use crate::voice_type::VoiceType;
use crate::vowel::Vowel;

/// The version of Fulcrum that the first table shipped with.
const V0_1: &str = "0.1.0";

const MODELS: &[Choice] =
    &[Choice { id: "seesaw", name: "Seesaw" }, Choice { id: "wave", name: "Surface wave" }];
const MODEL_OF: [Model; 2] = [Model::Seesaw, Model::SurfaceWave];

const DRIVES: &[Choice] =
    &[Choice { id: "regulated", name: "Regulated" }, Choice { id: "paper", name: "Paper" }];
const DRIVE_OF: [Drive; 2] = [Drive::Regulated, Drive::Paper];

const CONTACTS: &[Choice] =
    &[Choice { id: "sealed", name: "Sealed" }, Choice { id: "paper", name: "Paper (leak)" }];
const CONTACT_OF: [Contact; 2] = [Contact::Sealed, Contact::Paper];

const TRACTS: &[Choice] = &[
    Choice { id: "tube", name: "Tube" },
    Choice { id: "formant", name: "Formant filter" },
    Choice { id: "none", name: "None" },
];
const TRACT_OF: [TractKind; 3] = [TractKind::Tube, TractKind::Formant, TractKind::None];

const VOWELS: &[Choice] = &[
    Choice { id: "iy", name: "/i/ heed" },
    Choice { id: "ih", name: "/ɪ/ hid" },
    Choice { id: "eh", name: "/ɛ/ head" },
    Choice { id: "ae", name: "/æ/ had" },
    Choice { id: "aa", name: "/ɑ/ hod" },
    Choice { id: "ao", name: "/ɔ/ hawed" },
    Choice { id: "uh", name: "/ʊ/ hood" },
    Choice { id: "uw", name: "/u/ who'd" },
    Choice { id: "ah", name: "/ʌ/ hud" },
    Choice { id: "er", name: "/ɝ/ heard" },
];

const SHAPES: &[Choice] = &[
    Choice { id: "mri", name: "MRI (one man, as measured)" },
    Choice { id: "tuned", name: "Tuned to the voice's formants" },
];

/// The version that added the voice types and the tuned shapes.
const V0_2: &str = "0.2.0";

const MODES: &[Choice] = &[
    Choice { id: "poly", name: "Poly" },
    Choice { id: "mono", name: "Mono" },
    Choice { id: "legato", name: "Legato" },
];
const MODE_OF: [VoiceMode; 3] = [VoiceMode::Poly, VoiceMode::Mono, VoiceMode::Legato];

/// In the order of [`Quality::ALL`].
const QUALITIES: &[Choice] = &[
    Choice { id: "1x-raw", name: "1× raw" },
    Choice { id: "1x", name: "1× BLAMP" },
    Choice { id: "2x", name: "2× BLAMP" },
    Choice { id: "4x", name: "4× BLAMP" },
    Choice { id: "8x", name: "8× BLAMP" },
];

/// The entry of `all` at index `v` (the last one past the end: rows only write checked
/// values, and this keeps even a wrong one from panicking).
fn pick<T: Copy>(all: &[T], v: f64) -> T {
    all[(v as usize).min(all.len() - 1)]
}

/// The index of `x` in `all`, as a value; NaN for a value that is none of them (a
/// patch built by hand can hold one), which no row accepts, so validation replaces it.
fn index<T: PartialEq>(all: &[T], x: &T) -> f64 {
    all.iter().position(|a| a == x).map_or(f64::NAN, |i| i as f64)
}

/// Smoothing of the continuous controls of the glottis, the tract, the breath and the
/// level, s: long enough that a jump is a glide with no zipper noise, short enough to
/// feel immediate.
const GLIDE_S: f64 = 0.01;

/// Smoothing of the vibrato's rate and depth, s: slower, so that a jump in the middle
/// of a vibrato cycle is a change of its shape, not a kink.
const VIBRATO_GLIDE_S: f64 = 0.05;

/// Shown in the row's unit.
const fn plain(unit: &'static str, digits: usize) -> Display {
    Display::plain(unit, digits)
}

const LINEAR: Kind = Kind::Float { scale: Scale::Linear };

const fn skewed(exponent: f64) -> Kind {
    Kind::Float { scale: Scale::Skewed(exponent) }
}

/// A choice parameter's range.
const fn last(choices: &[Choice]) -> f64 {
    (choices.len() - 1) as f64
}

macro_rules! table {
    ($($variant:ident { $($field:ident: $value:expr),* $(,)? })*) => {
        /// Names one row of [`TABLE`].
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum Param {
            $(
                #[doc = concat!("The `", stringify!($variant), "` row.")]
                $variant,
            )*
        }

        impl Param {
            /// Every parameter, in table order.
            pub const ALL: [Self; [$(stringify!($variant)),*].len()] = [$(Self::$variant),*];
        }

        /// Every parameter of the instrument.
        pub const TABLE: [ParamInfo; [$(stringify!($variant)),*].len()] =
            [$(ParamInfo { $($field: $value),* }),*];
    };
}

table! {
    Model {
        id: "model", key: "model", name: "Model", group: Group::Glottis, unit: "",
        min: 0.0, max: last(MODELS), default: 0.0, kind: Kind::Choice(MODELS),
        display: plain("", 0), smoothing_s: 0.0, per_note: false, host: true, since: V0_1,
        help: "Exit law: the seesaw of eq. (4) or the surface wave of eq. (14); a change crossfades.",
        get: |p| index(&MODEL_OF, &p.model), set: |p, v| p.model = pick(&MODEL_OF, v),
    }
    X0 {
        id: "x0", key: "x0", name: "Fulcrum X0", group: Group::Glottis, unit: "m",
        min: -1e-3, max: 3e-3, default: 0.04e-2, kind: LINEAR,
        display: Display::scaled(" mm", 1e3, 3), smoothing_s: GLIDE_S, per_note: true,
        host: true, since: V0_1,
        help: "X0, the fulcrum's position in eq. (4); the paper's Section 4 value, 0.04 cm.",
        get: |p| p.glottis.x0_m, set: |p, v| p.glottis.x0_m = v,
    }
    R {
        id: "r", key: "r", name: "Ratio r", group: Group::Glottis, unit: "",
        min: 0.1, max: 4.0, default: 1.0, kind: skewed(-1.0), display: plain("", 2),
        smoothing_s: GLIDE_S, per_note: true, host: true, since: V0_1,
        help: "r = s/t, how far the exit swings for the entry's swing, eq. (4); Section 4: 1.",
        get: |p| p.glottis.r, set: |p, v| p.glottis.r = v,
    }
    K {
        id: "k", key: "k", name: "Stiffness K", group: Group::Glottis, unit: "N/m",
        min: 10.0, max: 500.0, default: 80.0, kind: skewed(-1.5),
        display: plain(" N/m", 1), smoothing_s: GLIDE_S, per_note: true, host: true,
        since: V0_1,
        help: "K of eq. (1): the fold's character at a note, its pitch in a drone; Table 1: 80 N/m.",
        get: |p| p.glottis.k_n_per_m, set: |p, v| p.glottis.k_n_per_m = v,
    }
    Ps {
        id: "ps", key: "ps", name: "Subglottal pressure Ps", group: Group::Glottis, unit: "Pa",
        min: 50.0, max: 3000.0, default: 800.0, kind: skewed(-1.0),
        display: plain(" Pa", 0), smoothing_s: GLIDE_S, per_note: true, host: true,
        since: V0_1,
        help: "Ps of eqs. (12)–(13) at full velocity, acting on sounding notes; 800 Pa, the upper lung pressure of speech and singing models (500–800 Pa, Titze 1994).",
        get: |p| p.glottis.ps_pa, set: |p, v| p.glottis.ps_pa = v,
    }
    M {
        id: "mass", key: "m", name: "Mass M", group: Group::Glottis, unit: "kg",
        min: 0.05e-3, max: 1e-3, default: 0.00016, kind: skewed(-1.0),
        display: Display::scaled(" g", 1e3, 3), smoothing_s: GLIDE_S, per_note: false,
        host: true, since: V0_1,
        help: "M of eq. (1); Table 1: 0.16 g.",
        get: |p| p.glottis.m_kg, set: |p, v| p.glottis.m_kg = v,
    }
    B {
        id: "damping", key: "b", name: "Damping B", group: Group::Glottis, unit: "N·s/m",
        min: 0.0, max: 0.05, default: 0.0065, kind: skewed(-1.0),
        display: plain(" N·s/m", 4), smoothing_s: GLIDE_S, per_note: false, host: true,
        since: V0_1,
        help: "B of eq. (1); with the regulated drive it sets the phonation threshold (Titze 1988). Table 2's surface-wave value, 0.0065 N·s/m.",
        get: |p| p.glottis.b_n_s_per_m, set: |p, v| p.glottis.b_n_s_per_m = v,
    }
    X01 {
        id: "x01", key: "x01", name: "Rest opening X01", group: Group::Glottis, unit: "m",
        min: 1e-6, max: 5e-4, default: 0.0005e-2, kind: skewed(-2.5),
        display: Display::scaled(" mm", 1e3, 3), smoothing_s: GLIDE_S, per_note: false,
        host: true, since: V0_1,
        help: "X01, the entry's rest opening in eq. (5); Section 4: 0.0005 cm.",
        get: |p| p.glottis.x01_m, set: |p, v| p.glottis.x01_m = v,
    }
    X02 {
        id: "x02", key: "x02", name: "Rest opening X02", group: Group::Glottis, unit: "m",
        min: 1e-6, max: 5e-4, default: 0.0005e-2, kind: skewed(-2.5),
        display: Display::scaled(" mm", 1e3, 3), smoothing_s: GLIDE_S, per_note: false,
        host: true, since: V0_1,
        help: "X02, the exit's rest opening in eq. (5); Section 4: 0.0005 cm.",
        get: |p| p.glottis.x02_m, set: |p, v| p.glottis.x02_m = v,
    }
    Tau {
        id: "tau", key: "tau", name: "Mucosal delay τ", group: Group::Glottis, unit: "s",
        min: 0.0, max: 5e-3, default: 0.00118, kind: LINEAR,
        display: Display::scaled(" ms", 1e3, 2), smoothing_s: GLIDE_S, per_note: false,
        host: true, since: V0_1,
        help: "τ of eq. (14), the surface wave's travel time; Table 2: 1.18 ms.",
        get: |p| p.glottis.tau_s, set: |p, v| p.glottis.tau_s = v,
    }
    L {
        id: "l", key: "l", name: "Glottis length L", group: Group::Glottis, unit: "m",
        min: 1e-3, max: 0.05, default: 0.014, kind: LINEAR,
        display: Display::scaled(" cm", 1e2, 2), smoothing_s: GLIDE_S, per_note: false,
        host: false, since: V0_1,
        help: "L of eq. (5); Table 1: 1.4 cm.",
        get: |p| p.glottis.l_m, set: |p, v| p.glottis.l_m = v,
    }
    Rho {
        id: "rho", key: "rho", name: "Air density ρ", group: Group::Glottis, unit: "kg/m³",
        min: 0.1, max: 2.0, default: 1.15, kind: LINEAR, display: plain(" kg/m³", 3),
        smoothing_s: GLIDE_S, per_note: false, host: false, since: V0_1,
        help: "ρ of eqs. (8) and (13); Table 1: 1.15 kg/m³.",
        get: |p| p.glottis.rho_kg_per_m3, set: |p, v| p.glottis.rho_kg_per_m3 = v,
    }
    Kt {
        id: "kt", key: "kt", name: "Pressure coefficient kt", group: Group::Glottis, unit: "",
        min: 0.1, max: 10.0, default: 1.1, kind: LINEAR, display: plain("", 2),
        smoothing_s: GLIDE_S, per_note: false, host: false, since: V0_1,
        help: "kt of eq. (9); 1.1, the empirical average of Scherer & Titze (1983).",
        get: |p| p.glottis.kt, set: |p, v| p.glottis.kt = v,
    }
    Sm {
        id: "sm", key: "sm", name: "Driven surface S_M", group: Group::Glottis, unit: "m²",
        min: 1e-8, max: 1e-3, default: 4.2e-5, kind: LINEAR,
        display: Display::scaled(" cm²", 1e4, 3), smoothing_s: GLIDE_S, per_note: false,
        host: false, since: V0_1,
        help: "S_M of eq. (6): fold length 1.4 cm times a male thickness of 0.3 cm (Titze 1988; Story & Titze 1995).",
        get: |p| p.glottis.sm_m2, set: |p, v| p.glottis.sm_m2 = v,
    }
    Drive {
        id: "drive", key: "drive", name: "Drive", group: Group::Glottis, unit: "",
        min: 0.0, max: last(DRIVES), default: 0.0, kind: Kind::Choice(DRIVES),
        display: plain("", 0), smoothing_s: 0.0, per_note: false, host: true, since: V0_1,
        help: "The seesaw's energy source: regulated aerodynamic negative damping, or the paper's equations alone.",
        get: |p| index(&DRIVE_OF, &p.drive), set: |p, v| p.drive = pick(&DRIVE_OF, v),
    }
    Contact {
        id: "contact", key: "contact", name: "Contact", group: Group::Glottis, unit: "",
        min: 0.0, max: last(CONTACTS), default: 0.0, kind: Kind::Choice(CONTACTS),
        display: plain("", 0), smoothing_s: 0.0, per_note: false, host: true, since: V0_1,
        help: "Closure: the folds seal, or eq. (5) as printed (a leak at contact).",
        get: |p| index(&CONTACT_OF, &p.contact), set: |p, v| p.contact = pick(&CONTACT_OF, v),
    }
    Tract {
        id: "tract", key: "tract", name: "Tract", group: Group::Tract, unit: "",
        min: 0.0, max: last(TRACTS), default: 0.0, kind: Kind::Choice(TRACTS),
        display: plain("", 0), smoothing_s: 0.0, per_note: false, host: true, since: V0_1,
        help: "Kelly-Lochbaum tube, formant filter or none; a change crossfades.",
        get: |p| index(&TRACT_OF, &p.tract), set: |p, v| p.tract = pick(&TRACT_OF, v),
    }
    TractLength {
        id: "tract_length", key: "tract_length_cm", name: "Tract length", group: Group::Tract,
        unit: "cm", min: TRACT_LENGTH_RANGE_CM.0, max: TRACT_LENGTH_RANGE_CM.1,
        default: DEFAULT_TRACT_LENGTH_CM, kind: LINEAR, display: plain(" cm", 1),
        smoothing_s: GLIDE_S, per_note: true, host: true, since: V0_1,
        help: "Length of the tube; 17 cm, an adult male's (Fant 1960).",
        get: |p| p.tract_length_cm, set: |p, v| p.tract_length_cm = v,
    }
    VowelA {
        id: "vowel_a", key: "vowel_a", name: "Vowel A", group: Group::Tract, unit: "",
        min: 0.0, max: last(VOWELS), default: 4.0, kind: Kind::Choice(VOWELS),
        display: plain("", 0), smoothing_s: 0.0, per_note: false, host: true, since: V0_1,
        help: "First vowel of the morph; /ɑ/.",
        get: |p| index(&Vowel::ALL, &p.vowel_a), set: |p, v| p.vowel_a = pick(&Vowel::ALL, v),
    }
    VowelB {
        id: "vowel_b", key: "vowel_b", name: "Vowel B", group: Group::Tract, unit: "",
        min: 0.0, max: last(VOWELS), default: 0.0, kind: Kind::Choice(VOWELS),
        display: plain("", 0), smoothing_s: 0.0, per_note: false, host: true, since: V0_1,
        help: "Second vowel of the morph; /i/.",
        get: |p| index(&Vowel::ALL, &p.vowel_b), set: |p, v| p.vowel_b = pick(&Vowel::ALL, v),
    }
    Shapes {
        id: "shapes", key: "shapes", name: "Tube shapes", group: Group::Tract, unit: "",
        min: 0.0, max: last(SHAPES), default: 0.0, kind: Kind::Choice(SHAPES),
        display: plain("", 0), smoothing_s: 0.0, per_note: false, host: false, since: V0_2,
        help: "The tube's area functions: Story's MRI shapes (2008) as measured, or tuned to the voice type's Peterson & Barney (1952) formants; read when the engine is built.",
        get: |p| index(&ShapeSet::ALL, &p.shapes), set: |p, v| p.shapes = pick(&ShapeSet::ALL, v),
    }
    VoiceSize {
        id: "voice", key: "voice", name: "Voice type", group: Group::Tract, unit: "",
        min: VoiceType::SIZE_RANGE.0, max: VoiceType::SIZE_RANGE.1, default: 0.0, kind: LINEAR,
        display: plain("", 2), smoothing_s: 0.0, per_note: false, host: false, since: V0_2,
        help: "The speaker whose formants the vowels aim for: 0 man, 1 woman, 2 child (Peterson & Barney 1952), sizes between mixed; read when the engine is built (`fulcrum render --voice` also sets the tract length and the fold).",
        get: |p| p.voice.size(), set: |p, v| p.voice = VoiceType::new(v).unwrap_or(VoiceType::MAN),
    }
    Morph {
        id: "morph", key: "morph", name: "Vowel morph", group: Group::Tract, unit: "",
        min: 0.0, max: 1.0, default: 0.0, kind: LINEAR, display: Display::percent(1),
        smoothing_s: GLIDE_S, per_note: true, host: true, since: V0_1,
        help: "From vowel A (0) to vowel B (1).",
        get: |p| p.morph, set: |p, v| p.morph = v,
    }
    Breathiness {
        id: "breath", key: "breathiness", name: "Breathiness", group: Group::Expression,
        unit: "", min: 0.0, max: 1.0, default: 0.05, kind: LINEAR,
        display: Display::percent(1), smoothing_s: GLIDE_S, per_note: true, host: true,
        since: V0_1,
        help: "Aspiration noise carried by the flow; 5%, about 26 dB below the voiced sound.",
        get: |p| p.breathiness, set: |p, v| p.breathiness = v,
    }
    VibratoRate {
        id: "vib_rate", key: "vibrato_rate_hz", name: "Vibrato rate", group: Group::Expression,
        unit: "Hz", min: 0.0, max: 12.0, default: 5.5, kind: LINEAR, display: plain(" Hz", 2),
        smoothing_s: VIBRATO_GLIDE_S, per_note: false, host: true, since: V0_1,
        help: "5.5 Hz: singers' vibrato is 5–7 Hz (Sundberg 1987).",
        get: |p| p.vibrato_rate_hz, set: |p, v| p.vibrato_rate_hz = v,
    }
    VibratoDepth {
        id: "vib_depth", key: "vibrato_depth_cents", name: "Vibrato depth",
        group: Group::Expression, unit: "cents", min: 0.0, max: 200.0, default: 30.0,
        kind: skewed(-1.0), display: plain(" cents", 1), smoothing_s: VIBRATO_GLIDE_S,
        per_note: true, host: true, since: V0_1,
        help: "Peak deviation; ±30 cents, within singers' ±0.3 to ±1 semitone (Sundberg 1987).",
        get: |p| p.vibrato_depth_cents, set: |p, v| p.vibrato_depth_cents = v,
    }
    VibratoDelay {
        id: "vib_delay", key: "vibrato_delay_s", name: "Vibrato delay",
        group: Group::Expression, unit: "s", min: 0.0, max: 3.0, default: 0.3, kind: LINEAR,
        display: plain(" s", 2), smoothing_s: 0.0, per_note: false, host: true, since: V0_1,
        help: "Time from note-on until the vibrato has faded in.",
        get: |p| p.vibrato_delay_s, set: |p, v| p.vibrato_delay_s = v,
    }
    Jitter {
        id: "jitter", key: "jitter", name: "Jitter", group: Group::Expression, unit: "",
        min: 0.0, max: 0.05, default: 0.005, kind: LINEAR, display: Display::percent(2),
        smoothing_s: 0.0, per_note: false, host: true, since: V0_1,
        help: "Cycle-to-cycle pitch perturbation; 0.5%, healthy voices stay under 1% (Baken 1987).",
        get: |p| p.jitter, set: |p, v| p.jitter = v,
    }
    Shimmer {
        id: "shimmer", key: "shimmer_db", name: "Shimmer", group: Group::Expression, unit: "dB",
        min: 0.0, max: 3.0, default: 0.3, kind: LINEAR, display: plain(" dB", 2),
        smoothing_s: 0.0, per_note: false, host: true, since: V0_1,
        help: "Cycle-to-cycle pressure perturbation; 0.3 dB, healthy voices stay under 0.35 dB (Baken 1987).",
        get: |p| p.shimmer_db, set: |p, v| p.shimmer_db = v,
    }
    Attack {
        id: "attack", key: "attack_s", name: "Attack", group: Group::Voices, unit: "s",
        min: 0.001, max: 5.0, default: 0.04, kind: skewed(-2.0),
        display: Display::scaled(" ms", 1e3, 1), smoothing_s: 0.0, per_note: false,
        host: true, since: V0_1,
        help: "Rise of a note's pressure; 40 ms, a sung onset.",
        get: |p| p.attack_s, set: |p, v| p.attack_s = v,
    }
    Release {
        id: "release", key: "release_s", name: "Release", group: Group::Voices, unit: "s",
        min: 0.001, max: 10.0, default: 0.12, kind: skewed(-2.0),
        display: Display::scaled(" ms", 1e3, 1), smoothing_s: 0.0, per_note: false,
        host: true, since: V0_1,
        help: "Fall of a note's pressure after its release; 120 ms, a sung offset.",
        get: |p| p.release_s, set: |p, v| p.release_s = v,
    }
    VelocitySensitivity {
        id: "vel_sens", key: "velocity_sensitivity", name: "Velocity sensitivity",
        group: Group::Voices, unit: "", min: 0.0, max: 1.0, default: 0.6, kind: LINEAR,
        display: Display::percent(1), smoothing_s: 0.0, per_note: false, host: true,
        since: V0_1,
        help: "How much a soft velocity lowers the note's pressure below Ps.",
        get: |p| p.velocity_sensitivity, set: |p, v| p.velocity_sensitivity = v,
    }
    Voices {
        id: "voices", key: "voices", name: "Voices", group: Group::Voices, unit: "",
        min: 1.0, max: MAX_VOICES as f64, default: 8.0, kind: Kind::Int,
        display: plain("", 0), smoothing_s: 0.0, per_note: false, host: true, since: V0_1,
        help: "Voices that may sound at once.",
        get: |p| p.voices as f64, set: |p, v| p.voices = v as usize,
    }
    Mode {
        id: "mode", key: "mode", name: "Voice mode", group: Group::Voices, unit: "",
        min: 0.0, max: last(MODES), default: 0.0, kind: Kind::Choice(MODES),
        display: plain("", 0), smoothing_s: 0.0, per_note: false, host: true, since: V0_1,
        help: "Poly; mono (last-note priority); legato (one voice gliding, no new attack).",
        get: |p| index(&MODE_OF, &p.mode), set: |p, v| p.mode = pick(&MODE_OF, v),
    }
    Glide {
        id: "glide", key: "glide_s", name: "Glide", group: Group::Voices, unit: "s",
        min: 0.0, max: 2.0, default: 0.08, kind: skewed(-1.5),
        display: Display::scaled(" ms", 1e3, 1), smoothing_s: 0.0, per_note: false,
        host: true, since: V0_1,
        help: "Portamento time of legato glides.",
        get: |p| p.glide_s, set: |p, v| p.glide_s = v,
    }
    BendRange {
        id: "bend_range", key: "bend_range_semitones", name: "Pitch-bend range",
        group: Group::Voices, unit: "semitones", min: 0.0, max: 24.0, default: 2.0,
        kind: Kind::Int, display: plain(" st", 0), smoothing_s: 0.0, per_note: false,
        host: true, since: V0_1,
        help: "Pitch bend each way; 2 semitones, General MIDI's default.",
        get: |p| p.bend_range_semitones, set: |p, v| p.bend_range_semitones = v,
    }
    Drone {
        id: "drone", key: "drone", name: "Drone (K sets pitch)", group: Group::Voices, unit: "",
        min: 0.0, max: 1.0, default: 0.0, kind: Kind::Toggle, display: plain("", 0),
        smoothing_s: 0.0, per_note: false, host: true, since: V0_1,
        help: "The pitch is the fold's own √(K/M)/2π instead of the note's.",
        get: |p| f64::from(u8::from(p.drone)), set: |p, v| p.drone = v != 0.0,
    }
    Quality {
        id: "quality", key: "quality", name: "Quality", group: Group::Output, unit: "",
        min: 0.0, max: last(QUALITIES), default: 2.0, kind: Kind::Choice(QUALITIES),
        display: plain("", 0), smoothing_s: 0.0, per_note: false, host: true, since: V0_1,
        help: "The source's oversampling and polyBLAMP corners; 2×, the cheapest that keeps an 880 Hz /ɑ/ at 44.1 kHz 60 dB above its aliases.",
        get: |p| index(&Quality::ALL, &p.quality), set: |p, v| p.quality = pick(&Quality::ALL, v),
    }
    Gain {
        id: "gain", key: "gain_db", name: "Output gain", group: Group::Output, unit: "dB",
        min: -60.0, max: 24.0, default: 0.0, kind: LINEAR, display: plain(" dB", 1),
        smoothing_s: GLIDE_S, per_note: true, host: true, since: V0_1,
        help: "Level of the output.",
        get: |p| p.gain_db, set: |p, v| p.gain_db = v,
    }
    Mpe {
        id: "mpe", key: "mpe", name: "MPE", group: Group::Voices, unit: "",
        min: 0.0, max: 1.0, default: 0.0, kind: Kind::Toggle, display: plain("", 0),
        smoothing_s: 0.0, per_note: false, host: true, since: V0_2,
        help: "MIDI read as MPE (RP-053): each note on a member channel of its own, its bend (±48 semitones until RPN 0 sets a range), pressure and controller 74 its own; an MPE configuration message (RPN 6) also switches it on.",
        get: |p| f64::from(u8::from(p.mpe)), set: |p, v| p.mpe = v != 0.0,
    }
}
