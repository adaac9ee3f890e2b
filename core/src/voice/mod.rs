//! One playable voice: a glottal source ([`VoiceSource`]) feeding its own vocal tract,
//! with the note's envelope and expression. The [`Engine`](crate::engine::Engine) plays
//! many of them.

mod envelope;
mod modulation;
mod patch;
pub mod source;

pub use envelope::{Envelope, Stage};
use modulation::{Modulation, ModulationInputs};
pub use patch::{MAX_VOICES, Patch, VoiceMode};
pub use source::{
    Coupling, Drive, MAX_OVERSAMPLING, Quality, SourceControl, SourceSettings, Steps, VoiceSource,
    phonation_threshold_pa,
};

use crate::dsp::{DelayLine, Noise, OnePole};
use crate::glottis::{ConfigError, Contact, GlottisParams, Model, ParamId};
use crate::tract::{Tract, TractError, TractKind};
use crate::vowel::Vowel;
use core::f64::consts::TAU;
use core::fmt;

/// Sound pressure at the listener (1 m) that the engine writes as full scale (1.0), Pa:
/// 2 Pa is 100 dB SPL, so a sung vowel at a metre (75–90 dB SPL) sits 10–25 dB below full
/// scale and a chord has headroom.
pub const OUTPUT_FULL_SCALE_PA: f64 = 2.0;

/// `x^1.5`, the glottal length's fall with pitch, `L ∝ f0^−1.5` (see [`Voice::tick`]),
/// as `x·√x`: a square root instead of `powf`, on every sample of a gliding K or M.
#[inline]
fn level_power(x: f64) -> f64 {
    x * x.sqrt()
}

/// Largest magnitude the engine ever outputs, relative to full scale: 16 is +24 dBFS.
/// A safety limit far above any sound the physics makes (a default voice peaks near
/// −10 dBFS), so it never acts on music, only on accidents.
pub const OUTPUT_LIMIT: f64 = 16.0;

/// Crossfade when the tract kind changes, s.
pub const TRACT_CROSSFADE_S: f64 = 0.02;

/// Band of the aspiration noise, Hz (first-order high- and low-pass corners): turbulence
/// noise at the glottis lies mostly between about 0.5 and 5 kHz (Stevens 1998,
/// "Acoustic Phonetics", ch. 2).
const ASPIRATION_BAND_HZ: (f64, f64) = (500.0, 5000.0);

/// Aspiration noise per unit of breathiness, relative to the flow of the fold at its own
/// size (before the length scaling of [`Voice::tick`]). A calibration, not a physical
/// constant: at breathiness 1 the noise radiated through the tube is a little below the
/// voiced sound, and at the default a trace of breath (the levels are measured by
/// `full_breathiness_is_a_little_below_the_voice_and_the_default_34_db_below` in
/// `core/tests/voice.rs`).
const ASPIRATION_GAIN: f64 = 0.01;

/// A voice that cannot be built.
#[derive(Clone, Debug, PartialEq)]
pub enum VoiceError {
    /// The glottis configuration.
    Glottis(ConfigError),
    /// The tract configuration.
    Tract(TractError),
}

impl fmt::Display for VoiceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Glottis(e) => e.fmt(f),
            Self::Tract(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for VoiceError {}

impl From<ConfigError> for VoiceError {
    fn from(e: ConfigError) -> Self {
        Self::Glottis(e)
    }
}

impl From<TractError> for VoiceError {
    fn from(e: TractError) -> Self {
        Self::Tract(e)
    }
}

/// Where a voice's sound is shaped: one of its tracts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Slot {
    /// One of the two tubes (two, so that a change of length can crossfade between them).
    Tube(usize),
    /// The formant filter.
    Formant,
    /// Radiation only.
    None,
}

impl Slot {
    fn kind(self) -> TractKind {
        match self {
            Self::Tube(_) => TractKind::Tube,
            Self::Formant => TractKind::Formant,
            Self::None => TractKind::None,
        }
    }
}

/// The tracts of a voice, built once so that switching never allocates: two tubes, the
/// formant filter and the bypass.
#[derive(Clone, Debug)]
struct Tracts {
    tubes: [Tract; 2],
    formant: Tract,
    none: Tract,
    /// Length of each tube, cm.
    tube_length_cm: [f64; 2],
    /// The vowel morph last asked for, `(a, b, x)`.
    morph: (Vowel, Vowel, f64),
    /// Whether each tube and the formant filter (by [`morph_index`]) is yet to be given
    /// `morph`: only the tracts sounding follow it as it moves, the others take it when
    /// they next sound (a moving morph would otherwise cost the formant filter six
    /// exponentials per sample while a tube sounds).
    morph_behind: [bool; 3],
    /// The two vowels each of them was last given: while they stay, a moving morph only
    /// moves the mix.
    vowels_given: [(Vowel, Vowel); 3],
    /// Each tract's output delay (by [`pad_index`]): what lines its setting up with the
    /// voice's latency (see [`Voice::delay_samples`]).
    pads: [DelayLine; SLOTS.len()],
    /// Whether each tract (by [`pad_index`]) takes the source's flow at the source's own
    /// rate (see [`takes_own_rate`]): decided when it starts to sound, and kept by a tube
    /// that fades out after a change of quality (see [`Voice::follow_quality`]).
    own_rate: [bool; SLOTS.len()],
}

/// Every tract of a voice, in the order of [`pad_index`].
const SLOTS: [Slot; 4] = [Slot::Tube(0), Slot::Tube(1), Slot::Formant, Slot::None];

/// Index of a tract into [`Tracts::pads`].
const fn pad_index(slot: Slot) -> usize {
    match slot {
        Slot::Tube(i) => i,
        Slot::Formant => 2,
        Slot::None => 3,
    }
}

/// Index of a tract that has a shape into [`Tracts::morph_behind`].
const fn morph_index(slot: Slot) -> Option<usize> {
    match slot {
        Slot::Tube(i) => Some(i),
        Slot::Formant => Some(2),
        Slot::None => None,
    }
}

impl Tracts {
    fn new(fs_hz: f64, vowel: Vowel, length_cm: f64, patch: &Patch) -> Result<Self, TractError> {
        let params = patch.tract_params();
        let mut tube = Tract::new(TractKind::Tube, fs_hz, vowel, &params)?;
        tube.set_tract_length_cm(length_cm)?;
        tube.set_coupled(patch.coupling == Coupling::On);
        Ok(Self {
            tubes: [tube.clone(), tube],
            formant: Tract::new(TractKind::Formant, fs_hz, vowel, &params)?,
            none: Tract::new(TractKind::None, fs_hz, vowel, &params)?,
            tube_length_cm: [length_cm; 2],
            morph: (vowel, vowel, 0.0),
            morph_behind: [false; 3],
            vowels_given: [(vowel, vowel); 3],
            pads: [DelayLine::new(0); SLOTS.len()],
            own_rate: [false; SLOTS.len()],
        })
    }

    fn reset(&mut self) {
        self.tubes.iter_mut().for_each(Tract::reset);
        self.formant.reset();
        self.none.reset();
        self.pads.iter_mut().for_each(DelayLine::clear);
    }

    /// The output `x` of the tract in `slot`, through its pad.
    #[inline]
    fn pad(&mut self, slot: Slot, x: f64) -> f64 {
        self.pads[pad_index(slot)].tick(x)
    }

    fn get(&mut self, slot: Slot) -> &mut Tract {
        match slot {
            Slot::Tube(i) => &mut self.tubes[i],
            Slot::Formant => &mut self.formant,
            Slot::None => &mut self.none,
        }
    }

    fn peek(&self, slot: Slot) -> &Tract {
        match slot {
            Slot::Tube(i) => &self.tubes[i],
            Slot::Formant => &self.formant,
            Slot::None => &self.none,
        }
    }

    /// Notes the morph for every tract; [`catch_up_morph`](Self::catch_up_morph) gives
    /// it to one.
    fn set_morph(&mut self, a: Vowel, b: Vowel, x: f64) {
        self.morph = (a, b, x);
        self.morph_behind = [true; 3];
    }

    /// Gives the tract in `slot` the morph last asked for, if it does not have it yet (it
    /// glides there from the shape it had).
    fn catch_up_morph(&mut self, slot: Slot) {
        if let Some(i) = morph_index(slot)
            && core::mem::replace(&mut self.morph_behind[i], false)
        {
            let (a, b, x) = self.morph;
            if core::mem::replace(&mut self.vowels_given[i], (a, b)) == (a, b) {
                self.get(slot).set_morph_position(x);
            } else {
                self.get(slot).set_morph(a, b, x);
            }
        }
    }

    fn set_tube_length_cm(&mut self, i: usize, cm: f64) {
        // The engine passes only checked lengths.
        let _ = self.tubes[i].set_tract_length_cm(cm);
        self.tube_length_cm[i] = cm;
    }

    /// Moves sounding tube `i` to `cm` in place, if the change is small enough for a move
    /// (see [`Tube::move_tract_length_cm`](crate::tract::Tube::move_tract_length_cm)).
    fn move_tube_length_cm(&mut self, i: usize, cm: f64) -> bool {
        let moved = matches!(self.tubes[i].move_tract_length_cm(cm), Ok(true));
        if moved {
            self.tube_length_cm[i] = cm;
        }
        moved
    }
}

/// The continuous controls a voice reads on every sample (already smoothed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VoiceControls {
    /// The fold; its `ps_pa` is the pressure of a note at full velocity.
    pub glottis: GlottisParams,
    /// Names `glottis` while it stands still: samples with the same epoch, other than
    /// [`MOVING`](Self::MOVING), carry the same fold, so a voice hands it to its source
    /// once and sets only the pressure on the samples after.
    pub glottis_epoch: u64,
    /// The fold's phonation threshold ([`phonation_threshold_pa`]), Pa.
    pub threshold_pa: f64,
    /// Pitch bend, semitones.
    pub bend_semitones: f64,
    /// Extra vibrato depth from the modulation wheel, cents.
    pub mod_depth_cents: f64,
    /// Breathiness, 0–1.
    pub breathiness: f64,
    /// Vibrato rate, Hz.
    pub vibrato_rate_hz: f64,
    /// Vibrato depth, cents.
    pub vibrato_depth_cents: f64,
}

impl VoiceControls {
    /// The epoch of a fold that may change on every sample: the voice applies it on
    /// every sample.
    pub const MOVING: u64 = 0;

    /// The controls of a patch standing still, with the wheels at rest.
    pub fn of(patch: &Patch) -> Self {
        Self {
            glottis: patch.glottis,
            glottis_epoch: Self::MOVING,
            threshold_pa: phonation_threshold_pa(&patch.glottis),
            bend_semitones: 0.0,
            mod_depth_cents: 0.0,
            breathiness: patch.breathiness,
            vibrato_rate_hz: patch.vibrato_rate_hz,
            vibrato_depth_cents: patch.vibrato_depth_cents,
        }
    }
}

/// What [`Voice::apply`] takes from a patch: the settings that are not smoothed per
/// sample. A patch whose other fields alone changed, as a host's automation of a smoothed
/// parameter changes it on every block, leaves the voices' settings alone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VoiceSettings {
    /// The exit law (the `model` row).
    pub model: Model,
    /// The fold's drive (`drive`).
    pub drive: Drive,
    /// The source's oversampling and corners (`quality`).
    pub quality: Quality,
    /// The contact law (`contact`).
    pub contact: Contact,
    /// Whether the glottis hears the tract (`coupling`).
    pub coupling: Coupling,
    /// The tract (`tract`).
    pub tract: TractKind,
    /// The envelope's attack, s (`attack`).
    pub attack_s: f64,
    /// The envelope's release, s (`release`).
    pub release_s: f64,
    /// The pitch's glide, s (`glide`).
    pub glide_s: f64,
}

impl VoiceSettings {
    /// The settings of `patch`.
    pub const fn of(patch: &Patch) -> Self {
        Self {
            model: patch.model,
            drive: patch.drive,
            quality: patch.quality,
            contact: patch.contact,
            coupling: patch.coupling,
            tract: patch.tract,
            attack_s: patch.attack_s,
            release_s: patch.release_s,
            glide_s: patch.glide_s,
        }
    }
}

/// One voice.
#[derive(Clone, Debug)]
pub struct Voice {
    fs_hz: f64,
    source: VoiceSource,
    tracts: Tracts,
    tract: Slot,
    previous_tract: Slot,
    /// The tube in use (or last used).
    tube_index: usize,
    tract_fade: f64,
    /// The tube length asked for, cm; the sounding tube crossfades to it.
    length_target_cm: f64,
    /// The tubes are not at `length_target_cm` yet: it was set while the voice slept or
    /// sounded another tract, and they are laid at it when the voice wakes or switches to
    /// a tube. Laying a tube costs a logarithm per section, and a length automated on
    /// every sample would otherwise cost that for every voice built, sounding or not.
    length_pending: bool,
    envelope: Envelope,
    noise: Noise,
    /// Bend, vibrato, jitter and shimmer, at control rate.
    modulation: Modulation,
    /// States of the aspiration band-pass (high-pass, low-pass).
    aspiration_state: (f64, f64),
    /// The note held or last held.
    key: Option<u8>,
    /// Note pitch, Hz, gliding in legato.
    pitch: OnePole,
    pitch_target_hz: f64,
    /// The share of Ps that this note's velocity gives it, 0–1.
    velocity_scale: f64,
    /// Whether the held note's pressure was above the phonation threshold on the last
    /// sample: a fold that fell silent below it is started again when it rises above.
    voiced: bool,
    /// Order of the last note-on, for stealing.
    age: u64,
    /// Samples in a row that the idle voice's tract has been below [`DORMANT_PA`].
    quiet_samples: usize,
    /// Per-sample coefficients of the aspiration band-pass (high-pass, low-pass).
    aspiration_coefficients: (f64, f64),
    /// The glottal length for the level across the range, kept from the last sample with
    /// its inputs (K, M, L, base pitch): it changes only while one of them glides.
    level_cache: LevelCache,
    /// The epoch of the fold the source was last handed (see
    /// [`VoiceControls::glottis_epoch`]); [`VoiceControls::MOVING`] after anything else
    /// set the source's parameters.
    applied_epoch: u64,
    /// Whether the sounding and the outgoing tract take this sample's flow at the
    /// source's own rate (see [`takes_own_rate`]), from its start to its end.
    own_rate: (bool, bool),
    /// The latency of the slowest setting, host samples: every setting's output is padded
    /// to it (see [`delay_samples`](Self::delay_samples)).
    latency: u32,
}

/// See [`Voice::level_cache`](Voice).
#[derive(Clone, Copy, Debug, PartialEq)]
struct LevelCache {
    inputs: (f64, f64, f64, f64),
    l_m: f64,
    /// `l_m` over the patch's L.
    ratio: f64,
}

/// Below this output (Pa) for [`DORMANT_SAMPLES`] in a row, an idle voice stops ticking.
const DORMANT_PA: f64 = 1e-9;

/// See [`DORMANT_PA`].
const DORMANT_SAMPLES: usize = 256;

impl Voice {
    /// A silent voice at `fs_hz` for `patch`, with noise seeded by `seed`. Allocates its
    /// tracts and its source's decimator.
    pub fn new(patch: &Patch, fs_hz: f64, seed: u64) -> Result<Self, VoiceError> {
        // The source calibrates its tuning at the patch's pressure as it is built.
        let source = VoiceSource::new(patch.source(), fs_hz)?;
        let mut tracts = Tracts::new(fs_hz, patch.vowel_a, patch.tract_length_cm, patch)?;
        tracts.set_morph(patch.vowel_a, patch.vowel_b, patch.morph);
        tracts.catch_up_morph(slot_of(patch.tract, 0));
        let mut voice = Self {
            fs_hz,
            source,
            tracts,
            tract: slot_of(patch.tract, 0),
            previous_tract: slot_of(patch.tract, 0),
            tube_index: 0,
            length_target_cm: patch.tract_length_cm,
            length_pending: false,
            tract_fade: 0.0,
            envelope: Envelope::new(patch.attack_s, patch.release_s, fs_hz),
            noise: Noise::new(seed),
            modulation: Modulation::new(fs_hz),
            aspiration_state: (0.0, 0.0),
            key: None,
            pitch: OnePole::new(440.0, patch.glide_s, fs_hz),
            pitch_target_hz: 440.0,
            velocity_scale: 1.0,
            voiced: false,
            age: 0,
            quiet_samples: DORMANT_SAMPLES,
            aspiration_coefficients: (
                1.0 - (-TAU * ASPIRATION_BAND_HZ.0 * (1.0 / fs_hz)).exp(),
                1.0 - (-TAU * ASPIRATION_BAND_HZ.1 * (1.0 / fs_hz)).exp(),
            ),
            level_cache: LevelCache { inputs: (f64::NAN, 0.0, 0.0, 0.0), l_m: 0.0, ratio: 1.0 },
            applied_epoch: VoiceControls::MOVING,
            own_rate: (false, false),
            latency: 0,
        };
        voice.latency = voice.slowest_setting_delay_samples().round() as u32;
        for slot in SLOTS {
            voice.start_path(slot);
        }
        Ok(voice)
    }

    /// A copy of this voice with its noise seeded by `seed`: what an engine builds its
    /// voices with, since a copy is far cheaper than building and calibrating anew.
    pub fn with_seed(&self, seed: u64) -> Self {
        Self { noise: Noise::new(seed), ..self.clone() }
    }

    /// The key this voice plays or last played.
    pub const fn key(&self) -> Option<u8> {
        self.key
    }

    /// Envelope stage.
    pub const fn stage(&self) -> Stage {
        self.envelope.stage()
    }

    /// Envelope level, 0–1.
    pub fn level(&self) -> f64 {
        self.envelope.level()
    }

    /// Order of the last note-on.
    pub const fn age(&self) -> u64 {
        self.age
    }

    /// The source (for inspection).
    pub const fn source(&self) -> &VoiceSource {
        &self.source
    }

    /// The delay from the fold's motion (and so from a note-on) to the output at low
    /// frequencies, host samples: what the processing of the setting in use takes
    /// ([`processing_delay_samples`](Self::processing_delay_samples)) and the whole samples
    /// of its pad, which bring it to within half a sample of
    /// [`latency_samples`](Self::latency_samples) whatever the quality and tract.
    pub fn delay_samples(&self) -> f64 {
        let pad = self.tracts.pads[pad_index(self.tract)].len();
        self.path_delay_samples(self.tract) + pad as f64
    }

    /// What the processing in front of the tract in `slot` delays its output by, as its
    /// flow is taken now (see [`processing_delay_samples`](Self::processing_delay_samples)),
    /// host samples.
    fn path_delay_samples(&self, slot: Slot) -> f64 {
        let os = self.source.oversampling();
        let tract = self.tracts.peek(slot);
        let source = if self.uses_own_rate(slot, os) {
            source::own_rate_delay_samples_at(os)
        } else {
            self.source.delay_samples_at(os)
        };
        source + tract.delay_samples()
    }

    /// Whether the tract in `slot` is fed the flow at the source's own rate with `os`
    /// steps per sample: if it was set to take it, and `os` is a multiple of its rate (a
    /// tube kept on it after a change of quality takes every `os/k`-th step).
    #[inline]
    fn uses_own_rate(&self, slot: Slot, os: usize) -> bool {
        let k = self.tracts.peek(slot).input_factor();
        self.tracts.own_rate[pad_index(slot)] && (os == k || (os > k && os % k == 0))
    }

    /// Decides how the tract in `slot` takes its flow at the quality in use, and sets its
    /// pad to match.
    fn start_path(&mut self, slot: Slot) {
        let os = self.source.oversampling();
        let i = pad_index(slot);
        self.tracts.own_rate[i] = takes_own_rate(self.tracts.peek(slot), os);
        let delay = self.path_delay_samples(slot);
        // A few samples, and never negative: the cast cannot truncate.
        let pad = (f64::from(self.latency) - delay).round().max(0.0) as usize;
        self.tracts.pads[i].set_len(pad);
    }

    /// After a change of quality: a tube whose way of taking the flow changes with it
    /// (undecimated at its own rate, or decimated) crossfades to the other tube, which
    /// starts on the new way, while it fades out on the old one. Switched on the sounding
    /// tube, the flow into it would jump by the 1.7 samples between the two ways' delays,
    /// and its output by its pad's change (together, a click that
    /// `quality_switches_do_not_click` in `core/tests/voice.rs` finds without the
    /// crossfade). Any other tract, and a sleeping voice's
    /// tube, takes the new way at once; the pads keep its output within half a sample of
    /// where it was.
    fn follow_quality(&mut self) {
        let os = self.source.oversampling();
        let slot = self.tract;
        let own = takes_own_rate(self.tracts.peek(slot), os);
        let sounding = !self.is_asleep();
        match slot {
            Slot::Tube(i)
                if own != self.tracts.own_rate[i] && self.tract_fade == 0.0 && sounding =>
            {
                let j = 1 - i;
                self.tracts.set_tube_length_cm(j, self.tracts.tube_length_cm[i]);
                self.tube_index = j;
                self.switch_tract(Slot::Tube(j));
            }
            _ => self.start_path(slot),
        }
        if self.tract_fade > 0.0 && !matches!(self.previous_tract, Slot::Tube(_)) {
            let previous = self.previous_tract;
            self.tracts.own_rate[pad_index(previous)] =
                takes_own_rate(self.tracts.peek(previous), os);
        }
    }

    /// The delay the discrete-time processing of a voice with `oversampling` (1, 2, 4 or
    /// 8) and the tract `kind` adds at low frequencies, host samples, before any pad: the
    /// source's ([`VoiceSource::delay_samples`]) plus the tract's ([`Tract::delay_samples`]).
    /// What the physics takes, the sound's travel through the tube (L/c, 0.49 ms at 17 cm)
    /// and the build-up of its resonances, belongs to the instrument and is not counted. A
    /// tube that runs at the source's rate takes the flow undecimated
    /// ([`VoiceSource::own_rate_delay_samples`]), the other tracts decimated.
    /// `core/tests/voice.rs` measures every setting's delay from the output.
    pub fn processing_delay_samples(&self, oversampling: usize, kind: TractKind) -> f64 {
        // Every tract of a kind has the same delay.
        let slot = slot_of(kind, self.tube_index);
        let tract = self.tracts.peek(slot);
        let source = if takes_own_rate(tract, oversampling) {
            source::own_rate_delay_samples_at(oversampling)
        } else {
            self.source.delay_samples_at(oversampling)
        };
        source + tract.delay_samples()
    }

    /// The largest [`processing_delay_samples`](Self::processing_delay_samples) of any
    /// quality of [`Quality::ALL`] and any tract at this sample rate.
    pub fn slowest_setting_delay_samples(&self) -> f64 {
        Quality::ALL
            .iter()
            .flat_map(|q| TractKind::ALL.map(|kind| (q.oversampling, kind)))
            .map(|(os, kind)| self.processing_delay_samples(os, kind))
            .fold(0.0, f64::max)
    }

    /// The latency to report to a host, host samples: the
    /// [`slowest_setting_delay_samples`](Self::slowest_setting_delay_samples) rounded, the
    /// same for every quality and tract at this sample rate. Every setting's output is
    /// delayed by the whole samples that bring it within half a sample of it, so that a
    /// host that compensates this latency lines every setting up with the rest of a
    /// project, and a change of setting on a sounding note moves its sound by less than a
    /// sample.
    pub const fn latency_samples(&self) -> u32 {
        self.latency
    }

    /// The tract sounding.
    pub fn tract(&self) -> &Tract {
        self.tracts.peek(self.tract)
    }

    /// The glottis's state after the latest sample (see [`VoiceSource::observe`]).
    pub const fn glottal_state(&self) -> crate::GlottalSample {
        self.source.observe()
    }

    /// Starts `key` at `velocity` (0–1). `glide` keeps the pitch gliding from the current
    /// one (legato); `retrigger` restarts the attack. A voice already sounding carries on
    /// from its current state, so a steal or a legato note has no click.
    pub fn note_on(&mut self, key: u8, velocity: f64, patch: &Patch, age: u64, glide: bool) {
        let hz = midi_to_hz(f64::from(key));
        self.applied_epoch = VoiceControls::MOVING;
        if !glide || self.envelope.stage() == Stage::Idle {
            self.pitch.set(hz);
        }
        self.pitch_target_hz = hz;
        self.catch_up_tracts();
        let sensitivity = patch.velocity_sensitivity.clamp(0.0, 1.0);
        let v = velocity.clamp(0.0, 1.0);
        self.velocity_scale = 1.0 - sensitivity * (1.0 - v);
        if self.envelope.stage() == Stage::Idle {
            self.modulation.start_note();
            let threshold = self.threshold_pa(patch, phonation_threshold_pa(&patch.glottis));
            let ps_pa = patch.glottis.ps_pa * self.velocity_scale;
            self.voiced = ps_pa > threshold;
            self.source.start(source::target_amplitude_m(ps_pa - threshold));
        } else if !glide {
            self.modulation.restart_vibrato_delay();
        }
        self.key = Some(key);
        self.age = age;
        self.envelope.set_times(patch.attack_s, patch.release_s, self.fs_hz);
        self.envelope.gate_on();
    }

    /// The threshold below which the regulated seesaw falls silent, Pa: `threshold_pa`
    /// with the regulated drive, 0 for the paper's drive (which keeps whatever swing it was
    /// started with) and the surface-wave model (whose physics has a threshold of its own).
    fn threshold_pa(&self, patch: &Patch, threshold_pa: f64) -> f64 {
        if (patch.drive, patch.model) == (Drive::Regulated, Model::Seesaw) {
            threshold_pa
        } else {
            0.0
        }
    }

    /// Releases the note.
    pub fn note_off(&mut self) {
        self.envelope.gate_off();
    }

    /// Silences at once and returns to rest (all-sound-off).
    pub fn kill(&mut self) {
        self.envelope.kill();
        self.source.rest();
        self.tracts.reset();
        self.key = None;
    }

    /// Applies the patch's settings that are not smoothed per sample (see
    /// [`VoiceSettings`]). Never allocates.
    pub fn apply(&mut self, s: &VoiceSettings) {
        self.applied_epoch = VoiceControls::MOVING;
        self.source.set_model(s.model);
        self.source.set_drive(s.drive);
        if s.quality != self.source.settings().quality {
            self.source.set_quality(s.quality);
            self.follow_quality();
        }
        self.source.set_contact(s.contact);
        let coupled = s.coupling == Coupling::On;
        self.tracts.tubes.iter_mut().for_each(|t| t.set_coupled(coupled));
        if s.tract != self.tract.kind() {
            self.switch_tract(slot_of(s.tract, self.tube_index));
        }
        self.envelope.set_times(s.attack_s, s.release_s, self.fs_hz);
        self.pitch = OnePole::new(self.pitch.value(), s.glide_s, self.fs_hz);
    }

    /// Sets the vowel morph: the tracts sounding glide to it, the others and those of a
    /// sleeping voice take it when they next sound.
    pub fn set_morph(&mut self, a: Vowel, b: Vowel, x: f64) {
        self.tracts.set_morph(a, b, x);
        if !self.is_asleep() {
            self.tracts.catch_up_morph(self.tract);
            if self.tract_fade > 0.0 {
                self.tracts.catch_up_morph(self.previous_tract);
            }
        }
    }

    /// Sets the tube length, cm. A sounding tube follows a length that moves by a few
    /// sections at a time in place, as a glide of the length does from one control period
    /// to the next (see [`Tube::move_tract_length_cm`](crate::tract::Tube::move_tract_length_cm)).
    /// A larger jump would click: for it the voice crossfades from the sounding tube to its
    /// second tube, laid at the new length. A sleeping voice, or one sounding another
    /// tract, lays its tubes at the length when it next needs them.
    pub fn set_tract_length_cm(&mut self, cm: f64) {
        self.length_target_cm = cm;
        if self.is_asleep() || !matches!(self.tract, Slot::Tube(_)) {
            self.length_pending = true;
        } else if let Slot::Tube(i) = self.tract
            && self.tracts.tube_length_cm[i] != cm
        {
            // Too large a change is left to `follow_length`'s crossfade.
            self.tracts.move_tube_length_cm(i, cm);
        }
    }

    /// Applies the tract moves kept while the voice slept or sounded another tract.
    fn catch_up_tracts(&mut self) {
        self.tracts.catch_up_morph(self.tract);
        self.catch_up_length();
    }

    /// Lays each tube at the length asked for, if it moved while they were not in use: a
    /// tube already at that length keeps its layout (a voice woken by a note is handed
    /// the shared length whether or not it moved, and laying a tube anew costs an
    /// exponential and a mean of logarithms per section, with a glide of its shape after).
    fn catch_up_length(&mut self) {
        if self.length_pending {
            self.length_pending = false;
            for i in 0..2 {
                if self.tracts.tube_length_cm[i] != self.length_target_cm {
                    self.tracts.set_tube_length_cm(i, self.length_target_cm);
                }
            }
        }
    }

    /// Starts a crossfade to the other tube at the length asked for, if the sounding
    /// tube has another length and no crossfade is under way.
    #[inline]
    fn follow_length(&mut self) {
        if let Slot::Tube(i) = self.tract {
            // A pending length belongs to a sleeping voice: it is laid when the voice wakes.
            if self.tract_fade == 0.0
                && !self.length_pending
                && self.tracts.tube_length_cm[i] != self.length_target_cm
            {
                self.start_length_crossfade(1 - i);
            }
        }
    }

    /// Lays tube `j` at the length asked for and crossfades to it (once per change of
    /// length, not per sample: kept out of the per-sample path).
    #[inline(never)]
    fn start_length_crossfade(&mut self, j: usize) {
        self.tracts.set_tube_length_cm(j, self.length_target_cm);
        self.tube_index = j;
        self.switch_tract(Slot::Tube(j));
    }

    /// Whether the voice is asleep: idle, its tract rung out, so that [`tick`](Self::tick)
    /// returns 0 and changes nothing until the next note.
    #[inline]
    pub fn is_asleep(&self) -> bool {
        self.envelope.stage() == Stage::Idle
            && self.tract_fade == 0.0
            && self.quiet_samples >= DORMANT_SAMPLES
    }

    /// One output sample, Pa at the listener. Never allocates, locks or panics.
    ///
    /// In three parts: the envelope, pitch and pressure (`begin_tick`), the source's
    /// oversampled steps, then the aspiration and the tract (`end_sample`).
    #[inline]
    pub fn tick(&mut self, patch: &Patch, controls: &VoiceControls) -> f64 {
        match self.begin_tick(patch, controls) {
            Begun::Done(out) => out,
            Begun::Source(mut sample) => {
                self.source.take_steps(&mut sample.steps);
                self.end_sample(&sample)
            }
        }
    }

    /// The first part of a sample: envelope, pitch and pressure, up to the source's steps.
    #[inline]
    fn begin_tick(&mut self, patch: &Patch, controls: &VoiceControls) -> Begun {
        self.follow_length();
        if self.envelope.stage() == Stage::Idle && self.tract_fade == 0.0 {
            // Let the tract ring out after the source has stopped, then sleep.
            if self.quiet_samples >= DORMANT_SAMPLES {
                return Begun::Done(0.0);
            }
            let out = self.tracts.get(self.tract).tick(0.0);
            let out = self.tracts.pad(self.tract, out);
            self.quiet_samples = if out.abs() < DORMANT_PA { self.quiet_samples + 1 } else { 0 };
            return Begun::Done(out);
        }
        self.quiet_samples = 0;
        let level = self.envelope.tick();

        // Pitch: note (or the fold's own √(K/M)/2π in a drone), bend, vibrato, jitter.
        let base_hz = if patch.drone {
            (controls.glottis.k_n_per_m / controls.glottis.m_kg).sqrt() / TAU
        } else {
            self.pitch.next(self.pitch_target_hz)
        };
        let inputs = || ModulationInputs {
            base_hz,
            bend_semitones: controls.bend_semitones,
            vibrato_rate_hz: controls.vibrato_rate_hz,
            vibrato_depth_cents: controls.vibrato_depth_cents,
            mod_depth_cents: controls.mod_depth_cents,
            vibrato_delay_s: patch.vibrato_delay_s,
            jitter: patch.jitter,
            shimmer_db: patch.shimmer_db,
        };
        let (pitch_factor, shimmer) = self.modulation.next(inputs, &mut self.noise);
        let f0_hz = base_hz * pitch_factor;

        // Pressure: Ps as it is now, at the note's velocity, shaped by the envelope
        // (U ∝ √Ps, so Ps ∝ level² makes the flow follow the level), with shimmer. The
        // regulated seesaw swings in proportion to how far the pressure stands above the
        // phonation threshold, falls silent below it and starts again above it.
        let ps_note = controls.glottis.ps_pa * self.velocity_scale * shimmer;
        let ps_pa = ps_note * level * level;
        let held = matches!(self.envelope.stage(), Stage::Attack | Stage::Sustain);
        let above_pa = ps_note - self.threshold_pa(patch, controls.threshold_pa);
        let swing_m = source::target_amplitude_m(above_pa) * if held { 1.0 } else { level };
        let voiced = above_pa > 0.0;
        if held && voiced && !self.voiced {
            self.source.start(swing_m);
        }
        self.voiced = voiced;
        // Level across the range: transposing time makes dU/dt, and so the radiated
        // pressure, grow as f0 at a fixed flow, and the tube's formants add more for high
        // notes. The length of glottis that carries the flow scales as f0^−1.5 instead
        // (the flow of eq. 13 is proportional to L while the force of eq. 12 depends only
        // on A2/A1, so the motion is unchanged): the fold speaks at its own size at its
        // own pitch √(K/M)/2π, and the level through the tube rises about 10 dB over four
        // octaves, as the loudness of a singer's range does (the voice range profile).
        let g = &controls.glottis;
        let inputs = (g.k_n_per_m, g.m_kg, g.l_m, base_hz);
        let level_moved = inputs != self.level_cache.inputs;
        if level_moved {
            let own_hz = (g.k_n_per_m / g.m_kg).sqrt() / TAU;
            let l_m = (g.l_m * level_power(own_hz / base_hz.max(1.0)))
                .clamp(ParamId::L.spec().min, ParamId::L.spec().max);
            self.level_cache = LevelCache { inputs, l_m, ratio: l_m / g.l_m };
        }
        // A fold standing still since it was last handed over needs only its pressure,
        // which `VoiceSource::begin` sets.
        let epoch = controls.glottis_epoch;
        if level_moved || epoch == VoiceControls::MOVING || epoch != self.applied_epoch {
            let mut glottis = *g;
            glottis.ps_pa = ps_pa;
            glottis.l_m = self.level_cache.l_m;
            // The engine checked the controls where they entered; the length stays in
            // range.
            self.source.set_checked_params(glottis);
            self.applied_epoch = epoch;
        }
        // Coupled, the force feels the pressure above the glottis of the tube's latest step
        // (0 from an uncoupled tube and the other tracts).
        let tract = self.tracts.peek(self.tract);
        self.source.set_coupled(tract.tube().is_some_and(crate::tract::Tube::coupled));
        self.source.set_supraglottal_pressure(tract.supraglottal_pressure_pa());
        // The decimated flow only if a tract sounding takes the flow at the host rate.
        let os = self.source.oversampling();
        let fading = self.tract_fade > 0.0;
        let own = (
            self.uses_own_rate(self.tract, os),
            fading && self.uses_own_rate(self.previous_tract, os),
        );
        self.source.set_decimating(!own.0 || (fading && !own.1));
        self.own_rate = own;
        let steps = self.source.begin(&SourceControl { f0_hz, ps_pa, swing_m });
        Begun::Source(SourceSample {
            steps,
            breathiness: controls.breathiness,
            length_ratio: self.level_cache.ratio,
            ps_pa,
        })
    }

    #[inline]
    fn end_sample(&mut self, sample: &SourceSample) -> f64 {
        // Aspiration: band-limited noise carried by the flow, so it is loudest while the
        // glottis is open and stops with it.
        let white = self.noise.gaussian();
        let (hp_state, lp_state) = &mut self.aspiration_state;
        let hp = white - *hp_state;
        let (c_hp, c_lp) = self.aspiration_coefficients;
        *hp_state += c_hp * hp;
        *lp_state += c_lp * (hp - *lp_state);
        let gain = 1.0 + sample.breathiness * ASPIRATION_GAIN * *lp_state / sample.length_ratio;

        let steps = &sample.steps;
        let own = self.own_rate;
        let fading = self.tract_fade > 0.0;
        let host = !own.0 || (fading && !own.1);
        let flow =
            Flow { steps, gain, host_m3_per_s: if host { self.source.finish(steps) } else { 0.0 } };
        self.tracts.get(self.tract).set_subglottal_pressure(sample.ps_pa);
        if fading {
            self.tracts.get(self.previous_tract).set_subglottal_pressure(sample.ps_pa);
        }
        let out = self.radiate(&flow, own);
        if out.is_finite() {
            out
        } else {
            // Not reachable with sanitised controls; a voice that ever failed would be
            // silenced and rebuilt from rest rather than poison the mix.
            self.kill();
            0.0
        }
    }

    /// Starts the crossfade to `kind`. A tract that is not sounding holds whatever it
    /// held when it was last left, so it starts again from silence, unless it is the one
    /// still fading out (then it carries on from where it is).
    fn switch_tract(&mut self, slot: Slot) {
        if matches!(slot, Slot::Tube(_)) {
            self.catch_up_length();
        }
        self.tracts.catch_up_morph(slot);
        if slot != self.previous_tract || self.tract_fade == 0.0 {
            self.tracts.get(slot).reset();
            self.tracts.pads[pad_index(slot)].clear();
        }
        self.start_path(slot);
        self.previous_tract = self.tract;
        self.tract = slot;
        self.tract_fade = 1.0;
    }

    /// Feeds the flow to the tract, crossfading after a change of kind.
    ///
    /// The incoming tract starts from silence, and the glottal flow has a large mean: fed
    /// the whole flow at once, the tract would see a step and ring with it (a click 1000
    /// times the largest step of the steady vowel with the tube). So the flow *into* the
    /// incoming tract rises with a smoothstep over [`TRACT_CROSSFADE_S`], like the flow of
    /// a note's attack, while the *output* of the outgoing tract, ringing on, falls with
    /// the complementary weight.
    ///
    /// `own` says whether the sounding and the outgoing tract take the flow at the
    /// source's own rate.
    #[inline]
    fn radiate(&mut self, flow: &Flow<'_>, own: (bool, bool)) -> f64 {
        if self.tract_fade == 0.0 {
            let out = flow.feed(self.tracts.get(self.tract), 1.0, own.0);
            return self.tracts.pad(self.tract, out);
        }
        let incoming_share = envelope::smoothstep(1.0 - self.tract_fade);
        let incoming = flow.feed(self.tracts.get(self.tract), incoming_share, own.0);
        let incoming = self.tracts.pad(self.tract, incoming);
        let outgoing = flow.feed(self.tracts.get(self.previous_tract), 1.0, own.1);
        let outgoing = self.tracts.pad(self.previous_tract, outgoing);
        self.tract_fade = (self.tract_fade - 1.0 / (TRACT_CROSSFADE_S * self.fs_hz)).max(0.0);
        incoming + (1.0 - incoming_share) * outgoing
    }
}

/// A sample in progress between [`Voice::begin_tick`] and [`Voice::end_sample`].
#[derive(Clone, Copy, Debug, PartialEq)]
enum Begun {
    /// The voice had no source to step (it rings out or sleeps): its output.
    Done(f64),
    /// The source's steps to take, then the rest of the sample.
    Source(SourceSample),
}

/// What [`Voice::end_sample`] needs from the first part of a source sample.
#[derive(Clone, Copy, Debug, PartialEq)]
struct SourceSample {
    steps: Steps,
    breathiness: f64,
    /// The length of glottis that carries the flow over the patch's (the level across the
    /// range).
    length_ratio: f64,
    /// The sample's subglottal pressure, Pa: what a coupled tube's flow is driven by.
    ps_pa: f64,
}

/// Whether `tract` takes the source's flow at the source's own rate, `os` times the host
/// rate, instead of decimated: the tube when it runs at that rate (2× at 44.1 and 48 kHz,
/// the default quality's rate there). Its decimator then removes the images of the
/// source's oversampled flow as well as its own: one low-pass in the chain instead of
/// two, 1.65 samples earlier and without the cost of the source's.
#[inline]
fn takes_own_rate(tract: &Tract, os: usize) -> bool {
    tract.input_factor() == os
}

/// One sample of the source's flow with the aspiration on it, for the tracts.
struct Flow<'a> {
    steps: &'a Steps,
    /// The aspiration's factor on the flow.
    gain: f64,
    /// The decimated flow, if a tract takes it (see [`takes_own_rate`]), m³/s.
    host_m3_per_s: f64,
}

impl Flow<'_> {
    /// Feeds `share` of the flow to `tract`, at the tract's input rate (`own`: every
    /// step of the source, or every `os/k`-th for a tract taking `k` per sample) or
    /// decimated, and returns its output, Pa.
    #[inline]
    fn feed(&self, tract: &mut Tract, share: f64, own: bool) -> f64 {
        if own {
            let flows = self.steps.flows();
            let k = tract.input_factor().min(MAX_OVERSAMPLING);
            let stride = flows.len() / k;
            let mut u = [0.0; MAX_OVERSAMPLING];
            // Every `stride`-th step, ending with the sample's last.
            for (i, u) in u[..k].iter_mut().enumerate() {
                *u = flows.get((i + 1) * stride - 1).map_or(0.0, |f| share * (f * self.gain));
            }
            tract.tick_at_input_rate(&u[..k])
        } else {
            tract.tick(share * (self.host_m3_per_s * self.gain))
        }
    }
}

/// The slot for a tract kind, with tube `tube` for the tube.
fn slot_of(kind: TractKind, tube: usize) -> Slot {
    match kind {
        TractKind::Tube => Slot::Tube(tube),
        TractKind::Formant => Slot::Formant,
        TractKind::None => Slot::None,
    }
}

/// Equal-tempered frequency of a MIDI note number (A4 = 69 = 440 Hz), Hz.
pub fn midi_to_hz(note: f64) -> f64 {
    440.0 * ((note - 69.0) / 12.0).exp2()
}
