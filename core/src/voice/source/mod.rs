//! The playable glottal source: a [`Glottis`] that starts, sustains, stops and sings in
//! tune. This is Fulcrum's extension of the paper; with [`Drive::Paper`] it runs the pure
//! equations.
//!
//! # Pitch: transposing time
//!
//! A note does not retune the fold by changing K. The oscillator integrates the paper's
//! equations in its own time, and each output sample advances that time by
//! `s/fs` with `s = f_note/f_natural`, where `f_natural` is the pitch the fold actually
//! has at its current parameters and amplitude. Eq. (1) with M, K, B and the surface-wave
//! delay τ of eq. (14) is then played back faster or slower as a whole, which is the same
//! as scaling M by 1/s², B and τ by 1/s and keeping K (a fold that is lighter and thinner
//! as it is stretched, as real folds are; Titze 1994, ch. 8): the waveform, open quotient
//! and aerodynamic coupling are the same at every note, and only the pitch moves.
//!
//! `f_natural` is measured, not assumed: the aerodynamic force softens the spring (at the
//! Fig. 3 parameters the fold swings 4.8% below √(K/M)/2π), by an amount that depends on
//! the amplitude, Ps, X0 and r. Every cycle of X1 is timed in the oscillator's own time
//! and the transposition is corrected by half of the error, so the voice stays in tune
//! while any parameter moves, the way a singer corrects by ear. The stiffness K therefore
//! sets the fold's character at a given note (how far the air bends its motion) rather
//! than the pitch; in a drone, the note is √(K/M)/2π and K sets the pitch.
//!
//! # Drive: starting and sustaining the seesaw
//!
//! The seesaw model has no energy source: its force depends on X1 alone, so with B = 0 it
//! keeps whatever amplitude it was started with, and with B > 0 it dies away. In a real
//! larynx the missing energy comes from the phase lead of the exit over the entry (the
//! mucosal wave that eq. 14 models with τ), which makes the air push the fold while it
//! opens more than while it closes: an aerodynamic negative damping. [`Drive::Regulated`]
//! adds that negative damping as a force `M·γ·Ẋ1` and regulates γ once per cycle so that
//! the swing of X1 settles on a target set by the subglottal pressure: `γ = (g/T)·(1 −
//! (a/a*)²)`, which halves the amplitude error every cycle (g = ½), feeds energy in while
//! the swing is short of its target and takes it out when it is over it (at note-off the
//! target falls to zero and the fold comes to rest). The target grows in proportion to Ps
//! like the surface-wave model's limit cycle does ([`AMPLITUDE_PER_PA_M`]), so the two
//! models swing alike at the same pressure. The surface-wave model needs no such term: it
//! self-oscillates above its phonation threshold, driven by Ps itself.
//!
//! A fold at rest is set moving at note-on from a small displacement, like the paper's
//! explicit start; this is silent because the flow of eq. (13) scales with √Ps and the
//! pressure envelope starts from zero.
//!
//! # Coupling
//!
//! Coupled to the tube ([`Coupling::On`]), the force is eq. (10) with the pressure above
//! the glottis, and in the seesaw that pressure damps the fold: the flow follows the
//! exit, which moves against the entry (eq. 4), so the pressure the tract's inertance
//! builds as the flow rises pushes the entry back while it moves, several times the
//! tissue's own B at the defaults (it silenced the surface-wave model). The drive makes
//! it up as the regulated drive makes up B: each cycle it measures the work the
//! supraglottal pressure did on the fold and adds the negative (or positive) damping
//! that returns it over the next cycle, with every model and drive. The coupling then
//! shapes the flow, the motion and the pitch (which the tuning follows), but adds or
//! takes no energy of its own over a cycle.
//!
//! # Closure corners: antialiasing
//!
//! With [`Contact::Sealed`] the flow is continuous but its slope jumps at every closure
//! and reopening; the radiated pressure, a derivative, then steps, and a step aliases.
//! Each corner is located between two samples from the exit displacement and corrected
//! with the two-point polynomial band-limited ramp (polyBLAMP) of Esqueda, Välimäki &
//! Bilbao (2016), scaled by the slope change; optionally the whole source runs
//! oversampled and is decimated with a minimum-phase windowed-sinc low-pass
//! ([`Decimator`]), so that the flow comes out about a sample late, not half the filter's
//! length ([`VoiceSource::delay_samples`]).

mod drive;
mod quality;
mod run;
mod tracker;

pub use drive::{
    AMPLITUDE_PER_PA_M, Coupling, Drive, MAX_AMPLITUDE_M, phonation_threshold_pa,
    target_amplitude_m,
};
pub use quality::{MAX_OVERSAMPLING, Quality};
pub(crate) use run::{SampleDriver, SampleInputs, SourceInputs};

use crate::dsp::Decimator;
use crate::glottis::{Contact, Fold, GlottalSample, Glottis, GlottisParams, Model, ParamId};
use tracker::{Cycle, CycleTracker};

/// Loop gain g of the amplitude regulator: the fraction of the amplitude error removed
/// per cycle (½: settled to 1% in seven cycles, far from the instability at g = 2).
const REGULATOR_GAIN: f64 = 0.5;

/// The regulator's loop gain while a consonant's airflow runs: a closure or a narrowing
/// weakens the voicing (the pressure across the glottis falls), and at the vowel's ½ the
/// swing grows back by only e^¼ a cycle, some 40 ms from 15% of its target (a voiced stop
/// then voices 29.7 ms after its release for the woman, against Lisker & Abramson's 1–21
/// ms); 1.5, still below the instability at 2, brings it back within about 10 ms
/// (`the_womans_and_childs_stops_voice_at_their_onset_times_at_the_glottis` in
/// `core/tests/consonants.rs`). Only the growth: a swing above its target falls at the
/// vowel's rate, so that the voicing goes on into a voiced closure as long as it did. A
/// vowel keeps ½.
const CONSONANT_REGULATOR_GAIN: f64 = 1.5;

/// Strongest braking of the regulator, in units of 1/T: the swing falls by e^−2 per cycle.
const MAX_BRAKING: f64 = 4.0;

/// Largest make-up for the coupling's damping, in units of the fold's √(K/M) (rad/s):
/// see the module docs, *Coupling*.
const MAX_COUPLING_MAKE_UP: f64 = 2.0;

/// Fraction of the pitch error corrected per cycle.
const TUNING_GAIN: f64 = 0.5;

/// Range of the tuning correction (a fold whose own pitch is more than an octave from
/// √(K/M)/2π is left at the limit).
const WARP_RANGE: (f64, f64) = (0.5, 2.0);

/// A fold that has not crossed its centre for this many of its nominal periods has
/// stalled: it stands still, or swings below the tracker's hysteresis after braking
/// harder than half its swing per cycle. The drive then regulates on the swing seen
/// since the last crossing, and the tracker looks for crossings around where the fold is.
const STALL_PERIODS: f64 = 2.0;

/// Start of a fold at rest, as a fraction of the target swing (regulated seesaw).
const SEED_FRACTION: f64 = 0.3;

/// Start of the surface-wave model at rest, m (it grows by itself from there).
const WAVE_SEED_M: f64 = 1e-4;

/// A swing of X1 beyond this is no fold's (the widest swing aimed for is
/// [`MAX_AMPLITUDE_M`]): the oscillator has run away and is returned to rest, m.
const DIVERGED_M: f64 = 0.01;

/// Duration of the crossfade when the model changes, s.
pub const MODEL_CROSSFADE_S: f64 = 0.02;

/// Settings of a [`VoiceSource`] that change rarely.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SourceSettings {
    /// Exit law.
    pub model: Model,
    /// The fold's parameters; Ps here is ignored (the control carries it).
    pub params: GlottisParams,
    /// Energy source of the seesaw.
    pub drive: Drive,
    /// Contact law: [`Contact::Sealed`] for the instrument.
    pub contact: Contact,
    /// Oversampling and corner correction.
    pub quality: Quality,
}

impl Default for SourceSettings {
    /// The instrument's default fold: the Fig. 3 seesaw with the surface-wave model's
    /// damping of Table 2 (B = 0.0065 N·s/m), so that both models share one parameter set.
    fn default() -> Self {
        let mut params = GlottisParams::fig3();
        params.b_n_s_per_m = GlottisParams::table2_wave().b_n_s_per_m;
        Self {
            model: Model::Seesaw,
            params,
            drive: Drive::Regulated,
            contact: Contact::Sealed,
            quality: Quality::default(),
        }
    }
}

/// A glottis that plays notes; see the module docs.
#[derive(Clone, Debug)]
pub struct VoiceSource {
    settings: SourceSettings,
    fold: Fold,
    /// The fold of the previous model while a model change fades out.
    fading: Fold,
    /// Remaining share of `fading` in the output, 1 → 0.
    fade: f64,
    fade_step: f64,
    tracker: CycleTracker,
    /// √(K/M)/2π, Hz, and its period, s.
    f_linear_hz: f64,
    linear_period_s: f64,
    /// Measured own period × √(K/M)/2π: the tuning correction.
    warp: f64,
    regulation_per_s: f64,
    /// The drive that makes up for the coupling's damping, 1/s (see
    /// [`MAX_COUPLING_MAKE_UP`]); 0 uncoupled.
    sustain_per_s: f64,
    /// Since the last cycle, in the fold's own time: the work the supraglottal pressure
    /// did on the fold, J, and ∫M·Ẋ1² dt, kg·m²/s (the work a negative damping of 1/s
    /// would do, J·s).
    coupling_work_j: f64,
    motion_kg_m2_per_s: f64,
    /// Whether the fold feels a supraglottal pressure ([`Coupling::On`] with a tube).
    coupled: bool,
    /// Whether `regulation_per_s` comes from a measured cycle.
    regulated: bool,
    /// The regulator's loop gain: [`REGULATOR_GAIN`], or [`CONSONANT_REGULATOR_GAIN`]
    /// while a consonant's airflow runs.
    regulator_gain: f64,
    fs_hz: f64,
    /// The step of each oversampling factor at the own pitch, 1/(fs·os), s.
    step_s: [f64; MAX_OVERSAMPLING + 1],
    /// Decimators by 2, 4 and 8, all built at construction so that the quality can change
    /// without allocating.
    decimators: [Decimator; 3],
    /// The flow of the latest step, m³/s: where the decimator of a new quality starts.
    last_flow_m3_per_s: f64,
    /// Whether the steps feed the decimator (see [`set_decimating`](Self::set_decimating)).
    decimating: bool,
}

/// Index into [`VoiceSource::decimators`] for an oversampling factor above 1.
fn decimator_index(oversampling: usize) -> usize {
    match oversampling {
        0..=2 => 0,
        3 | 4 => 1,
        _ => 2,
    }
}

impl VoiceSource {
    /// A source at rest at output rate `fs_hz`. Allocates the decimator.
    pub fn new(settings: SourceSettings, fs_hz: f64) -> Result<Self, crate::glottis::ConfigError> {
        let mut glottis = Glottis::new(settings.model, settings.params, fs_hz, 0.0)?;
        glottis.set_contact(settings.contact);
        let fold = Fold::new(glottis);
        let p = &settings.params;
        let mut source = Self {
            settings,
            fading: fold.clone(),
            fold,
            fade: 0.0,
            fade_step: 1.0 / (MODEL_CROSSFADE_S * fs_hz),
            tracker: CycleTracker::new(),
            f_linear_hz: linear_frequency_hz(p),
            linear_period_s: 1.0 / linear_frequency_hz(p),
            warp: 1.0,
            regulation_per_s: 0.0,
            sustain_per_s: 0.0,
            coupling_work_j: 0.0,
            motion_kg_m2_per_s: 0.0,
            coupled: false,
            regulated: false,
            regulator_gain: REGULATOR_GAIN,
            fs_hz,
            step_s: core::array::from_fn(|os| 1.0 / (fs_hz * os.max(1) as f64)),
            decimators: [Decimator::new(2), Decimator::new(4), Decimator::new(8)],
            last_flow_m3_per_s: 0.0,
            decimating: true,
        };
        source.calibrate(p.ps_pa.max(1.0));
        Ok(source)
    }

    /// Settings in use.
    pub const fn settings(&self) -> &SourceSettings {
        &self.settings
    }

    /// The tuning correction: measured own period × √(K/M)/2π (1 for a linear spring).
    pub const fn tuning_correction(&self) -> f64 {
        self.warp
    }

    /// When the flow comes out, against when it happens, at low frequencies, output
    /// samples. Each [`tick`](Self::tick) steps the fold through the coming sample, from
    /// `n/fs` to `(n + 1)/fs` with the controls of sample n, and returns its flow held back
    /// one (oversampled) step for the polyBLAMP, that of `(n + 1 − 1/os)/fs`, through the
    /// decimator, whose group delay at 0 Hz is `d` input samples: the flow of sample n is
    /// that of `n/fs + ((1 + d)/os − 1)/fs`. 0 without oversampling, 1.15 samples at the
    /// default 2× (d = 3.3), 1.2 at 4× (d = 7.8) and 1.15 at 8× (d = 16.2); the
    /// linear-phase decimator this replaced made it 23.2 at 4×.
    pub fn delay_samples(&self) -> f64 {
        self.delay_samples_at(self.oversampling())
    }

    /// [`delay_samples`](Self::delay_samples) with `oversampling` steps per output sample
    /// (1, 2, 4 or 8) instead of the quality's.
    pub fn delay_samples_at(&self, oversampling: usize) -> f64 {
        let os = oversampling.clamp(1, MAX_OVERSAMPLING);
        let decimator =
            if os > 1 { self.decimators[decimator_index(os)].delay_samples() } else { 0.0 };
        (1.0 + decimator) / os as f64 - 1.0
    }

    /// The same for the flow at the source's own rate (what [`sample`](Self::sample) writes
    /// step by step), as a tract that
    /// runs at that rate takes it
    /// ([`Tract::tick_at_input_rate`](crate::tract::Tract::tick_at_input_rate): the last
    /// of a sample's steps at the sample's instant), output samples: `1/os − 1`, −0.5 at
    /// 2×. The flow is early: the steps of sample n reach `(n + 1)/fs`, and only the
    /// polyBLAMP's one step is held back.
    pub fn own_rate_delay_samples(&self) -> f64 {
        own_rate_delay_samples_at(self.oversampling())
    }

    /// Steps per output sample.
    pub fn oversampling(&self) -> usize {
        self.settings.quality.oversampling.clamp(1, MAX_OVERSAMPLING)
    }

    /// Runs the fold at rest for a short while at `ps_pa` to learn its own pitch, then
    /// returns it to rest. No allocation; used at construction and after large changes.
    pub fn calibrate(&mut self, ps_pa: f64) {
        let f = self.f_linear_hz;
        let n = (40.0 * self.fs_hz / f) as usize;
        // The swing a note at this pressure aims for (see `Voice::begin_tick`).
        let regulated =
            (self.settings.drive, self.settings.model) == (Drive::Regulated, Model::Seesaw);
        let threshold_pa =
            if regulated { phonation_threshold_pa(&self.settings.params) } else { 0.0 };
        let swing_m = target_amplitude_m(ps_pa - threshold_pa);
        self.start(swing_m);
        let mut own = [0.0; MAX_OVERSAMPLING];
        for _ in 0..n {
            self.sample(f, ps_pa, swing_m, 1.0, &mut own);
        }
        self.rest();
    }

    /// Back to rest, keeping the tuning correction.
    pub fn rest(&mut self) {
        self.fold.reset_to(0.0);
        self.fade = 0.0;
        self.tracker = CycleTracker::new();
        self.regulation_per_s = 0.0;
        self.sustain_per_s = 0.0;
        self.coupling_work_j = 0.0;
        self.motion_kg_m2_per_s = 0.0;
        self.regulated = true;
        self.decimators.iter_mut().for_each(Decimator::clear);
        self.last_flow_m3_per_s = 0.0;
    }

    /// Sets a fold at rest moving (note-on) towards a swing of `swing_m`; a fold already
    /// moving is left alone.
    ///
    /// Whether it moves is judged from its state now, `√((X1 − centre)² + (Ẋ1/ω)²)` with
    /// ω = 2π·√(K/M)/2π, not from the swing the tracker saw since its last crossing: a fold
    /// braked to a standstill keeps the large extremes of its last crossing there, and was
    /// once taken for a moving one and never started again.
    pub fn start(&mut self, swing_m: f64) {
        let target = swing_m;
        let (x, v) = self.fold.glottis.state();
        let omega = core::f64::consts::TAU * self.f_linear_hz;
        let swing_now = (x - self.tracker.center_m).hypot(v / omega);
        if swing_now > 0.05 * target {
            return;
        }
        let seed = self.seed_m(target);
        self.fold.reset_to(seed);
        self.tracker = CycleTracker::new();
        self.tracker.prev_x_m = seed;
        // Until the first cycle is measured, the drive grows the swing at the rate of the
        // fold's own frequency as it is on each step (not as it was at note-on: the
        // parameters of a voice that slept may still change on its first sample).
        self.regulated = false;
    }

    /// Sets a fold standing still moving from where it stands, towards a swing of
    /// `swing_m`: the seed [`start`](Self::start) puts it at is given as a velocity
    /// instead (`ω·seed`, the same swing), so that the flow does not jump. A fold held
    /// open by the full pressure across it (a glottis spread for a voiceless consonant)
    /// stands far from its rest, and put back there its flow would step by half a pulse
    /// (`consonants_do_not_click` in `core/tests/consonants.rs`). A fold already moving is
    /// left alone.
    /// Whether it was started.
    pub(crate) fn start_in_place(&mut self, swing_m: f64) -> bool {
        let (x, v) = self.fold.glottis.state();
        let omega = core::f64::consts::TAU * self.f_linear_hz;
        // The swing now against 5% of the target's, compared in squares: this runs on
        // every sample of a consonant's airflow, and `hypot` costs about 50 instructions.
        let (dx, dv) = (x - self.tracker.center_m, v / omega);
        let least = 0.05 * swing_m;
        if dx * dx + dv * dv > least * least.abs() {
            return false;
        }
        let seed = self.seed_m(swing_m);
        self.fold.glottis.restore_state((x, v + omega * seed));
        self.tracker.restart(x);
        self.regulated = false;
        true
    }

    /// Whether a consonant's airflow runs this period: the regulator's loop gain for it
    /// ([`CONSONANT_REGULATOR_GAIN`]) or the vowel's.
    pub(crate) fn set_consonant(&mut self, consonant: bool) {
        self.regulator_gain = if consonant { CONSONANT_REGULATOR_GAIN } else { REGULATOR_GAIN };
    }

    /// The displacement a fold is started with for a swing of `target_m`, m.
    fn seed_m(&self, target_m: f64) -> f64 {
        match (self.settings.model, self.settings.drive) {
            (Model::SurfaceWave, _) => WAVE_SEED_M,
            (Model::Seesaw, Drive::Regulated) => SEED_FRACTION * target_m,
            (Model::Seesaw, Drive::Paper) => target_m,
        }
    }

    /// Replaces the fold's parameters (Ps is carried by the control). Never allocates.
    pub fn set_params(&mut self, params: GlottisParams) -> Result<(), crate::ValueError> {
        params.validate()?;
        self.set_checked_params(params);
        Ok(())
    }

    /// [`set_params`](Self::set_params) for values checked where they entered: the
    /// voice's per-sample path, whose controls the engine checked once.
    #[inline]
    pub(crate) fn set_checked_params(&mut self, params: GlottisParams) {
        self.fold.glottis.set_checked_params(params);
        if self.fade > 0.0 {
            self.fading.glottis.set_checked_params(params);
        }
        let old = &self.settings.params;
        if (params.k_n_per_m, params.m_kg) != (old.k_n_per_m, old.m_kg) {
            self.f_linear_hz = linear_frequency_hz(&params);
            self.linear_period_s = 1.0 / self.f_linear_hz;
        }
        self.settings.params = params;
    }

    /// [`set_checked_params`](Self::set_checked_params) of the length L alone (see
    /// [`Glottis::set_checked_length_m`](crate::glottis::Glottis::set_checked_length_m)).
    #[inline]
    pub(crate) fn set_checked_length_m(&mut self, l_m: f64) {
        self.fold.glottis.set_checked_length_m(l_m);
        if self.fade > 0.0 {
            self.fading.glottis.set_checked_length_m(l_m);
        }
        self.settings.params.l_m = l_m;
    }

    /// Switches the exit law with a crossfade of [`MODEL_CROSSFADE_S`].
    pub fn set_model(&mut self, model: Model) {
        if model == self.settings.model {
            return;
        }
        self.fading = self.fold.clone();
        self.fade = 1.0;
        self.fold.glottis.set_model(model);
        self.settings.model = model;
    }

    /// Changes oversampling and corner correction. Never allocates.
    ///
    /// The decimator of the new factor takes over the flow's history from the old one
    /// ([`Decimator::resume_from`]), or, coming from no oversampling, starts as if the flow
    /// had stood at its latest value: the glottal flow has a large mean, and a decimator
    /// starting from silence would ramp from 0 to it within two samples, a step of the
    /// flow that the tract radiates as a click on a sounding note
    /// (`quality_switches_do_not_click` in `core/tests/voice.rs`).
    pub fn set_quality(&mut self, quality: Quality) {
        if quality == self.settings.quality {
            return;
        }
        let old = self.oversampling();
        let os = quality.oversampling.clamp(1, MAX_OVERSAMPLING);
        self.settings.quality = Quality { oversampling: os, ..quality };
        if os == old || os == 1 {
            return;
        }
        let (to, from) = (decimator_index(os), decimator_index(old));
        if old == 1 {
            self.decimators[to].fill(self.last_flow_m3_per_s);
        } else {
            let [low, high] = if from < to { [from, to] } else { [to, from] };
            let (a, b) = self.decimators.split_at_mut(high);
            let (new, old_decimator) =
                if from < to { (&mut b[0], &a[low]) } else { (&mut a[low], &b[0]) };
            new.resume_from(old_decimator, os as f64 / old as f64);
        }
    }

    /// Whether [`sample`](Self::sample) is to give the decimated flow (the default): a
    /// voice whose tracts all take the flow at the source's own rate switches the
    /// decimator off and saves feeding it. Switched on again, it starts as if the flow had
    /// stood at its latest value (see [`set_quality`](Self::set_quality)).
    #[inline]
    pub fn set_decimating(&mut self, on: bool) {
        if on && !self.decimating {
            let os = self.oversampling();
            if os > 1 {
                self.decimators[decimator_index(os)].fill(self.last_flow_m3_per_s);
            }
        }
        self.decimating = on;
    }

    /// Chooses the drive.
    pub fn set_drive(&mut self, drive: Drive) {
        self.settings.drive = drive;
    }

    /// Whether the fold is coupled to a tract (the voice's [`Coupling::On`] with a tube):
    /// the drive then returns, each cycle, the work the supraglottal pressure took from
    /// the fold in the last one (see the module docs, *Coupling*).
    pub fn set_coupled(&mut self, coupled: bool) {
        self.coupled = coupled;
        if !coupled {
            self.sustain_per_s = 0.0;
        }
    }

    /// The supraglottal pressure that the force of both folds feels, Pa (0: the paper's
    /// uncoupled eq. 12; see [`Coupling`]).
    #[inline]
    pub fn set_supraglottal_pressure(&mut self, pr_pa: f64) {
        self.fold.glottis.set_supraglottal_pressure(pr_pa);
        self.fading.glottis.set_supraglottal_pressure(pr_pa);
    }

    /// Chooses the contact law of both folds (the one sounding and the one fading out).
    pub fn set_contact(&mut self, contact: Contact) {
        if contact != self.settings.contact {
            self.settings.contact = contact;
            self.fold.glottis.set_contact(contact);
            self.fading.glottis.set_contact(contact);
        }
    }

    /// The fold's state after its latest (oversampled) step: X1, X2, the areas and U of
    /// the model that is sounding. For display; the output is [`tick`](Self::tick)'s.
    pub const fn observe(&self) -> GlottalSample {
        self.fold.last
    }

    /// Steps the fold through one output sample: at the pitch `f0_hz`, with the
    /// subglottal pressure `ps_pa` and the swing `swing_m` the regulated seesaw aims for
    /// ([`target_amplitude_m`] of the note's pressure while it is held, falling to 0 as it
    /// is released). Writes the flow of each of the sample's [`oversampling`](Self::oversampling)
    /// steps, oldest first, times `gain`, into `own` (the flow at the source's own rate,
    /// see [`own_rate_delay_samples`](Self::own_rate_delay_samples)), and returns the
    /// sample's decimated flow (0 while the source does not decimate), m³/s. A fold that
    /// runs away is put to rest and the sample is 0. Never allocates, locks or panics.
    #[inline]
    pub fn sample(
        &mut self,
        f0_hz: f64,
        ps_pa: f64,
        swing_m: f64,
        gain: f64,
        own: &mut [f64],
    ) -> f64 {
        if self.coupled {
            self.sample_with::<true>(f0_hz, ps_pa, swing_m, gain, own)
        } else {
            self.sample_with::<false>(f0_hz, ps_pa, swing_m, gain, own)
        }
    }

    /// [`sample`](Self::sample), compiled apart for a fold that feels a tract's pressure
    /// (`COUPLED`) and one that does not.
    #[inline(always)]
    fn sample_with<const COUPLED: bool>(
        &mut self,
        f0_hz: f64,
        ps_pa: f64,
        swing_m: f64,
        gain: f64,
        own: &mut [f64],
    ) -> f64 {
        let os = self.oversampling();
        let h_s = self.step_at(f0_hz, os);
        // Within Ps's range; a NaN (never made by checked controls) would be 0.
        let ps = ps_pa.max(0.0).min(ParamId::Ps.spec().max);
        self.fold.glottis.set_checked_pressure(ps);
        let fading = self.fade > 0.0;
        if fading {
            self.fading.glottis.set_checked_pressure(ps);
        }
        let blamp = self.settings.quality.blamp;
        let decimating = os > 1 && self.decimating;
        let stall_s = STALL_PERIODS * self.linear_period_s;
        let mut drive = self.drive_per_s();
        for slot in &mut own[..os] {
            self.fold.glottis.set_drive(drive);
            let mut sub = self.fold.step(h_s, blamp);
            if fading && self.fade > 0.0 {
                self.fading.glottis.set_drive(drive);
                let old = self.fading.step(h_s, blamp);
                sub = self.fade * old + (1.0 - self.fade) * sub;
                self.fade = (self.fade - self.fade_step / os as f64).max(0.0);
            }
            let (x1, _) = self.fold.glottis.state();
            if COUPLED {
                self.measure_coupling(h_s);
            }
            if let Some(cycle) = self.tracker.track(x1, h_s) {
                self.on_cycle(cycle, swing_m);
                drive = self.drive_per_s();
            } else if self.tracker.since_crossing_s > stall_s {
                let swing_now_m = self.tracker.restart(x1);
                self.regulate(swing_now_m, stall_s, swing_m);
                drive = self.drive_per_s();
            }
            *slot = sub * gain;
            self.last_flow_m3_per_s = sub;
            if decimating {
                self.decimators[decimator_index(os)].push(sub);
            }
        }
        let (x1, _) = self.fold.glottis.state();
        if !x1.is_finite() || x1.abs() > DIVERGED_M {
            // Not reached with parameters in their ranges; should a fold ever run away, it
            // goes back to rest instead of staying lost, and the sample is 0.
            self.rest();
            own[..os].fill(0.0);
            return 0.0;
        }
        self.fold.glottis.flush_tiny();
        if decimating {
            self.decimators[decimator_index(os)].output()
        } else if os == 1 {
            self.last_flow_m3_per_s
        } else {
            0.0
        }
    }

    /// The step of the fold's own time for the pitch `f0_hz` with `os` steps per sample,
    /// s: time transposed by the note over the fold's own pitch, with the tuning
    /// correction.
    #[inline]
    fn step_at(&self, f0_hz: f64, os: usize) -> f64 {
        let rate = (f0_hz * self.linear_period_s * self.warp).clamp(0.0, 64.0);
        rate * self.step_s[os]
    }

    /// The negative damping the drive adds to eq. (1) now, 1/s: the air first makes up for
    /// the tissue's own damping B/M (as it is now, so that a change of B never leaves a
    /// net negative damping behind), then regulates the swing. The surface-wave model and
    /// the paper's drive have no regulation, but coupled, the work the tract's pressure
    /// takes is returned all the same.
    #[inline]
    fn drive_per_s(&self) -> f64 {
        match (self.settings.drive, self.settings.model) {
            (Drive::Regulated, Model::Seesaw) => {
                let regulation = if self.regulated {
                    self.regulation_per_s
                } else {
                    self.regulator_gain * self.f_linear_hz + self.sustain_per_s
                };
                self.fold.glottis.damping_per_mass_per_s() + regulation
            }
            _ => self.sustain_per_s,
        }
    }

    /// Adds one step's work of the supraglottal pressure on the fold: the part of eq.
    /// (10)'s force that Pr adds, `S_M·Pr·(1 − (1 − A2/A1)/kt)` while A1 > A2 and `S_M·Pr`
    /// otherwise, times Ẋ1.
    #[inline]
    fn measure_coupling(&mut self, h_s: f64) {
        let p = &self.settings.params;
        let s = &self.fold.last;
        let (_, v) = self.fold.glottis.state();
        let kinetic = if s.a1_m2 > s.a2_m2 { (s.a1_m2 - s.a2_m2) / (s.a1_m2 * p.kt) } else { 0.0 };
        let force_n = p.sm_m2 * self.fold.glottis.supraglottal_pressure_pa() * (1.0 - kinetic);
        self.coupling_work_j += force_n * v * h_s;
        self.motion_kg_m2_per_s += p.m_kg * v * v * h_s;
    }

    /// Once per cycle: correct the tuning and the drive.
    fn on_cycle(&mut self, cycle: Cycle, target_m: f64) {
        if cycle.period_s > 0.0 && cycle.amplitude_m > 1e-7 {
            let measured = (cycle.period_s * self.f_linear_hz).clamp(WARP_RANGE.0, WARP_RANGE.1);
            self.warp += TUNING_GAIN * (measured - self.warp);
        }
        self.regulate(cycle.amplitude_m, cycle.period_s, target_m);
    }

    /// Sets the drive for a swing of `amplitude_m` measured over `period_s` against a
    /// target of `target_m`.
    fn regulate(&mut self, amplitude_m: f64, period_s: f64, target_m: f64) {
        // The fold's period lies within the tuning range; outside it, use the nominal one.
        let nominal = 1.0 / self.f_linear_hz;
        let period = period_s.clamp(WARP_RANGE.0 * nominal, WARP_RANGE.1 * nominal);
        let ratio = if target_m > 0.0 { amplitude_m / target_m } else { f64::INFINITY };
        // A consonant's gain speeds the growth alone: a swing above its target (the voicing
        // dying into a closure) falls at the vowel's rate.
        let gain = if ratio < 1.0 { self.regulator_gain } else { REGULATOR_GAIN };
        let g = (gain * (1.0 - ratio * ratio)).max(-MAX_BRAKING);
        let g = if g.is_finite() { g } else { -MAX_BRAKING };
        // The air first makes up for the tissue's own damping B/M, then regulates.
        if self.coupled && self.motion_kg_m2_per_s > 0.0 {
            let most = MAX_COUPLING_MAKE_UP * core::f64::consts::TAU * self.f_linear_hz;
            self.sustain_per_s =
                (-self.coupling_work_j / self.motion_kg_m2_per_s).clamp(-most, most);
        }
        self.coupling_work_j = 0.0;
        self.motion_kg_m2_per_s = 0.0;
        self.regulation_per_s = g / period + self.sustain_per_s;
        self.regulated = true;
    }
}

/// [`VoiceSource::own_rate_delay_samples`] with `oversampling` steps per output sample.
pub fn own_rate_delay_samples_at(oversampling: usize) -> f64 {
    1.0 / oversampling.clamp(1, MAX_OVERSAMPLING) as f64 - 1.0
}

/// √(K/M)/2π, Hz.
fn linear_frequency_hz(p: &GlottisParams) -> f64 {
    (p.k_n_per_m / p.m_kg).sqrt() / (2.0 * core::f64::consts::PI)
}
