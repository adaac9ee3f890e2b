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

use crate::dsp::Decimator;
use crate::glottis::{Contact, GlottalSample, Glottis, GlottisParams, Model, ParamId, SWITCHES};

/// Swing of X1 per pascal of subglottal pressure that the regulated seesaw aims for, m/Pa.
///
/// Measured on the surface-wave model at Table 2 (K = 80 N/m, B = 0.0065 N·s/m, τ =
/// 1.18 ms): its limit-cycle swing is 0.48 mm at 200 Pa, 0.72 mm at 300 Pa, 1.19 mm at
/// 500 Pa and 1.91 mm at 800 Pa, 2.4 µm/Pa throughout.
pub const AMPLITUDE_PER_PA_M: f64 = 2.4e-6;

/// Largest swing the regulator aims for, m.
pub const MAX_AMPLITUDE_M: f64 = 3e-3;

/// Loop gain g of the amplitude regulator: the fraction of the amplitude error removed
/// per cycle (½: settled to 1% in seven cycles, far from the instability at g = 2).
const REGULATOR_GAIN: f64 = 0.5;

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

/// Newton's steps at most that locate a switch of the acceleration within a step (see
/// `Fold::split_from`): from the linear guess, the second is nearly always within the
/// margins and kept.
const NEWTON_STEPS: usize = 3;

/// How far short of a located switch, as a fraction of the step, the first part of a
/// split step aims to end, and how far past it the last part starts (`Fold::split_from`).
/// A part's last stage lands off its end by about h³/12 times the jerk of X1: 10⁻¹² m for
/// a 2.4 µs part at 8.5·10⁵ m/s³ (the driven surface-wave fold of this module's test), a
/// twentieth of the 1.7·10⁻¹¹ m that X1 covers at 1.7 m/s in a millionth of a 10 µs step.
/// The Euler sliver between the parts is at most three margins long.
const SWITCH_MARGIN: f64 = 1e-6;

/// The highest oversampling factor of [`Quality`].
pub const MAX_OVERSAMPLING: usize = 8;

/// Duration of the crossfade when the model changes, s.
pub const MODEL_CROSSFADE_S: f64 = 0.02;

/// How the seesaw oscillation gets its energy.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Drive {
    /// The paper's equations: no energy source. A fold at rest is started at note-on from
    /// the target swing and keeps it (B = 0) or dies away (B > 0).
    Paper,
    /// Regulated aerodynamic negative damping (see the module docs).
    #[default]
    Regulated,
}

/// Whether the glottis hears its tract: source–tract coupling.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Coupling {
    /// The paper's uncoupled form: the flow of eq. (13) and the force of eq. (12) from Ps
    /// alone, as if the glottis opened into free air; the tube takes the flow through a
    /// constant glottal reflection.
    #[default]
    Off,
    /// The flow through the glottis follows from the transglottal pressure, Ps minus the
    /// pressure the tube has just above the glottis, solved on every step of the tube
    /// (Titze 2008, see `tract::Tube::set_coupled`), and the force is eq. (10) with the
    /// same supraglottal pressure ([`crate::glottis::Glottis::set_supraglottal_pressure`]).
    /// The formant filter and the `none` tract have no such pressure: with them it
    /// changes nothing.
    On,
}

impl Coupling {
    /// Both settings.
    pub const ALL: [Self; 2] = [Self::Off, Self::On];

    /// Short name, as on the command line.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Off => "off",
            Self::On => "on",
        }
    }

    /// The setting with this short name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// Oversampling and band-limited corners.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Quality {
    /// The source runs at this multiple of the output rate (1, 2, 4 or 8, at most
    /// [`MAX_OVERSAMPLING`]).
    pub oversampling: usize,
    /// Correct each closure and reopening corner with a polyBLAMP.
    pub blamp: bool,
}

impl Quality {
    /// Every quality setting the instrument offers, cheapest first.
    pub const ALL: [Self; 5] = [
        Self { oversampling: 1, blamp: false },
        Self { oversampling: 1, blamp: true },
        Self { oversampling: 2, blamp: true },
        Self { oversampling: 4, blamp: true },
        Self { oversampling: 8, blamp: true },
    ];
}

impl Default for Quality {
    /// 2× oversampling with polyBLAMP corners: the cheapest setting that keeps the energy
    /// between the harmonics of an 880 Hz /ɑ/ through the tube at 44.1 kHz 60 dB below
    /// the harmonics with both models (`aliasing_of_an_880_hz_aa_at_44_1_khz` in
    /// `core/tests/voice.rs` measures every setting; the README lists the figures). It is
    /// also the tube's own rate at 44.1 and 48 kHz, so that there the tube takes the flow
    /// undecimated (see `Voice::delay_samples`).
    fn default() -> Self {
        Self { oversampling: 2, blamp: true }
    }
}

/// One fold model stepped together with what its corner correction needs.
#[derive(Clone, Debug)]
struct Fold {
    glottis: Glottis,
    last: GlottalSample,
    /// The previous output, held back one step so that a corner between it and the
    /// current step can correct both.
    pending_u: f64,
}

impl Fold {
    fn new(glottis: Glottis) -> Self {
        let last = glottis.observe();
        Self { glottis, last, pending_u: last.u_m3_per_s }
    }

    /// Steps the fold by `h_s` of its own time and returns its flow one step back, m³/s.
    #[inline(always)]
    fn step(&mut self, h_s: f64, blamp: bool) -> f64 {
        let prev = self.last;
        let cur = self.advance_across_switches(h_s);
        let mut u = cur.u_m3_per_s;
        if blamp {
            let x02 = self.glottis.params().x02_m;
            let (g0, g1) = (prev.x2_m + x02, cur.x2_m + x02);
            if (g0 > 0.0) != (g1 > 0.0) {
                let d = (g0 / (g0 - g1)).clamp(0.0, 1.0);
                // Slope change of U per step at the corner: to 0 at closure, from 0 at
                // reopening.
                let jump =
                    if g0 > 0.0 { -prev.dudt_m3_per_s2 * h_s } else { cur.dudt_m3_per_s2 * h_s };
                self.pending_u += jump * (1.0 - d).powi(3) / 6.0;
                u += jump * d.powi(3) / 6.0;
            }
        }
        self.last = cur;
        core::mem::replace(&mut self.pending_u, u)
    }

    /// One RK4 step of `h_s`, split at every instant within it where the acceleration of
    /// eq. (1) is not smooth ([`Glottis::switches`]: the entry and exit edges and the
    /// switch between the convergent and the divergent glottis).
    ///
    /// A Runge-Kutta step across a jump of the acceleration is only first-order accurate,
    /// and across a corner of it second-order, and its error depends on where the switch
    /// falls between two steps: a cycle-to-cycle wobble with a pattern that repeats every
    /// few cycles, heard as lines between the harmonics. The force of eq. (12) jumps at
    /// the entry edge (with the exit still closed it goes from 0 to S_M·Ps/kt the moment
    /// A1 opens, every cycle in the surface-wave model, whose entry leads its exit), and
    /// it has corners at the exit edge and where A1 = A2. Each crossing is located by
    /// linear interpolation and Newton's steps, and the step is split around it: the
    /// first part ends just short of it, a forward-Euler sliver of a few millionths of
    /// the step crosses it, and the last part starts just past it, so that every RK4
    /// stage sees one side. Split at the entry edge alone by one secant, with the second
    /// part sometimes starting short of it, an 880 Hz surface-wave /ɑ/ through the tuned
    /// tube at 2× had its lines 57 dB below the harmonics (F2 on the one at 1.08 kHz);
    /// split at the located instant, 78 dB (`aliasing_of_an_880_hz_aa_at_44_1_khz`). With
    /// the first part ending just past the instant, its last stage sometimes took the far
    /// side's acceleration: at 8× the same note's lines stood 86.5 dB down, against
    /// 95.4 dB with the sliver.
    #[inline]
    fn advance_across_switches(&mut self, h_s: f64) -> GlottalSample {
        // Only a switch the step can reach needs the copy to retry from.
        let mut near = 0u8;
        // The acceleration here is the step's first stage too.
        let (a, drive) = self.glottis.acceleration_and_drive_now();
        for (i, (s, rate)) in self.glottis.switches_at(a).into_iter().enumerate() {
            if s.abs() <= 2.0 * rate.abs() * h_s {
                near |= 1 << i;
            }
        }
        match (near, drive) {
            // A step that crosses no switch stays in its branch; where the branch is
            // linear, the step is one affine map.
            (0, Some(drive)) => self.glottis.advance_linear(h_s, drive),
            (0, None) => self.glottis.advance_from(h_s, a),
            _ => self.split_from(h_s, near, 0),
        }
    }

    /// Advances by `h_s`, split at the crossings of the switches in `near` from the
    /// `first`-th on.
    fn split_from(&mut self, h_s: f64, near: u8, first: usize) -> GlottalSample {
        let Some(k) = (first..SWITCHES).find(|&i| near & (1 << i) != 0) else {
            return self.glottis.advance(h_s);
        };
        let before = self.glottis.switches()[k].0;
        let start = self.glottis.state();
        let cur = self.split_from(h_s, near, k + 1);
        let after = self.glottis.switches()[k].0;
        if (before > 0.0) == (after > 0.0) {
            return cur;
        }
        // From the linear interpolation, Newton's steps on the switch's value and rate
        // locate the crossing: the acceleration jumps at the entry edge, and the swing of
        // Ẋ1 is that jump times the error of the instant. No stage of an RK4 part may
        // see the far side of a switch: the first part ends short of it, and its last
        // stage, evaluated off the part's end, would take the acceleration from the far
        // side if the part ended at or just past it; the last part starts past it, and
        // its first stage would take it from the near side if it started short. So each
        // Newton step tries the first part ending a margin short of the estimate, the
        // first try that lands between half a margin and two margins short of the
        // switch is kept, and a forward-Euler sliver carries the fold a margin past it.
        let mut d = before / (before - after);
        self.glottis.restore_state(start);
        for _ in 0..NEWTON_STEPS {
            let end = (d - SWITCH_MARGIN).max(0.0);
            self.split_from(h_s * end, near, k + 1);
            let a = self.glottis.acceleration_now();
            let (s, rate) = self.glottis.switches_at(a)[k];
            // How far ahead of `end` the crossing lies, as a fraction of the step.
            let ahead = -s / (rate * h_s);
            let short = (0.5 * SWITCH_MARGIN..=2.0 * SWITCH_MARGIN).contains(&ahead)
                || (end == 0.0 && (0.0..=2.0 * SWITCH_MARGIN).contains(&ahead));
            if (s > 0.0) == (before > 0.0) && short {
                return self.cross_and_finish(h_s, a, end, ahead + SWITCH_MARGIN, near, k);
            }
            self.glottis.restore_state(start);
            if !ahead.is_finite() {
                break;
            }
            d = (end + ahead).clamp(0.0, 1.0);
        }
        // Not within the margins after all the steps: cross where the last estimate is.
        let end = (d - SWITCH_MARGIN).max(0.0);
        self.split_from(h_s * end, near, k + 1);
        let a = self.glottis.acceleration_now();
        self.cross_and_finish(h_s, a, end, 2.0 * SWITCH_MARGIN, near, k)
    }

    /// The rest of a split step of `h_s` from `end` (a fraction of it) short of switch
    /// `k`: a forward-Euler sliver of `across` from the acceleration there, `a_m_per_s2`,
    /// then the remainder split at the switches after `k`.
    fn cross_and_finish(
        &mut self,
        h_s: f64,
        a_m_per_s2: f64,
        end: f64,
        across: f64,
        near: u8,
        k: usize,
    ) -> GlottalSample {
        let across = across.min(1.0 - end);
        self.glottis.euler_sliver(h_s * across, a_m_per_s2);
        self.split_from(h_s * (1.0 - end - across), near, k + 1)
    }

    /// Puts the fold at rest at X1 = `x1_m` with no pressure behind it: a voice starts
    /// and stops with its pressure envelope at zero, and a flow held over from the last
    /// note's pressure would be a one-sample pulse of U at the next note-on.
    fn reset_to(&mut self, x1_m: f64) {
        // 0 Pa and a start within ±1 cm are always accepted.
        let _ = self.glottis.set_param(ParamId::Ps, 0.0);
        let _ = self.glottis.reset_to(x1_m.clamp(-0.01, 0.01));
        self.last = self.glottis.observe();
        self.pending_u = self.last.u_m3_per_s;
    }
}

/// Times the cycles of X1 in the oscillator's own time and measures their swing.
#[derive(Clone, Copy, Debug)]
struct CycleTracker {
    /// Own time since the last rising crossing, s.
    since_crossing_s: f64,
    center_m: f64,
    min_m: f64,
    max_m: f64,
    prev_x_m: f64,
    /// Whether X1 has gone below the center by the hysteresis since the last crossing.
    below: bool,
    /// Half the last swing: how far below the center X1 must go to arm a crossing, m.
    hysteresis_m: f64,
    /// Whether a first crossing has been seen since the last reset.
    armed: bool,
}

/// A completed cycle.
#[derive(Clone, Copy, Debug)]
struct Cycle {
    period_s: f64,
    amplitude_m: f64,
}

impl CycleTracker {
    fn new() -> Self {
        Self {
            since_crossing_s: 0.0,
            center_m: 0.0,
            min_m: f64::INFINITY,
            max_m: f64::NEG_INFINITY,
            prev_x_m: 0.0,
            below: false,
            hysteresis_m: 0.0,
            armed: false,
        }
    }

    /// Takes X1 after a step of `h_s`; returns the cycle that a rising crossing closed.
    #[inline]
    fn track(&mut self, x_m: f64, h_s: f64) -> Option<Cycle> {
        self.since_crossing_s += h_s;
        self.min_m = self.min_m.min(x_m);
        self.max_m = self.max_m.max(x_m);
        let (a, b) = (self.prev_x_m - self.center_m, x_m - self.center_m);
        self.prev_x_m = x_m;
        if b < -self.hysteresis_m {
            self.below = true;
        }
        if !(self.below && a < 0.0 && b >= 0.0) {
            return None;
        }
        self.below = false;
        // Own time from the crossing to now, by linear interpolation.
        let after_s = h_s * b / (b - a);
        let period_s = self.since_crossing_s - after_s;
        let cycle = Cycle { period_s, amplitude_m: 0.5 * (self.max_m - self.min_m) };
        self.center_m = 0.5 * (self.max_m + self.min_m);
        self.hysteresis_m = 0.5 * cycle.amplitude_m;
        self.min_m = x_m;
        self.max_m = x_m;
        self.since_crossing_s = after_s;
        let was_armed = core::mem::replace(&mut self.armed, true);
        was_armed.then_some(cycle)
    }

    /// The swing so far, m (half the range since the last crossing or reset).
    fn swing_m(&self) -> f64 {
        if self.max_m >= self.min_m { 0.5 * (self.max_m - self.min_m) } else { 0.0 }
    }

    /// Looks for crossings afresh around `x_m` (no hysteresis, not armed) and returns the
    /// swing seen since the last crossing, m.
    fn restart(&mut self, x_m: f64) -> f64 {
        let swing_m = self.swing_m();
        *self = Self { center_m: x_m, prev_x_m: x_m, min_m: x_m, max_m: x_m, ..Self::new() };
        swing_m
    }
}

/// One output sample's oversampled steps in progress: set up by [`VoiceSource::begin`],
/// taken by [`VoiceSource::take_steps`], read by [`VoiceSource::finish`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steps {
    /// The model time of one step, s.
    h_s: f64,
    /// The swing the drive regulates to, m.
    target_m: f64,
    /// Steps per output sample.
    os: usize,
    /// Steps still to take.
    left: usize,
    /// Each step's flow, oldest first (the first `os`), m³/s.
    flows: [f64; MAX_OVERSAMPLING],
    /// The fold ran away and was put to rest: the sample is 0.
    stopped: bool,
}

impl Steps {
    /// The flow of each step taken, oldest first, m³/s: once the steps are done, the
    /// sample's flow at the source's own rate, `os` times the output rate, before the
    /// decimator (0 if the fold ran away). See [`VoiceSource::own_rate_delay_samples`].
    pub fn flows(&self) -> &[f64] {
        &self.flows[..self.os - self.left]
    }
}

/// What a voice asks of its source for one output sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SourceControl {
    /// The pitch to sound, Hz.
    pub f0_hz: f64,
    /// Subglottal pressure now, after envelope and velocity, Pa.
    pub ps_pa: f64,
    /// Swing of X1 the regulated seesaw aims for now, m: [`target_amplitude_m`] of the
    /// note's pressure while it is held, falling to 0 as it is released.
    pub swing_m: f64,
}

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

    /// The same for the flow at the source's own rate ([`Steps::flows`]), as a tract that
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
        for _ in 0..n {
            self.tick(&SourceControl { f0_hz: f, ps_pa, swing_m });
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
        let seed = match (self.settings.model, self.settings.drive) {
            (Model::SurfaceWave, _) => WAVE_SEED_M,
            (Model::Seesaw, Drive::Regulated) => SEED_FRACTION * target,
            (Model::Seesaw, Drive::Paper) => target,
        };
        self.fold.reset_to(seed);
        self.tracker = CycleTracker::new();
        self.tracker.prev_x_m = seed;
        // Until the first cycle is measured, the drive grows the swing at the rate of the
        // fold's own frequency as it is on each step (not as it was at note-on: the
        // parameters of a voice that slept may still change on its first sample).
        self.regulated = false;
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

    /// Whether [`finish`](Self::finish) is to give the decimated flow (the default): a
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

    /// One output sample of glottal flow, m³/s. Never allocates, locks or panics.
    ///
    /// The same as [`begin`](Self::begin), [`take_steps`](Self::take_steps), then
    /// [`finish`](Self::finish).
    #[inline]
    pub fn tick(&mut self, control: &SourceControl) -> f64 {
        let mut steps = self.begin(control);
        self.take_steps(&mut steps);
        self.finish(&steps)
    }

    /// Sets up one output sample's oversampled steps for `control`.
    ///
    /// A sample in three parts lets the voice set its controls before the steps and
    /// read the flow after them ([`Voice::tick`](crate::voice::Voice::tick)).
    #[inline]
    pub fn begin(&mut self, control: &SourceControl) -> Steps {
        let os = self.oversampling();
        let rate = (control.f0_hz * self.linear_period_s * self.warp).clamp(0.0, 64.0);
        let h_s = rate * self.step_s[os];
        // Within Ps's range; a NaN (never made by checked controls) would be 0.
        let ps = control.ps_pa.max(0.0).min(ParamId::Ps.spec().max);
        self.fold.glottis.set_checked_pressure(ps);
        if self.fade > 0.0 {
            self.fading.glottis.set_checked_pressure(ps);
        }
        Steps {
            h_s,
            target_m: control.swing_m,
            os,
            left: os,
            flows: [0.0; MAX_OVERSAMPLING],
            stopped: false,
        }
    }

    /// The oversampled steps of the sample `steps` was begun for that are still to take
    /// (none once a fold that ran away has stopped the sample).
    #[inline]
    pub fn take_steps(&mut self, steps: &mut Steps) {
        while steps.left > 0 {
            self.substep(steps);
        }
    }

    /// One oversampled step of the sample `steps` was begun for, while some are left
    /// ([`take_steps`](Self::take_steps) checks).
    #[inline]
    fn substep(&mut self, steps: &mut Steps) {
        steps.left -= 1;
        let (h_s, os) = (steps.h_s, steps.os);
        // The air first makes up for the tissue's own damping B/M (as it is now, so that a
        // change of B never leaves a net negative damping behind), then regulates the
        // swing.
        let drive = match (self.settings.drive, self.settings.model) {
            (Drive::Regulated, Model::Seesaw) => {
                let regulation = if self.regulated {
                    self.regulation_per_s
                } else {
                    REGULATOR_GAIN * self.f_linear_hz + self.sustain_per_s
                };
                self.fold.glottis.damping_per_mass_per_s() + regulation
            }
            // The surface-wave model and the paper's drive have no regulation, but
            // coupled, the work the tract's pressure takes is returned all the same.
            _ => self.sustain_per_s,
        };
        self.fold.glottis.set_drive(drive);
        let mut sub = self.fold.step(h_s, self.settings.quality.blamp);
        if self.fade > 0.0 {
            self.fading.glottis.set_drive(drive);
            let old = self.fading.step(h_s, self.settings.quality.blamp);
            sub = self.fade * old + (1.0 - self.fade) * sub;
            self.fade = (self.fade - self.fade_step / os as f64).max(0.0);
        }
        let (x1, _) = self.fold.glottis.state();
        if !x1.is_finite() || x1.abs() > DIVERGED_M {
            // Not reached with parameters in their ranges; should a fold ever run away,
            // it goes back to rest instead of staying lost, and the sample is 0.
            self.rest();
            *steps = Steps { left: 0, flows: [0.0; MAX_OVERSAMPLING], stopped: true, ..*steps };
            return;
        }
        self.fold.glottis.flush_tiny();
        if self.coupled {
            self.measure_coupling(h_s);
        }
        if let Some(cycle) = self.tracker.track(x1, h_s) {
            self.on_cycle(cycle, steps.target_m);
        } else if self.tracker.since_crossing_s > STALL_PERIODS * self.linear_period_s {
            let swing_m = self.tracker.restart(x1);
            self.regulate(swing_m, STALL_PERIODS * self.linear_period_s, steps.target_m);
        }
        steps.flows[os - 1 - steps.left] = sub;
        self.last_flow_m3_per_s = sub;
        if os > 1 && self.decimating {
            self.decimators[decimator_index(os)].push(sub);
        }
    }

    /// The flow of the sample whose steps are done, m³/s.
    #[inline]
    pub fn finish(&mut self, steps: &Steps) -> f64 {
        if steps.stopped {
            0.0
        } else if steps.os > 1 {
            self.decimators[decimator_index(steps.os)].output()
        } else {
            steps.flows[0]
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
        let g = (REGULATOR_GAIN * (1.0 - ratio * ratio)).max(-MAX_BRAKING);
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

/// The swing the regulated seesaw aims for at `ps_pa`, m.
pub fn target_amplitude_m(ps_pa: f64) -> f64 {
    (AMPLITUDE_PER_PA_M * ps_pa).clamp(0.0, MAX_AMPLITUDE_M)
}

/// Shortest mucosal travel time τ that [`phonation_threshold_pa`] divides by, s: a fold
/// with no surface wave at all would never phonate, which is no setting to give a
/// player.
const MIN_THRESHOLD_TAU_S: f64 = 1e-4;

/// The phonation threshold pressure of the fold, Pa: the subglottal pressure below which
/// the air cannot make up for the tissue's damping, so the regulated seesaw falls silent.
///
/// Titze's small-amplitude result (Titze 1988, "The physics of small-amplitude
/// oscillation of the vocal folds", JASA 83:1536) is `Pth = (kt·B·c/T)·ξ0`, with B the
/// damping per unit area, c the mucosal wave's speed, T the fold's thickness and ξ0 the
/// prephonatory half-width. In this model's quantities B per unit area is B/S_M, the wave
/// crosses the thickness in τ (c = T/τ, eq. 14), and the half-width at rest is the exit's,
/// X02 + r·X0 (eq. 4 at X1 = 0, where the exit sets the flow of eq. 13):
/// `Pth = kt·B·(X02 + r·X0)/(S_M·τ)`. The damping B therefore acts under the regulated
/// drive, which cancels B's braking itself: more damping, a higher threshold, a softer
/// voice at the same Ps. At the instrument's defaults it is about 58 Pa.
pub fn phonation_threshold_pa(p: &GlottisParams) -> f64 {
    let half_width_m = (p.x02_m + p.r * p.x0_m).max(0.0);
    p.kt * p.b_n_s_per_m * half_width_m / (p.sm_m2 * p.tau_s.max(MIN_THRESHOLD_TAU_S))
}

#[cfg(test)]
mod tests {
    use super::*;

    const FS_HZ: f64 = 96_000.0;

    /// Where 10⁵ plain RK4 steps take `start` in `h_s`: across a jump of the acceleration
    /// such a step errs by at most the jump times its own length, 10⁻¹⁰ s here.
    fn reference_velocity(start: &Glottis, h_s: f64) -> f64 {
        let mut g = start.clone();
        for _ in 0..100_000 {
            g.advance(h_s / 100_000.0);
        }
        g.state().1
    }

    /// Driven folds of both models with the instrument's sealed contact, swinging
    /// through every branch: across each switch, one split step lands where 10⁵ small
    /// steps do, a hundred times closer than one step that is not split. Where the
    /// acceleration jumps (the entry edge of the surface-wave model) an RK4 stage on the
    /// wrong side of it costs most of what not splitting costs.
    #[test]
    fn a_step_split_at_a_switch_lands_where_small_steps_do() {
        let h_s = 1.0 / FS_HZ;
        for model in Model::ALL {
            let p = match model {
                Model::Seesaw => GlottisParams::table2_seesaw(),
                Model::SurfaceWave => GlottisParams::table2_wave(),
            };
            let mut g = Glottis::new(model, p, FS_HZ, 5e-4).unwrap();
            g.set_contact(Contact::Sealed);
            g.set_drive(g.damping_per_mass_per_s() + 10.0);
            let mut fold = Fold::new(g);
            let (mut compared, mut worst) = (0, 0.0f64);
            for _ in 0..20_000 {
                let start = fold.glottis.clone();
                let before = start.switches();
                fold.advance_across_switches(h_s);
                let after = fold.glottis.switches();
                if (0..SWITCHES).all(|k| (before[k].0 > 0.0) == (after[k].0 > 0.0)) {
                    continue;
                }
                let want = reference_velocity(&start, h_s);
                let mut unsplit = start.clone();
                unsplit.advance(h_s);
                let unsplit_error = (unsplit.state().1 - want).abs();
                // Only where not splitting costs far more than the reference's error.
                if unsplit_error > 1e-6 {
                    compared += 1;
                    worst = worst.max((fold.glottis.state().1 - want).abs() / unsplit_error);
                }
            }
            println!(
                "{model}: {compared} split steps, worst error {worst:.1e} of the unsplit one's"
            );
            assert!(compared >= 20, "{model}: {compared} crossings compared");
            assert!(worst <= 0.01, "{model}: a split step errs by {worst:.2} of an unsplit one's");
        }
    }
}
