//! The engine the plugin, the standalone and the offline renderer all run: voices
//! allocated once, note events, smoothed live controls, one mono output.
//!
//! Every call but [`Engine::new`] is allocation-free, lock-free and cannot panic, so the
//! whole engine may run in an audio callback. Events take effect between two samples: a
//! host splits its block at each event's offset and calls [`Engine::process`] on the
//! pieces, which makes the output independent of the block size.

use crate::dsp::OnePole;
use crate::glottis::{GlottisParams, ParamId};
use crate::monitor::{Observer, ScopeFrame};
use crate::tract::TRACT_LENGTH_RANGE_CM;
use crate::voice::{
    Begun, MAX_VOICES, OUTPUT_FULL_SCALE_PA, OUTPUT_LIMIT, Patch, Stage, Voice, VoiceControls,
    VoiceError, VoiceMode,
};

/// Time constant of the smoothing of every continuous control, s: long enough that a
/// jump on one sample is a glide with no zipper noise, short enough to feel immediate.
pub const CONTROL_SMOOTHING_S: f64 = 0.01;

/// Extra vibrato depth at full modulation wheel, cents.
pub const MOD_WHEEL_DEPTH_CENTS: f64 = 50.0;

/// Seed of the first voice's noise; voice i has `VOICE_SEED + i`, so every render of the
/// same events is the same.
const VOICE_SEED: u64 = 0x5EED_0000;

/// Keys remembered for mono and legato (last-note priority).
const NOTE_STACK: usize = 16;

/// An event for the engine. Values are normalised as MIDI leaves them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Event {
    /// A key goes down; velocity 0–1 (a velocity of 0 is a note-off, as in MIDI).
    NoteOn {
        /// MIDI key, 0–127.
        key: u8,
        /// 0–1.
        velocity: f64,
    },
    /// A key comes up.
    NoteOff {
        /// MIDI key, 0–127.
        key: u8,
    },
    /// Pitch bend, −1 to 1 (scaled by the patch's bend range).
    PitchBend(f64),
    /// Modulation wheel, 0–1: adds vibrato depth.
    ModWheel(f64),
    /// Sustain pedal: while down, released keys keep sounding.
    Sustain(bool),
    /// Releases every note.
    AllNotesOff,
    /// Silences every voice at once.
    AllSoundOff,
    /// Pitch bend to the middle, modulation wheel to 0, sustain pedal up (MIDI's "reset
    /// all controllers").
    ResetControllers,
}

/// Smoothed copies of the continuous controls.
#[derive(Clone, Debug)]
struct Smoothed {
    glottis: [OnePole; ParamId::ALL.len()],
    morph: OnePole,
    tract_length_cm: OnePole,
    breathiness: OnePole,
    gain: OnePole,
    bend: OnePole,
    mod_wheel: OnePole,
    /// The fold's parameters as smoothed on the last sample.
    glottis_now: GlottisParams,
    /// Whether the last step of the glottis smoothers moved none of them: the same step
    /// with the same targets would not move them either, so it is skipped until the patch
    /// changes.
    glottis_settled: bool,
}

impl Smoothed {
    fn new(patch: &Patch, fs_hz: f64) -> Self {
        let pole = |v: f64| OnePole::new(v, CONTROL_SMOOTHING_S, fs_hz);
        Self {
            glottis: ParamId::ALL.map(|id| pole(patch.glottis.get(id))),
            morph: pole(patch.morph),
            tract_length_cm: pole(patch.tract_length_cm),
            breathiness: pole(patch.breathiness),
            gain: pole(db_to_gain(patch.gain_db)),
            bend: pole(0.0),
            mod_wheel: pole(0.0),
            glottis_now: patch.glottis,
            glottis_settled: false,
        }
    }
}

/// A polyphonic Fulcrum.
#[derive(Clone, Debug)]
pub struct Engine {
    fs_hz: f64,
    patch: Patch,
    voices: Vec<Voice>,
    smoothed: Smoothed,
    bend: f64,
    mod_wheel: f64,
    sustain: bool,
    /// Keys released while the pedal was down.
    sustained: [bool; 128],
    /// Keys held down, oldest first (mono and legato).
    stack: [u8; NOTE_STACK],
    stack_len: usize,
    age: u64,
    last_morph: f64,
    last_length_cm: f64,
}

impl Engine {
    /// An engine at `fs_hz` with [`MAX_VOICES`] voices built, `patch.voices` of them
    /// playable. Allocates everything it will ever use.
    ///
    /// Any rate a host may run at is accepted, 1 kHz to 768 kHz
    /// ([`SAMPLE_RATE_RANGE_HZ`](crate::tract::SAMPLE_RATE_RANGE_HZ)), fractional ones
    /// included: the tube runs at a whole multiple of the rate of at least 80 kHz, and
    /// below 8 kHz the formant filter at one of at least 8 kHz.
    pub fn new(patch: Patch, fs_hz: f64) -> Result<Self, VoiceError> {
        let patch = sanitize(patch, &Patch::default());
        let first = Voice::new(&patch, fs_hz, VOICE_SEED)?;
        let voices = (0..MAX_VOICES as u64).map(|i| first.with_seed(VOICE_SEED + i)).collect();
        Ok(Self {
            fs_hz,
            smoothed: Smoothed::new(&patch, fs_hz),
            patch,
            voices,
            bend: 0.0,
            mod_wheel: 0.0,
            sustain: false,
            sustained: [false; 128],
            stack: [0; NOTE_STACK],
            stack_len: 0,
            age: 0,
            last_morph: patch.morph,
            last_length_cm: patch.tract_length_cm,
        })
    }

    /// The sample rate, Hz.
    pub const fn sample_rate_hz(&self) -> f64 {
        self.fs_hz
    }

    /// The patch in use (after sanitising).
    pub const fn patch(&self) -> &Patch {
        &self.patch
    }

    /// The voices (for inspection).
    pub fn voices(&self) -> &[Voice] {
        &self.voices
    }

    /// The delay between an event and its sound with the patch in use, host samples, at
    /// low frequencies (see [`Voice::delay_samples`]): the discrete-time processing of the
    /// patch's quality and tract and the pad that lines it up with
    /// [`latency_samples`](Self::latency_samples), within half a sample of it.
    pub fn delay_samples(&self) -> f64 {
        // Every voice has the patch's quality and tract.
        self.voices.first().map_or(0.0, Voice::delay_samples)
    }

    /// The latency to report to a host at this engine's sample rate, whole samples: that of
    /// the slowest quality and tract ([`Voice::latency_samples`]). It is the same for every
    /// patch, so a host is told it once, when the engine is built, and a change of quality
    /// or tract never changes it.
    pub fn latency_samples(&self) -> u32 {
        self.voices.first().map_or(0, Voice::latency_samples)
    }

    /// Number of voices sounding (not idle).
    pub fn active_voices(&self) -> usize {
        self.voices.iter().filter(|v| v.stage() != Stage::Idle).count()
    }

    /// Replaces the patch. Continuous values glide over [`CONTROL_SMOOTHING_S`]; model and
    /// tract changes crossfade; values out of range or not finite are replaced by the
    /// last good ones. Never allocates.
    pub fn set_patch(&mut self, patch: &Patch) {
        let old = self.patch;
        self.patch = sanitize(*patch, &old);
        if self.patch.glottis != old.glottis {
            self.smoothed.glottis_settled = false;
        }
        let vowels_changed = (old.vowel_a, old.vowel_b) != (self.patch.vowel_a, self.patch.vowel_b);
        let morph = self.smoothed.morph.value();
        for v in &mut self.voices {
            v.apply(&self.patch);
            if vowels_changed {
                // The tracts glide to the new vowels (the morph position is smoothed
                // separately, in `tick`).
                v.set_morph(self.patch.vowel_a, self.patch.vowel_b, morph);
            }
        }
        if self.patch.voices < MAX_VOICES {
            for v in &mut self.voices[self.patch.voices..] {
                v.note_off();
            }
        }
    }

    /// Applies one event.
    pub fn handle(&mut self, event: Event) {
        match event {
            Event::NoteOn { key, velocity } if velocity > 0.0 => self.note_on(key & 0x7F, velocity),
            Event::NoteOn { key, .. } | Event::NoteOff { key } => self.note_off(key & 0x7F),
            Event::PitchBend(b) if b.is_finite() => self.bend = b.clamp(-1.0, 1.0),
            Event::ModWheel(m) if m.is_finite() => self.mod_wheel = m.clamp(0.0, 1.0),
            Event::PitchBend(_) | Event::ModWheel(_) => {}
            Event::Sustain(down) => {
                self.sustain = down;
                if !down {
                    self.release_sustained();
                }
            }
            Event::AllNotesOff => {
                self.stack_len = 0;
                self.sustained = [false; 128];
                self.voices.iter_mut().for_each(Voice::note_off);
            }
            Event::AllSoundOff => {
                self.stack_len = 0;
                self.sustained = [false; 128];
                self.voices.iter_mut().for_each(Voice::kill);
            }
            Event::ResetControllers => {
                self.bend = 0.0;
                self.mod_wheel = 0.0;
                self.handle(Event::Sustain(false));
            }
        }
    }

    fn single_voice(&self) -> bool {
        self.patch.mode != VoiceMode::Poly
    }

    fn note_on(&mut self, key: u8, velocity: f64) {
        self.age += 1;
        self.sustained[usize::from(key)] = false;
        if self.single_voice() {
            let legato = self.patch.mode == VoiceMode::Legato && self.stack_len > 0;
            self.push_key(key);
            let patch = self.patch;
            self.voices[0].note_on(key, velocity, &patch, self.age, legato);
            return;
        }
        let index = self.pick_voice(key);
        let patch = self.patch;
        self.voices[index].note_on(key, velocity, &patch, self.age, false);
    }

    fn note_off(&mut self, key: u8) {
        if self.single_voice() {
            self.remove_key(key);
            if self.voices[0].key() == Some(key) {
                if self.stack_len > 0 {
                    // Back to the previous held key, gliding in legato.
                    let previous = self.stack[self.stack_len - 1];
                    let patch = self.patch;
                    let glide = patch.mode == VoiceMode::Legato;
                    self.age += 1;
                    self.voices[0].note_on(previous, 1.0, &patch, self.age, glide);
                } else if self.sustain {
                    self.sustained[usize::from(key)] = true;
                } else {
                    self.voices[0].note_off();
                }
            }
            return;
        }
        if self.sustain {
            self.sustained[usize::from(key)] = true;
            return;
        }
        for v in self.voices.iter_mut().filter(|v| v.key() == Some(key)) {
            if matches!(v.stage(), Stage::Attack | Stage::Sustain) {
                v.note_off();
            }
        }
    }

    fn release_sustained(&mut self) {
        for key in 0..128u8 {
            if core::mem::take(&mut self.sustained[usize::from(key)]) {
                let held = self.stack[..self.stack_len].contains(&key);
                for v in self.voices.iter_mut().filter(|v| v.key() == Some(key)) {
                    if !held {
                        v.note_off();
                    }
                }
            }
        }
    }

    /// The voice for a new note: the one already on this key, else a free one, else the
    /// quietest releasing one, else the oldest.
    fn pick_voice(&self, key: u8) -> usize {
        let playable = &self.voices[..self.patch.voices];
        let by = |pred: &dyn Fn(&Voice) -> bool| {
            playable.iter().enumerate().filter(|(_, v)| pred(v)).map(|(i, _)| i).next()
        };
        if let Some(i) = by(&|v| v.key() == Some(key) && v.stage() != Stage::Idle) {
            return i;
        }
        if let Some(i) = by(&|v| v.stage() == Stage::Idle) {
            return i;
        }
        let releasing = playable
            .iter()
            .enumerate()
            .filter(|(_, v)| v.stage() == Stage::Release)
            .min_by(|a, b| a.1.level().total_cmp(&b.1.level()))
            .map(|(i, _)| i);
        releasing.unwrap_or_else(|| {
            playable.iter().enumerate().min_by_key(|(_, v)| v.age()).map_or(0, |(i, _)| i)
        })
    }

    fn push_key(&mut self, key: u8) {
        self.remove_key(key);
        if self.stack_len == NOTE_STACK {
            self.stack.copy_within(1.., 0);
            self.stack_len -= 1;
        }
        self.stack[self.stack_len] = key;
        self.stack_len += 1;
    }

    fn remove_key(&mut self, key: u8) {
        if let Some(i) = self.stack[..self.stack_len].iter().position(|&k| k == key) {
            self.stack.copy_within(i + 1..self.stack_len, i);
            self.stack_len -= 1;
        }
    }

    /// The controls of the next sample: every smoother steps once.
    #[inline]
    fn next_controls(&mut self) -> SampleControls {
        let s = &mut self.smoothed;
        let p = &self.patch;
        if !s.glottis_settled {
            let mut glottis = GlottisParams::fig3();
            let mut moved = false;
            for (pole, id) in s.glottis.iter_mut().zip(ParamId::ALL) {
                let before = pole.value();
                // Smoothed between two valid values, a value stays valid.
                let _ = glottis.set(id, pole.next(p.glottis.get(id)));
                moved |= pole.value() != before;
            }
            s.glottis_now = glottis;
            s.glottis_settled = !moved;
        }
        let voice = VoiceControls {
            glottis: s.glottis_now,
            bend_semitones: s.bend.next(self.bend) * p.bend_range_semitones,
            mod_depth_cents: s.mod_wheel.next(self.mod_wheel) * MOD_WHEEL_DEPTH_CENTS,
            breathiness: s.breathiness.next(p.breathiness),
        };
        let morph = s.morph.next(p.morph);
        let length = s.tract_length_cm.next(p.tract_length_cm);
        let gain = s.gain.next(db_to_gain(p.gain_db));
        // A move is passed on once the value has gone 1e−6 from the one last passed on, so
        // the tracts follow the glide to within 1e−6 of its end; comparing with the
        // previous sample instead would stop them a few 1e−4 short, where the glide's
        // per-sample step falls below 1e−6.
        let morph_moved = (morph - self.last_morph).abs() > 1e-6;
        let length_moved = (length - self.last_length_cm).abs() > 1e-6;
        if morph_moved {
            self.last_morph = morph;
        }
        if length_moved {
            self.last_length_cm = length;
        }
        SampleControls {
            voice,
            morph: morph_moved.then_some(morph),
            length_cm: length_moved.then_some(length),
            gain,
        }
    }

    /// One output sample, full scale = [`OUTPUT_FULL_SCALE_PA`] at the listener.
    #[inline]
    pub fn tick(&mut self) -> f64 {
        let c = self.next_controls();
        let p = &self.patch;
        let mut out_pa = 0.0;
        for v in &mut self.voices {
            c.apply_tract_moves(v, p);
            out_pa += v.tick(p, &c.voice);
        }
        output_sample(c.gain, out_pa)
    }

    /// Fills `out` with the next samples. Never allocates, locks or panics.
    ///
    /// The same output as [`tick`](Self::tick) sample by sample, bit for bit, computed
    /// over chunks of 64 samples, up to four voices at a time with their oversampled source
    /// steps interleaved: the voices' state stays in cache for a whole chunk, one voice's
    /// chain of RK4 stages runs while another's waits on a division, and a sleeping voice
    /// is skipped once per chunk instead of being visited on every sample.
    pub fn process(&mut self, out: &mut [f32]) {
        self.process_observed(out, &mut ());
    }

    /// [`process`](Self::process), showing `observer` the glottis of the voice in focus
    /// (see [`Observer`]) after each chunk. The output is the same as without it.
    pub fn process_observed<O: Observer>(&mut self, out: &mut [f32], observer: &mut O) {
        let mut controls = [SampleControls::default(); CHUNK];
        let mut frames = [ScopeFrame::default(); CHUNK];
        for chunk in out.chunks_mut(CHUNK) {
            let n = chunk.len();
            let mut tract_moves = false;
            for c in &mut controls[..n] {
                *c = self.next_controls();
                tract_moves |= c.morph.is_some() || c.length_cm.is_some();
            }
            let controls = &controls[..n];
            let p = &self.patch;
            let focus = if O::ACTIVE { self.focus() } else { None };
            let mut out_pa = [0.0; CHUNK];
            let mut awake: [Option<(usize, &mut Voice)>; MAX_VOICES] = [const { None }; _];
            let mut n_awake = 0;
            for (i, v) in self.voices.iter_mut().enumerate() {
                if v.is_asleep() {
                    // A sleeping voice stays asleep until an event, and events come
                    // between calls; only the tract's moves reach it.
                    if tract_moves {
                        controls.iter().for_each(|c| c.apply_tract_moves(v, p));
                    }
                    continue;
                }
                awake[n_awake] = Some((i, v));
                n_awake += 1;
            }
            for lanes in awake[..n_awake].chunks_mut(LANES) {
                for ((c, o), f) in controls.iter().zip(&mut out_pa).zip(&mut frames) {
                    tick_lanes(lanes, p, c, o, |i, v| {
                        if focus == Some(i) {
                            *f = ScopeFrame::of(&v.glottal_state(), v.key().unwrap_or(0));
                        }
                    });
                }
            }
            for ((o, c), y) in chunk.iter_mut().zip(controls).zip(out_pa) {
                *o = output_sample(c.gain, y) as f32;
            }
            if focus.is_some() {
                observer.frames(&frames[..n]);
            }
        }
    }

    /// The voice in focus: the newest one not idle.
    fn focus(&self) -> Option<usize> {
        self.voices
            .iter()
            .enumerate()
            .filter(|(_, v)| v.stage() != Stage::Idle && !v.is_asleep())
            .max_by_key(|(_, v)| v.age())
            .map(|(i, _)| i)
    }
}

/// The engine's output for the voices' sum `out_pa` at `gain`: full scale is
/// [`OUTPUT_FULL_SCALE_PA`], limited to ±[`OUTPUT_LIMIT`], and a magnitude below
/// [`SILENCE`] is 0. Shared by [`Engine::tick`] and [`Engine::process`] so that both give
/// the same samples.
#[inline]
fn output_sample(gain: f64, out_pa: f64) -> f64 {
    flush_to_silence((gain * out_pa / OUTPUT_FULL_SCALE_PA).clamp(-OUTPUT_LIMIT, OUTPUT_LIMIT))
}

/// The smallest output magnitude that is not silence, relative to full scale: the
/// smallest normal `f32` (1.2e−38, −758 dBFS). A ringing tract that decays for hundreds
/// of milliseconds before its voice sleeps (at a low sample rate, or at −60 dB of gain)
/// would otherwise hand a host subnormal samples, which are slow to compute with and
/// which hosts' validators reject.
pub const SILENCE: f64 = f32::MIN_POSITIVE as f64;

/// `x`, or 0 if its magnitude is below [`SILENCE`].
#[inline]
fn flush_to_silence(x: f64) -> f64 {
    if x.abs() < SILENCE { 0.0 } else { x }
}

/// Samples per chunk of [`Engine::process`].
const CHUNK: usize = 64;

/// Voices whose source steps [`Engine::process`] interleaves.
const LANES: usize = 4;

/// One sample of up to [`LANES`] voices, each `(index, voice)`, added to `out_pa` in the
/// order given; `seen` is shown each voice after its sample.
///
/// Each voice's sample is what [`Voice::tick`] computes, in the same order, so the output
/// is the same bit for bit; only the voices' oversampled source steps are interleaved, step
/// by step, so that the processor works on several independent chains of arithmetic at
/// once instead of waiting on one voice's divisions.
#[inline]
fn tick_lanes(
    lanes: &mut [Option<(usize, &mut Voice)>],
    p: &Patch,
    c: &SampleControls,
    out_pa: &mut f64,
    mut seen: impl FnMut(usize, &Voice),
) {
    let mut begun = [Begun::Done(0.0); LANES];
    for (lane, b) in lanes.iter_mut().zip(&mut begun) {
        if let Some((_, v)) = lane {
            c.apply_tract_moves(v, p);
            *b = v.begin_tick(p, &c.voice);
        }
    }
    // Each voice takes its own number of steps (a sample whose fold ran away has none
    // left); a step of a voice that is done is nothing.
    let steps = begun.iter().map(Begun::steps_left).max().unwrap_or(0);
    for _ in 0..steps {
        for (lane, b) in lanes.iter_mut().zip(&mut begun) {
            if let Some((_, v)) = lane {
                v.substep(b);
            }
        }
    }
    for (lane, b) in lanes.iter_mut().zip(&mut begun) {
        if let Some((i, v)) = lane {
            *out_pa += v.end_tick(b);
            seen(*i, v);
        }
    }
}

/// What every voice reads on one sample.
#[derive(Clone, Copy, Debug)]
struct SampleControls {
    voice: VoiceControls,
    /// The vowel morph, if it moved on this sample.
    morph: Option<f64>,
    /// The tract length, cm, if it moved on this sample.
    length_cm: Option<f64>,
    gain: f64,
}

impl Default for SampleControls {
    fn default() -> Self {
        Self {
            voice: VoiceControls {
                glottis: GlottisParams::fig3(),
                bend_semitones: 0.0,
                mod_depth_cents: 0.0,
                breathiness: 0.0,
            },
            morph: None,
            length_cm: None,
            gain: 1.0,
        }
    }
}

impl SampleControls {
    #[inline]
    fn apply_tract_moves(&self, v: &mut Voice, p: &Patch) {
        if let Some(morph) = self.morph {
            v.set_morph(p.vowel_a, p.vowel_b, morph);
        }
        if let Some(length) = self.length_cm {
            v.set_tract_length_cm(length);
        }
    }
}

/// `dB` as a linear gain.
fn db_to_gain(db: f64) -> f64 {
    crate::dsp::fastmath::exp(db / 20.0 * core::f64::consts::LN_10)
}

/// The patch with every value that is out of range or not finite replaced by the one in
/// `fallback`.
fn sanitize(mut patch: Patch, fallback: &Patch) -> Patch {
    for id in ParamId::ALL {
        if id.spec().check(patch.glottis.get(id)).is_err() {
            let _ = patch.glottis.set(id, fallback.glottis.get(id));
        }
    }
    let keep = |v: f64, lo: f64, hi: f64, old: f64| {
        if v.is_finite() && (lo..=hi).contains(&v) { v } else { old }
    };
    let f = fallback;
    patch.tract_length_cm = keep(
        patch.tract_length_cm,
        TRACT_LENGTH_RANGE_CM.0,
        TRACT_LENGTH_RANGE_CM.1,
        f.tract_length_cm,
    );
    patch.morph = keep(patch.morph, 0.0, 1.0, f.morph);
    patch.breathiness = keep(patch.breathiness, 0.0, 1.0, f.breathiness);
    patch.vibrato_rate_hz = keep(patch.vibrato_rate_hz, 0.0, 20.0, f.vibrato_rate_hz);
    patch.vibrato_depth_cents = keep(patch.vibrato_depth_cents, 0.0, 200.0, f.vibrato_depth_cents);
    patch.vibrato_delay_s = keep(patch.vibrato_delay_s, 0.0, 10.0, f.vibrato_delay_s);
    patch.jitter = keep(patch.jitter, 0.0, 0.05, f.jitter);
    patch.shimmer_db = keep(patch.shimmer_db, 0.0, 3.0, f.shimmer_db);
    patch.attack_s = keep(patch.attack_s, 0.001, 10.0, f.attack_s);
    patch.release_s = keep(patch.release_s, 0.001, 10.0, f.release_s);
    patch.velocity_sensitivity = keep(patch.velocity_sensitivity, 0.0, 1.0, f.velocity_sensitivity);
    patch.bend_range_semitones =
        keep(patch.bend_range_semitones, 0.0, 24.0, f.bend_range_semitones);
    patch.glide_s = keep(patch.glide_s, 0.0, 5.0, f.glide_s);
    patch.gain_db = keep(patch.gain_db, -60.0, 24.0, f.gain_db);
    if !(1..=MAX_VOICES).contains(&patch.voices) {
        patch.voices = f.voices.clamp(1, MAX_VOICES);
    }
    if !matches!(patch.quality.oversampling, 1 | 2 | 4 | 8) {
        patch.quality = f.quality;
    }
    patch
}
