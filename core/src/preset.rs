//! Presets: a [`Patch`] as plain text, and the factory presets in `assets/presets/`.
//!
//! # The format
//!
//! One `key = value` a line, in SI units where the key does not name its unit; `#` starts
//! a comment; blank lines are ignored. The first setting must be `format = 1`. `name`
//! is free text. Numbers are written with the shortest decimal that reads back as the
//! same `f64`, so [`to_text`] followed by [`parse`] gives back the exact patch.
//!
//! ```text
//! # Fulcrum preset
//! format = 1
//! name = Tenor
//! model = seesaw
//! glottis.k = 80
//! vowel_a = aa
//! ```
//!
//! # Old, damaged and future text
//!
//! Reading never fails in a way that loses a patch: [`parse`] returns an error only when
//! the text is not a Fulcrum preset at all (empty, no `format` line, a future format),
//! and otherwise a patch with a warning for every line it could not use (an unknown key,
//! a value out of range or unreadable, a missing key); each such setting keeps its
//! default. [`load`] goes one step further and turns an error into the default patch
//! with a warning, which is what a plugin loading a saved state wants.

use core::fmt::{self, Write as _};

use crate::glottis::{Contact, Model, ParamId};
use crate::tract::{TRACT_LENGTH_RANGE_CM, TractKind};
use crate::voice::{Drive, MAX_VOICES, Patch, Quality, VoiceMode};
use crate::vowel::Vowel;

/// The format version [`to_text`] writes and [`parse`] reads.
pub const FORMAT_VERSION: u32 = 1;

/// Longest preset text accepted, bytes (a full preset is under 2 kB).
pub const MAX_TEXT_BYTES: usize = 64 * 1024;

/// A named patch.
#[derive(Clone, Debug, PartialEq)]
pub struct Preset {
    /// Display name (free text, one line).
    pub name: String,
    /// The settings.
    pub patch: Patch,
}

/// The result of reading a preset: the preset and what could not be used in the text.
#[derive(Clone, Debug, PartialEq)]
pub struct Loaded {
    /// The preset, with defaults for everything that was missing or unusable.
    pub preset: Preset,
    /// One line per problem, for a log.
    pub warnings: Vec<String>,
}

/// Text that is not a Fulcrum preset.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PresetError {
    /// No settings at all.
    Empty,
    /// Too long to be a preset.
    TooLong(usize),
    /// The first setting is not `format = N`.
    NoFormat,
    /// A format this version cannot read.
    FutureFormat(String),
}

impl fmt::Display for PresetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Empty => f.write_str("the preset is empty"),
            Self::TooLong(n) => {
                write!(f, "the preset is {n} bytes long, more than the {MAX_TEXT_BYTES} accepted")
            }
            Self::NoFormat => f.write_str("the preset does not start with `format = 1`"),
            Self::FutureFormat(v) => write!(
                f,
                "the preset has format {v}; this version of Fulcrum reads format {FORMAT_VERSION}"
            ),
        }
    }
}

impl std::error::Error for PresetError {}

/// Every key a complete preset has, in the order [`to_text`] writes them (`format` and
/// `name` excluded). Kept in step with `write_value` and `apply` by the round-trip test.
pub const KEYS: [&str; 38] = [
    "model",
    "drive",
    "contact",
    "oversampling",
    "blamp",
    "glottis.m",
    "glottis.b",
    "glottis.k",
    "glottis.l",
    "glottis.rho",
    "glottis.ps",
    "glottis.x01",
    "glottis.x02",
    "glottis.x0",
    "glottis.r",
    "glottis.kt",
    "glottis.sm",
    "glottis.tau",
    "tract",
    "tract_length_cm",
    "vowel_a",
    "vowel_b",
    "morph",
    "breathiness",
    "vibrato_rate_hz",
    "vibrato_depth_cents",
    "vibrato_delay_s",
    "jitter",
    "shimmer_db",
    "attack_s",
    "release_s",
    "velocity_sensitivity",
    "bend_range_semitones",
    "glide_s",
    "voices",
    "mode",
    "drone",
    "gain_db",
];

/// Range of each plain number of a [`Patch`] outside the glottis, as the engine accepts
/// them: `(key, min, max)`.
pub const RANGES: [(&str, f64, f64); 15] = [
    ("tract_length_cm", TRACT_LENGTH_RANGE_CM.0, TRACT_LENGTH_RANGE_CM.1),
    ("morph", 0.0, 1.0),
    ("breathiness", 0.0, 1.0),
    ("vibrato_rate_hz", 0.0, 20.0),
    ("vibrato_depth_cents", 0.0, 200.0),
    ("vibrato_delay_s", 0.0, 10.0),
    ("jitter", 0.0, 0.05),
    ("shimmer_db", 0.0, 3.0),
    ("attack_s", 0.001, 10.0),
    ("release_s", 0.001, 10.0),
    ("velocity_sensitivity", 0.0, 1.0),
    ("bend_range_semitones", 0.0, 24.0),
    ("glide_s", 0.0, 5.0),
    ("gain_db", -60.0, 24.0),
    ("voices", 1.0, MAX_VOICES as f64),
];

/// The range of a plain number key of [`RANGES`].
pub fn range(key: &str) -> Option<(f64, f64)> {
    RANGES.iter().find(|r| r.0 == key).map(|r| (r.1, r.2))
}

const fn drive_name(d: Drive) -> &'static str {
    match d {
        Drive::Paper => "paper",
        Drive::Regulated => "regulated",
    }
}

const fn contact_name(c: Contact) -> &'static str {
    match c {
        Contact::Paper => "paper",
        Contact::Sealed => "sealed",
    }
}

/// Short name of a voice mode (`poly`, `mono`, `legato`).
pub const fn mode_name(m: VoiceMode) -> &'static str {
    match m {
        VoiceMode::Poly => "poly",
        VoiceMode::Mono => "mono",
        VoiceMode::Legato => "legato",
    }
}

/// Writes the value of one key of [`KEYS`].
fn write_value(out: &mut String, key: &str, p: &Patch) {
    let g = &p.glottis;
    if let Some(name) = key.strip_prefix("glottis.") {
        if let Some(id) = ParamId::from_name(name) {
            let _ = write!(out, "{}", g.get(id));
        }
        return;
    }
    let _ = match key {
        "model" => write!(out, "{}", p.model.name()),
        "drive" => write!(out, "{}", drive_name(p.drive)),
        "contact" => write!(out, "{}", contact_name(p.contact)),
        "oversampling" => write!(out, "{}", p.quality.oversampling),
        "blamp" => write!(out, "{}", p.quality.blamp),
        "tract" => write!(out, "{}", p.tract.name()),
        "tract_length_cm" => write!(out, "{}", p.tract_length_cm),
        "vowel_a" => write!(out, "{}", p.vowel_a.name()),
        "vowel_b" => write!(out, "{}", p.vowel_b.name()),
        "morph" => write!(out, "{}", p.morph),
        "breathiness" => write!(out, "{}", p.breathiness),
        "vibrato_rate_hz" => write!(out, "{}", p.vibrato_rate_hz),
        "vibrato_depth_cents" => write!(out, "{}", p.vibrato_depth_cents),
        "vibrato_delay_s" => write!(out, "{}", p.vibrato_delay_s),
        "jitter" => write!(out, "{}", p.jitter),
        "shimmer_db" => write!(out, "{}", p.shimmer_db),
        "attack_s" => write!(out, "{}", p.attack_s),
        "release_s" => write!(out, "{}", p.release_s),
        "velocity_sensitivity" => write!(out, "{}", p.velocity_sensitivity),
        "bend_range_semitones" => write!(out, "{}", p.bend_range_semitones),
        "glide_s" => write!(out, "{}", p.glide_s),
        "voices" => write!(out, "{}", p.voices),
        "mode" => write!(out, "{}", mode_name(p.mode)),
        "drone" => write!(out, "{}", p.drone),
        "gain_db" => write!(out, "{}", p.gain_db),
        _ => Ok(()),
    };
}

/// The patch as preset text, with a `format` and a `name` line. [`parse`] reads it back
/// exactly.
pub fn to_text(name: &str, patch: &Patch) -> String {
    let mut out = String::with_capacity(1024);
    out.push_str("# Fulcrum preset: `key = value`, SI units unless the key names one.\n");
    let _ = writeln!(out, "format = {FORMAT_VERSION}");
    // A name is one line of text.
    let name: String = name.chars().map(|c| if c.is_control() { ' ' } else { c }).collect();
    let _ = writeln!(out, "name = {}", name.trim());
    for key in KEYS {
        let _ = write!(out, "{key} = ");
        write_value(&mut out, key, patch);
        out.push('\n');
    }
    out
}

fn number(value: &str) -> Result<f64, String> {
    let v: f64 = value.parse().map_err(|_| format!("`{value}` is not a number"))?;
    if v.is_finite() { Ok(v) } else { Err(format!("`{value}` is not a finite number")) }
}

fn boolean(value: &str) -> Result<bool, String> {
    match value {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(format!("`{value}` is neither `true` nor `false`")),
    }
}

fn named<T: Copy>(value: &str, all: &[T], name: impl Fn(T) -> &'static str) -> Result<T, String> {
    all.iter().copied().find(|&t| name(t) == value).ok_or_else(|| {
        let names: Vec<&str> = all.iter().map(|&t| name(t)).collect();
        format!("`{value}` is not one of {}", names.join(", "))
    })
}

/// Sets one key of the patch from its text; on error the patch is unchanged.
fn apply(p: &mut Patch, key: &str, value: &str) -> Result<(), String> {
    if let Some(name) = key.strip_prefix("glottis.") {
        let id = ParamId::from_name(name).ok_or_else(|| "unknown key".to_string())?;
        return p.glottis.set(id, number(value)?).map_err(|e| e.to_string());
    }
    let ranged = |v: f64| -> Result<f64, String> {
        let (lo, hi) = range(key).unwrap_or((f64::NEG_INFINITY, f64::INFINITY));
        if (lo..=hi).contains(&v) { Ok(v) } else { Err(format!("{v} is outside [{lo}, {hi}]")) }
    };
    let num = |value: &str| number(value).and_then(ranged);
    match key {
        "model" => p.model = named(value, &Model::ALL, Model::name)?,
        "drive" => p.drive = named(value, &[Drive::Paper, Drive::Regulated], drive_name)?,
        "contact" => p.contact = named(value, &[Contact::Paper, Contact::Sealed], contact_name)?,
        "oversampling" => {
            let n: usize = value.parse().map_err(|_| format!("`{value}` is not 1, 2, 4 or 8"))?;
            if !matches!(n, 1 | 2 | 4 | 8) {
                return Err(format!("{n} is not 1, 2, 4 or 8"));
            }
            p.quality = Quality { oversampling: n, ..p.quality };
        }
        "blamp" => p.quality.blamp = boolean(value)?,
        "tract" => p.tract = named(value, &TractKind::ALL, TractKind::name)?,
        "tract_length_cm" => p.tract_length_cm = num(value)?,
        "vowel_a" => p.vowel_a = named(value, &Vowel::ALL, Vowel::name)?,
        "vowel_b" => p.vowel_b = named(value, &Vowel::ALL, Vowel::name)?,
        "morph" => p.morph = num(value)?,
        "breathiness" => p.breathiness = num(value)?,
        "vibrato_rate_hz" => p.vibrato_rate_hz = num(value)?,
        "vibrato_depth_cents" => p.vibrato_depth_cents = num(value)?,
        "vibrato_delay_s" => p.vibrato_delay_s = num(value)?,
        "jitter" => p.jitter = num(value)?,
        "shimmer_db" => p.shimmer_db = num(value)?,
        "attack_s" => p.attack_s = num(value)?,
        "release_s" => p.release_s = num(value)?,
        "velocity_sensitivity" => p.velocity_sensitivity = num(value)?,
        "bend_range_semitones" => p.bend_range_semitones = num(value)?,
        "glide_s" => p.glide_s = num(value)?,
        "voices" => {
            let n: usize = value.parse().map_err(|_| format!("`{value}` is not a whole number"))?;
            if !(1..=MAX_VOICES).contains(&n) {
                return Err(format!("{n} is outside [1, {MAX_VOICES}]"));
            }
            p.voices = n;
        }
        "mode" => {
            p.mode =
                named(value, &[VoiceMode::Poly, VoiceMode::Mono, VoiceMode::Legato], mode_name)?;
        }
        "drone" => p.drone = boolean(value)?,
        "gain_db" => p.gain_db = num(value)?,
        _ => return Err("unknown key".to_string()),
    }
    Ok(())
}

/// Reads preset text. Settings missing or unusable keep their default ([`Patch::default`])
/// and are reported in [`Loaded::warnings`]; see the module docs for what is an error.
pub fn parse(text: &str) -> Result<Loaded, PresetError> {
    if text.len() > MAX_TEXT_BYTES {
        return Err(PresetError::TooLong(text.len()));
    }
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.split('#').next().unwrap_or("").trim()))
        .filter(|(_, l)| !l.is_empty());
    let (_, first) = lines.next().ok_or(PresetError::Empty)?;
    let version = match first.split_once('=') {
        Some((k, v)) if k.trim() == "format" => v.trim(),
        _ => return Err(PresetError::NoFormat),
    };
    if version != FORMAT_VERSION.to_string() {
        return Err(PresetError::FutureFormat(version.chars().take(32).collect()));
    }

    let mut patch = Patch::default();
    let mut name = None;
    let mut warnings = Vec::new();
    let mut seen = [false; KEYS.len()];
    for (line_no, line) in lines {
        let Some((key, value)) = line.split_once('=') else {
            warnings.push(format!("line {line_no}: `{}` is not `key = value`", clip(line)));
            continue;
        };
        let (key, value) = (key.trim(), value.trim());
        if key == "name" {
            name = Some(value.to_string());
            continue;
        }
        match apply(&mut patch, key, value) {
            Ok(()) => {
                if let Some(i) = KEYS.iter().position(|k| *k == key) {
                    if seen[i] {
                        warnings.push(format!("line {line_no}: `{key}` is set again"));
                    }
                    seen[i] = true;
                }
            }
            Err(why) => warnings.push(format!(
                "line {line_no}: `{}`: {why}; {}",
                clip(key),
                if why == "unknown key" { "ignored" } else { "the default is kept" }
            )),
        }
    }
    let missing: Vec<&str> = KEYS.iter().zip(seen).filter(|(_, s)| !s).map(|(k, _)| *k).collect();
    if !missing.is_empty() {
        warnings.push(format!("missing {}: defaults used", missing.join(", ")));
    }
    let name = name.unwrap_or_else(|| {
        warnings.push("no name: `Untitled` used".to_string());
        "Untitled".to_string()
    });
    Ok(Loaded { preset: Preset { name, patch }, warnings })
}

/// Like [`parse`], but never fails: text that is no preset gives the default patch,
/// named `Default`, with the error as a warning.
pub fn load(text: &str) -> Loaded {
    parse(text).unwrap_or_else(|e| Loaded {
        preset: Preset { name: "Default".to_string(), patch: Patch::default() },
        warnings: vec![format!("{e}: the default patch is used")],
    })
}

fn clip(s: &str) -> String {
    let mut c: String = s.chars().take(40).collect();
    if c.len() < s.len() {
        c.push('…');
    }
    c
}

/// A factory preset as shipped in `assets/presets/`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FactorySource {
    /// Short name, the file stem (as in `--preset fig3`).
    pub id: &'static str,
    /// The preset text.
    pub text: &'static str,
}

/// The factory presets' sources, in the order a preset menu lists them.
pub const FACTORY: [FactorySource; 6] = [
    FactorySource { id: "fig3", text: include_str!("../../assets/presets/fig3.fulcrum") },
    FactorySource { id: "table2", text: include_str!("../../assets/presets/table2.fulcrum") },
    FactorySource { id: "bass", text: include_str!("../../assets/presets/bass.fulcrum") },
    FactorySource { id: "tenor", text: include_str!("../../assets/presets/tenor.fulcrum") },
    FactorySource { id: "whisper", text: include_str!("../../assets/presets/whisper.fulcrum") },
    FactorySource { id: "choir", text: include_str!("../../assets/presets/choir.fulcrum") },
];

/// A parsed factory preset.
#[derive(Clone, Debug, PartialEq)]
pub struct FactoryPreset {
    /// Short name (the file stem).
    pub id: &'static str,
    /// Display name and patch.
    pub preset: Preset,
}

/// Every factory preset, parsed, in menu order.
pub fn factory() -> Vec<FactoryPreset> {
    FACTORY.iter().map(|s| FactoryPreset { id: s.id, preset: load(s.text).preset }).collect()
}

/// The factory preset with this short name or display name (either case).
pub fn find(name: &str) -> Option<FactoryPreset> {
    factory()
        .into_iter()
        .find(|f| f.id.eq_ignore_ascii_case(name) || f.preset.name.eq_ignore_ascii_case(name))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::glottis::GlottisParams;

    /// A patch with every field away from its default.
    fn unusual() -> Patch {
        let mut glottis = GlottisParams::table2_seesaw();
        glottis.m_kg = 0.000_123_456_789;
        glottis.ps_pa = 1234.5678;
        glottis.x0_m = -1.0 / 3.0 * 1e-3;
        Patch {
            glottis,
            model: Model::SurfaceWave,
            drive: Drive::Paper,
            quality: Quality { oversampling: 8, blamp: false },
            contact: Contact::Paper,
            tract: TractKind::Formant,
            tract_length_cm: 14.2,
            vowel_a: Vowel::Er,
            vowel_b: Vowel::Uh,
            morph: 0.1 + 0.2,
            breathiness: 0.7,
            vibrato_rate_hz: 6.1,
            vibrato_depth_cents: 12.5,
            vibrato_delay_s: 0.0,
            jitter: 0.0125,
            shimmer_db: 1.5,
            attack_s: 0.001,
            release_s: 9.99,
            velocity_sensitivity: 0.0,
            bend_range_semitones: 12.0,
            glide_s: 0.25,
            voices: 64,
            mode: VoiceMode::Legato,
            drone: true,
            gain_db: -6.02,
            // Not in presets yet: read when the engine is built.
            voice: crate::VoiceType::MAN,
            shapes: crate::tract::ShapeSet::Mri,
        }
    }

    #[test]
    fn round_trip_is_exact() {
        for (name, patch) in [("Default", Patch::default()), ("Odd # name", unusual())] {
            let text = to_text(name, &patch);
            let loaded = parse(&text).unwrap();
            assert_eq!(loaded.warnings, Vec::<String>::new(), "{text}");
            assert_eq!(loaded.preset.patch, patch);
            // `#` starts a comment, so a name keeps what precedes it.
            assert_eq!(loaded.preset.name, name.split('#').next().unwrap().trim());
            assert_eq!(
                to_text(&loaded.preset.name, &loaded.preset.patch),
                to_text(name.split('#').next().unwrap().trim(), &patch)
            );
        }
    }

    #[test]
    fn every_factory_preset_parses_without_warnings() {
        for source in FACTORY {
            let loaded = parse(source.text).unwrap_or_else(|e| panic!("{}: {e}", source.id));
            assert_eq!(loaded.warnings, Vec::<String>::new(), "{}", source.id);
            assert!(!loaded.preset.name.is_empty());
        }
        let all = factory();
        assert_eq!(all.len(), FACTORY.len());
        // Names are distinct, and each preset is its own sound.
        for (i, a) in all.iter().enumerate() {
            for b in &all[i + 1..] {
                assert_ne!(a.preset.name, b.preset.name);
                assert_ne!(a.preset.patch, b.preset.patch, "{} = {}", a.id, b.id);
            }
        }
        assert_eq!(find("FIG3").unwrap().id, "fig3");
        assert_eq!(find(&all[3].preset.name).unwrap().id, all[3].id);
        assert!(find("nope").is_none());
    }

    #[test]
    fn factory_presets_hold_the_papers_cases() {
        let fig3 = find("fig3").unwrap().preset.patch;
        assert_eq!(fig3.glottis, GlottisParams::fig3());
        assert_eq!(fig3.model, Model::Seesaw);
        let table2 = find("table2").unwrap().preset.patch;
        assert_eq!(table2.glottis, GlottisParams::table2_seesaw());
    }

    #[test]
    fn empty_and_foreign_text_load_as_defaults_with_a_warning() {
        for text in ["", "   \n# only a comment\n", "\u{0}\u{1}garbage", "{\"params\": {}}"] {
            let loaded = load(text);
            assert_eq!(loaded.preset.patch, Patch::default(), "{text:?}");
            assert_eq!(loaded.warnings.len(), 1, "{text:?}");
            assert!(parse(text).is_err());
        }
        assert_eq!(parse("").unwrap_err(), PresetError::Empty);
        assert_eq!(parse("name = x\n").unwrap_err(), PresetError::NoFormat);
        let huge = "#".repeat(MAX_TEXT_BYTES + 1);
        assert!(matches!(parse(&huge), Err(PresetError::TooLong(_))));
    }

    #[test]
    fn a_future_format_loads_as_defaults_with_a_warning() {
        let text = to_text("x", &unusual()).replace("format = 1", "format = 2");
        assert_eq!(parse(&text).unwrap_err(), PresetError::FutureFormat("2".into()));
        let loaded = load(&text);
        assert_eq!(loaded.preset.patch, Patch::default());
        assert!(loaded.warnings[0].contains("format 2"), "{:?}", loaded.warnings);
    }

    #[test]
    fn truncated_text_keeps_what_it_has_and_warns_about_the_rest() {
        let text = to_text("Cut", &unusual());
        let cut = &text[..text.find("tract =").unwrap() + 3];
        let loaded = load(cut);
        let p = loaded.preset.patch;
        assert_eq!(p.glottis, unusual().glottis);
        assert_eq!(p.model, Model::SurfaceWave);
        assert_eq!(p.tract, Patch::default().tract);
        assert_eq!(p.gain_db, Patch::default().gain_db);
        // The cut line, and the missing keys.
        assert_eq!(loaded.warnings.len(), 2, "{:?}", loaded.warnings);
        assert!(loaded.warnings[1].starts_with("missing tract,"), "{:?}", loaded.warnings);
    }

    #[test]
    fn bad_values_and_unknown_keys_keep_the_defaults_with_warnings() {
        let text = to_text("Bad", &unusual())
            .replace("glottis.k = 86.8", "glottis.k = -5")
            .replace("morph = 0.30000000000000004", "morph = NaN")
            .replace("voices = 64", "voices = 65")
            .replace("mode = legato", "mode = chord")
            .replace("oversampling = 8", "oversampling = 3")
            .replace("drone = true", "drone = yes")
            + "future_knob = 3\nno equals sign\n";
        let loaded = parse(&text).unwrap();
        let d = Patch::default();
        let p = loaded.preset.patch;
        assert_eq!(p.glottis.k_n_per_m, d.glottis.k_n_per_m);
        assert_eq!(p.morph, d.morph);
        assert_eq!(p.voices, d.voices);
        assert_eq!(p.mode, d.mode);
        assert_eq!(p.quality.oversampling, d.quality.oversampling);
        assert_eq!(p.drone, d.drone);
        // The rest is read.
        assert_eq!(p.glottis.ps_pa, 1234.5678);
        assert_eq!(p.vowel_a, Vowel::Er);
        // Six bad values, an unknown key, a line that is no setting, and the keys missing
        // because their value was bad.
        assert_eq!(loaded.warnings.len(), 9, "{:#?}", loaded.warnings);
        assert!(loaded.warnings.iter().any(|w| w.contains("`future_knob`: unknown key; ignored")));
        assert!(loaded.warnings.iter().all(|w| !w.contains('\n')));
    }
}
