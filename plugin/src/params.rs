//! The plugin's parameters, grouped as a host shows them, and their mapping to a
//! [`Patch`].
//!
//! Every parameter is automatable and has a stable string ID (the state and the hosts'
//! automation refer to it). Values are in the units the display shows (mm, g, Pa, ms,
//! %); [`FulcrumParams::patch`] converts them to the SI units of the core.
//!
//! # Presets
//!
//! The `preset` parameter selects the patch the other parameters start from: every
//! parameter at its default value takes the preset's value, every parameter moved away
//! from its default overrides it. With the `Init` preset the parameters are the patch.
//! (nice-plug gives a plugin without an editor no way to move its own parameters, so a
//! preset cannot rewrite them; resetting a parameter to its default returns it to the
//! preset's value.)
//!
//! # Smoothing
//!
//! The engine glides every continuous control of the glottis, the tract, the breath and
//! the gain per sample (a 10 ms one-pole, `CONTROL_SMOOTHING_S`), so those parameters are
//! passed on unsmoothed. The vibrato's rate and depth, which the engine reads as they
//! come, glide in nice-plug's linear smoother over 50 ms.

use std::sync::Arc;

use fulcrum_core::glottis::{Contact, Model, ParamId};
use fulcrum_core::preset;
use fulcrum_core::tract::TractKind;
use fulcrum_core::voice::{Drive, MAX_VOICES, Patch, Quality, VoiceMode};
use fulcrum_core::vowel::Vowel;
use nice_plug::plugin::ParamValue;
use nice_plug::prelude::*;

/// Glide of the vibrato's rate and depth, ms.
const VIBRATO_SMOOTHING_MS: f32 = 50.0;

/// A factory preset to start from.
#[derive(Enum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum PresetChoice {
    /// [`Patch::default`].
    #[id = "init"]
    #[name = "Init"]
    Init,
    /// `assets/presets/fig3.fulcrum`.
    #[id = "fig3"]
    #[name = "Fig. 3 (paper)"]
    Fig3,
    /// `assets/presets/table2.fulcrum`.
    #[id = "table2"]
    #[name = "Table 2 match (paper)"]
    Table2,
    /// `assets/presets/bass.fulcrum`.
    #[id = "bass"]
    #[name = "Bass"]
    Bass,
    /// `assets/presets/tenor.fulcrum`.
    #[id = "tenor"]
    #[name = "Tenor"]
    Tenor,
    /// `assets/presets/whisper.fulcrum`.
    #[id = "whisper"]
    #[name = "Breathy whisper"]
    Whisper,
    /// `assets/presets/choir.fulcrum`.
    #[id = "choir"]
    #[name = "Choir pad"]
    Choir,
}

impl PresetChoice {
    /// Every choice, in menu order; index `i > 0` is factory preset `i − 1`.
    pub const ALL: [Self; 7] =
        [Self::Init, Self::Fig3, Self::Table2, Self::Bass, Self::Tenor, Self::Whisper, Self::Choir];

    /// The patch this choice starts from. Reads the preset's file: allocates.
    pub fn patch(self) -> Patch {
        self.factory_id().and_then(preset::find).map_or_else(Patch::default, |f| f.preset.patch)
    }

    /// The factory preset's short name (`None` for Init).
    pub const fn factory_id(self) -> Option<&'static str> {
        match self {
            Self::Init => None,
            Self::Fig3 => Some("fig3"),
            Self::Table2 => Some("table2"),
            Self::Bass => Some("bass"),
            Self::Tenor => Some("tenor"),
            Self::Whisper => Some("whisper"),
            Self::Choir => Some("choir"),
        }
    }
}

/// Exit law of the glottis.
#[derive(Enum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelChoice {
    /// The paper's seesaw model.
    #[id = "seesaw"]
    #[name = "Seesaw"]
    Seesaw,
    /// The surface-wave model.
    #[id = "wave"]
    #[name = "Surface wave"]
    SurfaceWave,
}

/// Energy source of the seesaw.
#[derive(Enum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum DriveChoice {
    /// Regulated negative damping.
    #[id = "regulated"]
    #[name = "Regulated"]
    Regulated,
    /// The paper's equations, no energy source.
    #[id = "paper"]
    #[name = "Paper"]
    Paper,
}

/// Contact law.
#[derive(Enum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactChoice {
    /// The folds seal when they touch.
    #[id = "sealed"]
    #[name = "Sealed"]
    Sealed,
    /// Eq. (5) as printed (a leak at contact).
    #[id = "paper"]
    #[name = "Paper (leak)"]
    Paper,
}

/// Vocal tract kind.
#[derive(Enum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum TractChoice {
    /// Kelly-Lochbaum tube.
    #[id = "tube"]
    #[name = "Tube"]
    Tube,
    /// Formant filter.
    #[id = "formant"]
    #[name = "Formant filter"]
    Formant,
    /// No tract.
    #[id = "none"]
    #[name = "None"]
    None,
}

/// One of the ten vowels.
#[derive(Enum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum VowelChoice {
    /// /i/.
    #[id = "iy"]
    #[name = "/i/ heed"]
    Iy,
    /// /ɪ/.
    #[id = "ih"]
    #[name = "/ɪ/ hid"]
    Ih,
    /// /ɛ/.
    #[id = "eh"]
    #[name = "/ɛ/ head"]
    Eh,
    /// /æ/.
    #[id = "ae"]
    #[name = "/æ/ had"]
    Ae,
    /// /ɑ/.
    #[id = "aa"]
    #[name = "/ɑ/ hod"]
    Aa,
    /// /ɔ/.
    #[id = "ao"]
    #[name = "/ɔ/ hawed"]
    Ao,
    /// /ʊ/.
    #[id = "uh"]
    #[name = "/ʊ/ hood"]
    Uh,
    /// /u/.
    #[id = "uw"]
    #[name = "/u/ who'd"]
    Uw,
    /// /ʌ/.
    #[id = "ah"]
    #[name = "/ʌ/ hud"]
    Ah,
    /// /ɝ/.
    #[id = "er"]
    #[name = "/ɝ/ heard"]
    Er,
}

impl VowelChoice {
    const ALL: [Self; 10] = [
        Self::Iy,
        Self::Ih,
        Self::Eh,
        Self::Ae,
        Self::Aa,
        Self::Ao,
        Self::Uh,
        Self::Uw,
        Self::Ah,
        Self::Er,
    ];

    fn vowel(self) -> Vowel {
        Vowel::ALL[self as usize]
    }

    /// The choice of a vowel.
    pub fn of(v: Vowel) -> Self {
        Self::ALL[v.index()]
    }
}

/// Voice allocation.
#[derive(Enum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModeChoice {
    /// Polyphonic.
    #[id = "poly"]
    #[name = "Poly"]
    Poly,
    /// One voice, retriggered.
    #[id = "mono"]
    #[name = "Mono"]
    Mono,
    /// One voice, gliding.
    #[id = "legato"]
    #[name = "Legato"]
    Legato,
}

/// Oversampling and corner correction.
#[derive(Enum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum QualityChoice {
    /// 1×, no correction.
    #[id = "1x-raw"]
    #[name = "1× raw"]
    Raw,
    /// 1× with polyBLAMP.
    #[id = "1x"]
    #[name = "1× BLAMP"]
    X1,
    /// 2× with polyBLAMP.
    #[id = "2x"]
    #[name = "2× BLAMP"]
    X2,
    /// 4× with polyBLAMP.
    #[id = "4x"]
    #[name = "4× BLAMP"]
    X4,
    /// 8× with polyBLAMP.
    #[id = "8x"]
    #[name = "8× BLAMP"]
    X8,
}

impl QualityChoice {
    const ALL: [Self; 5] = [Self::Raw, Self::X1, Self::X2, Self::X4, Self::X8];

    fn quality(self) -> Quality {
        Quality::ALL[self as usize]
    }

    fn of(q: Quality) -> Self {
        Quality::ALL.iter().position(|x| *x == q).map_or(Self::X2, |i| Self::ALL[i])
    }
}

fn float(
    name: &str,
    default: f64,
    min: f32,
    max: f32,
    unit: &'static str,
    digits: usize,
) -> FloatParam {
    float_skewed(name, default, min, max, 0.0, unit, digits)
}

/// A float parameter; `skew` is the exponent of 2 of the range's skew factor (0 for
/// linear, negative to give the low end more travel).
fn float_skewed(
    name: &str,
    default: f64,
    min: f32,
    max: f32,
    skew: f32,
    unit: &'static str,
    digits: usize,
) -> FloatParam {
    let range = if skew == 0.0 {
        FloatRange::Linear { min, max }
    } else {
        FloatRange::Skewed { min, max, factor: FloatRange::skew_factor(skew) }
    };
    FloatParam::new(name, (default as f32).clamp(min, max), range)
        .with_unit(unit)
        .with_value_to_string(formatters::v2s_f32_rounded(digits))
}

fn percent(name: &str, default: f64) -> FloatParam {
    FloatParam::new(name, default as f32, FloatRange::Linear { min: 0.0, max: 1.0 })
        .with_unit("%")
        .with_value_to_string(formatters::v2s_f32_percentage(1))
        .with_string_to_value(formatters::s2v_f32_percentage())
}

/// The preset selector.
#[derive(Params)]
pub struct PresetParams {
    /// The factory preset the other parameters start from.
    #[id = "preset"]
    pub preset: EnumParam<PresetChoice>,
}

/// The vocal folds.
#[derive(Params)]
pub struct GlottisGroup {
    /// Exit law.
    #[id = "model"]
    pub model: EnumParam<ModelChoice>,
    /// X0, mm.
    #[id = "x0"]
    pub x0_mm: FloatParam,
    /// r.
    #[id = "r"]
    pub r: FloatParam,
    /// K, N/m.
    #[id = "k"]
    pub k: FloatParam,
    /// Ps at full velocity, Pa.
    #[id = "ps"]
    pub ps: FloatParam,
    /// M, g.
    #[id = "mass"]
    pub mass_g: FloatParam,
    /// B, N·s/m.
    #[id = "damping"]
    pub damping: FloatParam,
    /// X01, mm.
    #[id = "x01"]
    pub x01_mm: FloatParam,
    /// X02, mm.
    #[id = "x02"]
    pub x02_mm: FloatParam,
    /// τ, ms.
    #[id = "tau"]
    pub tau_ms: FloatParam,
    /// Drive.
    #[id = "drive"]
    pub drive: EnumParam<DriveChoice>,
    /// Contact law.
    #[id = "contact"]
    pub contact: EnumParam<ContactChoice>,
}

/// The vocal tract.
#[derive(Params)]
pub struct TractGroup {
    /// Tract kind.
    #[id = "tract"]
    pub tract: EnumParam<TractChoice>,
    /// Length, cm.
    #[id = "tract_length"]
    pub length_cm: FloatParam,
    /// First vowel.
    #[id = "vowel_a"]
    pub vowel_a: EnumParam<VowelChoice>,
    /// Second vowel.
    #[id = "vowel_b"]
    pub vowel_b: EnumParam<VowelChoice>,
    /// Morph, 0–1.
    #[id = "morph"]
    pub morph: FloatParam,
}

/// Breath, vibrato and perturbations.
#[derive(Params)]
pub struct ExpressionGroup {
    /// Breathiness, 0–1.
    #[id = "breath"]
    pub breathiness: FloatParam,
    /// Vibrato rate, Hz.
    #[id = "vib_rate"]
    pub vibrato_rate_hz: FloatParam,
    /// Vibrato depth, cents.
    #[id = "vib_depth"]
    pub vibrato_depth_cents: FloatParam,
    /// Vibrato delay, s.
    #[id = "vib_delay"]
    pub vibrato_delay_s: FloatParam,
    /// Jitter, 0–0.05.
    #[id = "jitter"]
    pub jitter: FloatParam,
    /// Shimmer, dB.
    #[id = "shimmer"]
    pub shimmer_db: FloatParam,
}

/// Envelope and voices.
#[derive(Params)]
pub struct VoicesGroup {
    /// Attack, ms.
    #[id = "attack"]
    pub attack_ms: FloatParam,
    /// Release, ms.
    #[id = "release"]
    pub release_ms: FloatParam,
    /// Velocity sensitivity, 0–1.
    #[id = "vel_sens"]
    pub velocity_sensitivity: FloatParam,
    /// Number of voices.
    #[id = "voices"]
    pub voices: IntParam,
    /// Poly, mono or legato.
    #[id = "mode"]
    pub mode: EnumParam<ModeChoice>,
    /// Portamento, ms.
    #[id = "glide"]
    pub glide_ms: FloatParam,
    /// Pitch-bend range, semitones.
    #[id = "bend_range"]
    pub bend_range: IntParam,
    /// Drone: the stiffness sets the pitch.
    #[id = "drone"]
    pub drone: BoolParam,
}

/// Quality and level.
#[derive(Params)]
pub struct OutputGroup {
    /// Oversampling.
    #[id = "quality"]
    pub quality: EnumParam<QualityChoice>,
    /// Output gain, dB.
    #[id = "gain"]
    pub gain_db: FloatParam,
}

/// Every parameter of the plugin.
#[derive(Params)]
pub struct FulcrumParams {
    /// Preset selector.
    #[nested(group = "Preset")]
    pub preset: PresetParams,
    /// The folds.
    #[nested(group = "Glottis")]
    pub glottis: GlottisGroup,
    /// The tract.
    #[nested(group = "Vowel and tract")]
    pub tract: TractGroup,
    /// Expression.
    #[nested(group = "Expression")]
    pub expression: ExpressionGroup,
    /// Envelope and voices.
    #[nested(group = "Envelope and voices")]
    pub voices: VoicesGroup,
    /// Output.
    #[nested(group = "Output")]
    pub output: OutputGroup,
}

impl Default for FulcrumParams {
    fn default() -> Self {
        Self::new(&Patch::default())
    }
}

impl FulcrumParams {
    /// Parameters whose defaults are the values of `d`.
    pub fn new(d: &Patch) -> Self {
        let g = &d.glottis;
        let smooth = SmoothingStyle::Linear(VIBRATO_SMOOTHING_MS);
        Self {
            preset: PresetParams { preset: EnumParam::new("Preset", PresetChoice::Init) },
            glottis: GlottisGroup {
                model: EnumParam::new(
                    "Model",
                    if d.model == Model::Seesaw {
                        ModelChoice::Seesaw
                    } else {
                        ModelChoice::SurfaceWave
                    },
                ),
                x0_mm: float("Fulcrum X0", g.x0_m * 1e3, -1.0, 3.0, " mm", 3),
                r: float_skewed("Ratio r", g.r, 0.1, 4.0, -1.0, "", 2),
                k: float_skewed("Stiffness K", g.k_n_per_m, 10.0, 500.0, -1.5, " N/m", 1),
                ps: float_skewed("Subglottal pressure Ps", g.ps_pa, 50.0, 3000.0, -1.0, " Pa", 0),
                mass_g: float_skewed("Mass M", g.m_kg * 1e3, 0.05, 1.0, -1.0, " g", 3),
                damping: float_skewed("Damping B", g.b_n_s_per_m, 0.0, 0.05, -1.0, " N·s/m", 4),
                x01_mm: float_skewed("Rest opening X01", g.x01_m * 1e3, 0.001, 0.5, -2.5, " mm", 3),
                x02_mm: float_skewed("Rest opening X02", g.x02_m * 1e3, 0.001, 0.5, -2.5, " mm", 3),
                tau_ms: float("Mucosal delay τ", g.tau_s * 1e3, 0.0, 5.0, " ms", 2),
                drive: EnumParam::new(
                    "Drive",
                    if d.drive == Drive::Paper {
                        DriveChoice::Paper
                    } else {
                        DriveChoice::Regulated
                    },
                ),
                contact: EnumParam::new(
                    "Contact",
                    if d.contact == Contact::Paper {
                        ContactChoice::Paper
                    } else {
                        ContactChoice::Sealed
                    },
                ),
            },
            tract: TractGroup {
                tract: EnumParam::new(
                    "Tract",
                    match d.tract {
                        TractKind::Tube => TractChoice::Tube,
                        TractKind::Formant => TractChoice::Formant,
                        TractKind::None => TractChoice::None,
                    },
                ),
                length_cm: float("Tract length", d.tract_length_cm, 8.0, 25.0, " cm", 1),
                vowel_a: EnumParam::new("Vowel A", VowelChoice::of(d.vowel_a)),
                vowel_b: EnumParam::new("Vowel B", VowelChoice::of(d.vowel_b)),
                morph: percent("Vowel morph", d.morph),
            },
            expression: ExpressionGroup {
                breathiness: percent("Breathiness", d.breathiness),
                vibrato_rate_hz: float("Vibrato rate", d.vibrato_rate_hz, 0.0, 12.0, " Hz", 2)
                    .with_smoother(smooth.clone()),
                vibrato_depth_cents: float_skewed(
                    "Vibrato depth",
                    d.vibrato_depth_cents,
                    0.0,
                    200.0,
                    -1.0,
                    " cents",
                    1,
                )
                .with_smoother(smooth),
                vibrato_delay_s: float("Vibrato delay", d.vibrato_delay_s, 0.0, 3.0, " s", 2),
                jitter: FloatParam::new(
                    "Jitter",
                    d.jitter as f32,
                    FloatRange::Linear { min: 0.0, max: 0.05 },
                )
                .with_unit("%")
                .with_value_to_string(formatters::v2s_f32_percentage(2))
                .with_string_to_value(formatters::s2v_f32_percentage()),
                shimmer_db: float("Shimmer", d.shimmer_db, 0.0, 3.0, " dB", 2),
            },
            voices: VoicesGroup {
                attack_ms: float_skewed("Attack", d.attack_s * 1e3, 1.0, 5000.0, -2.0, " ms", 1),
                release_ms: float_skewed(
                    "Release",
                    d.release_s * 1e3,
                    1.0,
                    10000.0,
                    -2.0,
                    " ms",
                    1,
                ),
                velocity_sensitivity: percent("Velocity sensitivity", d.velocity_sensitivity),
                voices: IntParam::new(
                    "Voices",
                    d.voices as i32,
                    IntRange::Linear { min: 1, max: MAX_VOICES as i32 },
                ),
                mode: EnumParam::new(
                    "Voice mode",
                    match d.mode {
                        VoiceMode::Poly => ModeChoice::Poly,
                        VoiceMode::Mono => ModeChoice::Mono,
                        VoiceMode::Legato => ModeChoice::Legato,
                    },
                ),
                glide_ms: float_skewed("Glide", d.glide_s * 1e3, 0.0, 2000.0, -1.5, " ms", 1),
                bend_range: IntParam::new(
                    "Pitch-bend range",
                    d.bend_range_semitones.round() as i32,
                    IntRange::Linear { min: 0, max: 24 },
                )
                .with_unit(" st"),
                drone: BoolParam::new("Drone (K sets pitch)", d.drone),
            },
            output: OutputGroup {
                quality: EnumParam::new("Quality", QualityChoice::of(d.quality)),
                gain_db: float("Output gain", d.gain_db, -60.0, 24.0, " dB", 1),
            },
        }
    }

    /// The selected preset.
    pub fn preset(&self) -> PresetChoice {
        self.preset.preset.value()
    }

    /// The patch: `base` (the selected preset) with every parameter that is away from its
    /// default put over it. Vibrato rate and depth are read from their smoothers, advanced
    /// by `steps` samples (0 reads the current value). Never allocates.
    pub fn patch(&self, base: &Patch, steps: u32) -> Patch {
        let e = &self.expression;
        // The smoothers advance whether or not the value overrides the preset.
        let rate = e.vibrato_rate_hz.smoothed.next_step(steps);
        let depth = e.vibrato_depth_cents.smoothed.next_step(steps);
        self.patch_with_vibrato(base, rate, depth)
    }

    /// The patch the parameters aim at (vibrato at its target, not its smoothed value),
    /// over the selected preset: for display. Reads the preset's file, so it allocates;
    /// never call it on the audio thread.
    pub fn target_patch(&self) -> Patch {
        let base = self.preset().patch();
        let e = &self.expression;
        self.patch_with_vibrato(&base, e.vibrato_rate_hz.value(), e.vibrato_depth_cents.value())
    }

    /// [`patch`](Self::patch) with the vibrato's rate (Hz) and depth (cents) given.
    fn patch_with_vibrato(&self, base: &Patch, rate: f32, depth: f32) -> Patch {
        let mut p = *base;
        /// `$param` moved from its default sets `$field` to `$value` (of `v`, its value).
        macro_rules! over {
            ($param:expr, |$v:ident| $field:expr => $value:expr) => {
                if $param.value() != $param.default_plain_value() {
                    let $v = $param.value();
                    $field = $value;
                }
            };
        }
        let g = &self.glottis;
        over!(g.model, |v| p.model => match v {
            ModelChoice::Seesaw => Model::Seesaw,
            ModelChoice::SurfaceWave => Model::SurfaceWave,
        });
        over!(g.x0_mm, |v| p.glottis.x0_m => f64::from(v) * 1e-3);
        over!(g.r, |v| p.glottis.r => f64::from(v));
        over!(g.k, |v| p.glottis.k_n_per_m => f64::from(v));
        over!(g.ps, |v| p.glottis.ps_pa => f64::from(v));
        over!(g.mass_g, |v| p.glottis.m_kg => f64::from(v) * 1e-3);
        over!(g.damping, |v| p.glottis.b_n_s_per_m => f64::from(v));
        over!(g.x01_mm, |v| p.glottis.x01_m => f64::from(v) * 1e-3);
        over!(g.x02_mm, |v| p.glottis.x02_m => f64::from(v) * 1e-3);
        over!(g.tau_ms, |v| p.glottis.tau_s => f64::from(v) * 1e-3);
        over!(g.drive, |v| p.drive => match v {
            DriveChoice::Regulated => Drive::Regulated,
            DriveChoice::Paper => Drive::Paper,
        });
        over!(g.contact, |v| p.contact => match v {
            ContactChoice::Sealed => Contact::Sealed,
            ContactChoice::Paper => Contact::Paper,
        });
        let t = &self.tract;
        over!(t.tract, |v| p.tract => match v {
            TractChoice::Tube => TractKind::Tube,
            TractChoice::Formant => TractKind::Formant,
            TractChoice::None => TractKind::None,
        });
        over!(t.length_cm, |v| p.tract_length_cm => f64::from(v));
        over!(t.vowel_a, |v| p.vowel_a => v.vowel());
        over!(t.vowel_b, |v| p.vowel_b => v.vowel());
        over!(t.morph, |v| p.morph => f64::from(v));
        let e = &self.expression;
        over!(e.breathiness, |v| p.breathiness => f64::from(v));
        over!(e.vibrato_rate_hz, |_v| p.vibrato_rate_hz => f64::from(rate));
        over!(e.vibrato_depth_cents, |_v| p.vibrato_depth_cents => f64::from(depth));
        over!(e.vibrato_delay_s, |v| p.vibrato_delay_s => f64::from(v));
        over!(e.jitter, |v| p.jitter => f64::from(v));
        over!(e.shimmer_db, |v| p.shimmer_db => f64::from(v));
        let vo = &self.voices;
        over!(vo.attack_ms, |v| p.attack_s => f64::from(v) * 1e-3);
        over!(vo.release_ms, |v| p.release_s => f64::from(v) * 1e-3);
        over!(vo.velocity_sensitivity, |v| p.velocity_sensitivity => f64::from(v));
        over!(vo.voices, |v| p.voices => v.clamp(1, MAX_VOICES as i32) as usize);
        over!(vo.mode, |v| p.mode => match v {
            ModeChoice::Poly => VoiceMode::Poly,
            ModeChoice::Mono => VoiceMode::Mono,
            ModeChoice::Legato => VoiceMode::Legato,
        });
        over!(vo.glide_ms, |v| p.glide_s => f64::from(v) * 1e-3);
        over!(vo.bend_range, |v| p.bend_range_semitones => f64::from(v));
        over!(vo.drone, |v| p.drone => v);
        let o = &self.output;
        over!(o.quality, |v| p.quality => v.quality());
        over!(o.gain_db, |v| p.gain_db => f64::from(v));
        clamp_to_core(&mut p);
        p
    }

    /// Every parameter's ID with its default, as nice-plug stores it in a state.
    pub fn defaults(&self) -> Vec<(&'static str, ParamValue)> {
        use ParamValue::{Bool, F32, I32, String as Id};
        let id = |s: Option<&'static str>| Id(s.unwrap_or_default().to_string());
        let (g, t, e, v, o) =
            (&self.glottis, &self.tract, &self.expression, &self.voices, &self.output);
        macro_rules! enm {
            ($p:expr) => {
                id(enum_default_id(&$p))
            };
        }
        vec![
            ("preset", enm!(self.preset.preset)),
            ("model", enm!(g.model)),
            ("x0", F32(g.x0_mm.default_plain_value())),
            ("r", F32(g.r.default_plain_value())),
            ("k", F32(g.k.default_plain_value())),
            ("ps", F32(g.ps.default_plain_value())),
            ("mass", F32(g.mass_g.default_plain_value())),
            ("damping", F32(g.damping.default_plain_value())),
            ("x01", F32(g.x01_mm.default_plain_value())),
            ("x02", F32(g.x02_mm.default_plain_value())),
            ("tau", F32(g.tau_ms.default_plain_value())),
            ("drive", enm!(g.drive)),
            ("contact", enm!(g.contact)),
            ("tract", enm!(t.tract)),
            ("tract_length", F32(t.length_cm.default_plain_value())),
            ("vowel_a", enm!(t.vowel_a)),
            ("vowel_b", enm!(t.vowel_b)),
            ("morph", F32(t.morph.default_plain_value())),
            ("breath", F32(e.breathiness.default_plain_value())),
            ("vib_rate", F32(e.vibrato_rate_hz.default_plain_value())),
            ("vib_depth", F32(e.vibrato_depth_cents.default_plain_value())),
            ("vib_delay", F32(e.vibrato_delay_s.default_plain_value())),
            ("jitter", F32(e.jitter.default_plain_value())),
            ("shimmer", F32(e.shimmer_db.default_plain_value())),
            ("attack", F32(v.attack_ms.default_plain_value())),
            ("release", F32(v.release_ms.default_plain_value())),
            ("vel_sens", F32(v.velocity_sensitivity.default_plain_value())),
            ("voices", I32(v.voices.default_plain_value())),
            ("mode", enm!(v.mode)),
            ("glide", F32(v.glide_ms.default_plain_value())),
            ("bend_range", I32(v.bend_range.default_plain_value())),
            ("drone", Bool(v.drone.default_plain_value())),
            ("quality", enm!(o.quality)),
            ("gain", F32(o.gain_db.default_plain_value())),
        ]
    }
}

/// Clamps every number to the range the core accepts: an `f32` range end, widened to
/// `f64`, can lie just outside it (0.05 becomes 0.05000000074505806), and the engine
/// would then keep the previous value.
fn clamp_to_core(p: &mut Patch) {
    for id in ParamId::ALL {
        let spec = id.spec();
        let _ = p.glottis.set(id, p.glottis.get(id).clamp(spec.min, spec.max));
    }
    let fields: [(&str, &mut f64); 14] = [
        ("tract_length_cm", &mut p.tract_length_cm),
        ("morph", &mut p.morph),
        ("breathiness", &mut p.breathiness),
        ("vibrato_rate_hz", &mut p.vibrato_rate_hz),
        ("vibrato_depth_cents", &mut p.vibrato_depth_cents),
        ("vibrato_delay_s", &mut p.vibrato_delay_s),
        ("jitter", &mut p.jitter),
        ("shimmer_db", &mut p.shimmer_db),
        ("attack_s", &mut p.attack_s),
        ("release_s", &mut p.release_s),
        ("velocity_sensitivity", &mut p.velocity_sensitivity),
        ("bend_range_semitones", &mut p.bend_range_semitones),
        ("glide_s", &mut p.glide_s),
        ("gain_db", &mut p.gain_db),
    ];
    for (key, value) in fields {
        if let Some((lo, hi)) = preset::range(key) {
            *value = value.clamp(lo, hi);
        }
    }
}

/// The stable ID of an enum parameter's default variant.
fn enum_default_id<T: Enum + PartialEq>(p: &EnumParam<T>) -> Option<&'static str> {
    T::ids()?.get(p.default_plain_value().to_index()).copied()
}

/// Shared parameters.
pub type SharedParams = Arc<FulcrumParams>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_name_every_parameter() {
        let p = FulcrumParams::default();
        let mut ids: Vec<String> = p.param_map().into_iter().map(|(id, _, _)| id).collect();
        let mut listed: Vec<String> = p.defaults().into_iter().map(|(id, _)| id.into()).collect();
        ids.sort();
        listed.sort();
        assert_eq!(ids, listed);
    }

    #[test]
    fn parameters_at_their_defaults_give_the_preset() {
        let p = FulcrumParams::default();
        for base in preset::factory() {
            assert_eq!(p.patch(&base.preset.patch, 0), base.preset.patch, "{}", base.id);
        }
        assert_eq!(p.patch(&Patch::default(), 0), Patch::default());
    }
}
