//! Every setting of the playable instrument, with defaults for a natural adult voice.

use crate::glottis::{Contact, GlottisParams, Model};
use crate::tract::{ShapeSet, TractKind, TractParams};
use crate::voice_type::VoiceType;
use crate::vowel::Vowel;

use super::source::{Drive, Quality, SourceSettings};

/// How notes map to voices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum VoiceMode {
    /// Each note gets its own voice (up to [`Patch::voices`]).
    #[default]
    Poly,
    /// One voice; a new note takes over at once (last-note priority).
    Mono,
    /// One voice; overlapping notes glide with portamento and do not restart the attack.
    Legato,
}

/// Everything a voice needs to know; the engine smooths the continuous values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Patch {
    /// The fold. `ps_pa` is the subglottal pressure of a note at full velocity.
    pub glottis: GlottisParams,
    /// Exit law; changes crossfade.
    pub model: Model,
    /// Energy source of the seesaw.
    pub drive: Drive,
    /// Oversampling and corner correction of the source.
    pub quality: Quality,
    /// Contact law (the instrument seals; the paper leaks).
    pub contact: Contact,
    /// Tract kind; changes crossfade.
    pub tract: TractKind,
    /// Tube length, cm.
    pub tract_length_cm: f64,
    /// First vowel of the morph.
    pub vowel_a: Vowel,
    /// Second vowel of the morph.
    pub vowel_b: Vowel,
    /// Morph position, 0 (vowel a) to 1 (vowel b).
    pub morph: f64,
    /// Aspiration noise, 0–1 (relative to the flow that carries it).
    pub breathiness: f64,
    /// Vibrato rate, Hz.
    pub vibrato_rate_hz: f64,
    /// Vibrato depth (peak deviation), cents.
    pub vibrato_depth_cents: f64,
    /// Time from note-on until the vibrato has faded in, s.
    pub vibrato_delay_s: f64,
    /// Cycle-to-cycle pitch perturbation (relative standard deviation).
    pub jitter: f64,
    /// Cycle-to-cycle pressure perturbation, dB (standard deviation).
    pub shimmer_db: f64,
    /// Attack time, s.
    pub attack_s: f64,
    /// Release time, s.
    pub release_s: f64,
    /// How much note velocity lowers the pressure of soft notes, 0–1.
    pub velocity_sensitivity: f64,
    /// Pitch-bend range, semitones each way.
    pub bend_range_semitones: f64,
    /// Portamento time of legato glides, s.
    pub glide_s: f64,
    /// Number of voices, 1–[`MAX_VOICES`].
    pub voices: usize,
    /// Poly, mono or legato.
    pub mode: VoiceMode,
    /// The note sets the pitch (false) or the stiffness does, √(K/M)/2π (true).
    pub drone: bool,
    /// Output gain, dB.
    pub gain_db: f64,
    /// Voice type: the vowels' targets and the tube's tuned shapes (see
    /// [`Patch::for_voice`] for what else a voice sets). Read when the engine is built.
    pub voice: VoiceType,
    /// The tube's shapes: tuned to the voice's targets, or the MRI shapes as measured.
    /// Read when the engine is built.
    pub shapes: ShapeSet,
    /// MIDI is read as MPE (see [`MidiInput`](crate::engine::MidiInput)).
    pub mpe: bool,
}

/// Most voices an engine plays at once.
pub const MAX_VOICES: usize = 64;

impl Default for Patch {
    /// A natural adult voice: every parameter at the default of its row in the
    /// [parameter table](crate::params), where each default cites its source.
    fn default() -> Self {
        Self::defaults()
    }
}

impl Patch {
    /// A patch to write every row's default into (see [`Patch::defaults`]); its values
    /// are never seen.
    pub(crate) const fn placeholder() -> Self {
        Self {
            glottis: GlottisParams::fig3(),
            model: Model::Seesaw,
            drive: Drive::Regulated,
            quality: Quality { oversampling: 1, blamp: false },
            contact: Contact::Sealed,
            tract: TractKind::Tube,
            tract_length_cm: 0.0,
            vowel_a: Vowel::Aa,
            vowel_b: Vowel::Aa,
            morph: 0.0,
            breathiness: 0.0,
            vibrato_rate_hz: 0.0,
            vibrato_depth_cents: 0.0,
            vibrato_delay_s: 0.0,
            jitter: 0.0,
            shimmer_db: 0.0,
            attack_s: 0.0,
            release_s: 0.0,
            velocity_sensitivity: 0.0,
            bend_range_semitones: 0.0,
            glide_s: 0.0,
            voices: 1,
            mode: VoiceMode::Poly,
            drone: false,
            gain_db: 0.0,
            voice: VoiceType::MAN,
            shapes: ShapeSet::Mri,
            mpe: false,
        }
    }

    /// The patch with no expression: no vibrato, jitter, shimmer or breath. What the
    /// physics tests play, so that pitch and level are the model's alone.
    pub fn plain() -> Self {
        Self {
            vibrato_depth_cents: 0.0,
            jitter: 0.0,
            shimmer_db: 0.0,
            breathiness: 0.0,
            ..Self::default()
        }
    }

    /// This patch sung by `voice`: its vowels (the tuned shapes), its tract length
    /// ([`VoiceType::tract_length_cm`]) and its fold, rescaled from the patch's voice to
    /// the new one ([`VoiceType::rescale_glottis`]).
    pub fn for_voice(self, voice: VoiceType) -> Self {
        Self {
            voice,
            shapes: ShapeSet::Tuned,
            tract_length_cm: voice.tract_length_cm(),
            glottis: voice.rescale_glottis(self.voice, &self.glottis),
            ..self
        }
    }

    /// The tracts of this patch: its voice's ([`TractParams::for_voice`]) with its shapes
    /// and tube length.
    pub fn tract_params(&self) -> TractParams {
        let mut p = TractParams { shapes: self.shapes, ..TractParams::for_voice(self.voice) };
        p.tube.tract_length_cm = self.tract_length_cm;
        p
    }

    /// The source settings of this patch.
    pub fn source(&self) -> SourceSettings {
        SourceSettings {
            model: self.model,
            params: self.glottis,
            drive: self.drive,
            contact: self.contact,
            quality: self.quality,
        }
    }
}
