//! How a voice renders its period's samples once [`Voice::begin_period`] has taken the
//! period's controls: the tract ringing out after a note, or the source's steps and the
//! tract's (joined sample by sample where the tract's pressure reaches the glottis), and a
//! consonant's airflow sample by sample.

use super::articulation::Articulator;
use super::period::Period;
use super::pressure::{INDEX, PieceInputs, PressureRamp, aimed_swing_m};
use super::source::{SampleDriver, SampleInputs, SourceInputs, VoiceSource};
use super::{DORMANT_PA, DORMANT_SAMPLES, FlowBlock, Voice};
use crate::monitor::ScopeFrame;
use crate::period::CONTROL_PERIOD;

impl Voice {
    /// Renders the next `out.len()` samples of the period (at most what is left of it),
    /// Pa at the listener, into `out`; `flows` is scratch space, and `scope`, if given,
    /// takes the glottis's state after each sample. Never allocates, locks or panics.
    pub(crate) fn render(
        &mut self,
        flows: &mut FlowBlock,
        out: &mut [f64],
        scope: Option<&mut [ScopeFrame]>,
    ) {
        let n = out.len();
        if self.is_asleep() {
            out.fill(0.0);
            return;
        }
        if self.period.ringing {
            self.ring_out(flows, out);
            self.period.pos += n;
        } else {
            self.render_note(flows, out, scope);
        }
        if !out.iter().all(|o| o.is_finite()) {
            // Not reachable with sanitised controls; a voice that ever failed would be
            // silenced and rebuilt from rest rather than poison the mix.
            self.kill();
            self.quiet_samples = DORMANT_SAMPLES;
            out.fill(0.0);
        }
    }

    /// Lets the tract ring out after the note has ended, then sleep: from the sample on
    /// which the tract has been below [`DORMANT_PA`] for [`DORMANT_SAMPLES`] in a row, the
    /// voice renders silence and its tract stands still, wherever the piece ends.
    fn ring_out(&mut self, flows: &mut FlowBlock, out: &mut [f64]) {
        flows.os = self.source.oversampling();
        let mut done = 0;
        while done < out.len() {
            if self.quiet_samples >= DORMANT_SAMPLES {
                out[done..].fill(0.0);
                return;
            }
            // No sample before this many more can put the voice to sleep.
            let chunk = (DORMANT_SAMPLES - self.quiet_samples).min(out.len() - done);
            let part = &mut out[done..done + chunk];
            self.tracts.ring_out(flows, part);
            for &o in part.iter() {
                self.quiet_samples = if o.abs() < DORMANT_PA { self.quiet_samples + 1 } else { 0 };
            }
            done += chunk;
        }
    }

    /// [`render`](Self::render) of a period with a note: the source and the tract.
    fn render_note(
        &mut self,
        flows: &mut FlowBlock,
        out: &mut [f64],
        mut scope: Option<&mut [ScopeFrame]>,
    ) {
        let n = out.len();
        self.quiet_samples = 0;
        flows.os = self.source.oversampling();
        if self.period.coupled {
            // The tract's pressure reaches the glottis on the next sample: one at a time.
            for s in 0..n {
                let pr = self.tracts.sounding().supraglottal_pressure_pa();
                self.source.set_supraglottal_pressure(pr);
                let ps_pa = self.drive_source(flows, 0, 1);
                self.tracts.render(flows, ps_pa, &mut out[s..=s]);
                if let Some(frames) = scope.as_deref_mut() {
                    frames[s] = ScopeFrame::of(&self.glottal_state(), self.key.unwrap_or(0));
                }
            }
        } else {
            if let Some(frames) = scope {
                for (s, frame) in frames.iter_mut().enumerate().take(n) {
                    self.drive_source(flows, s, 1);
                    *frame = ScopeFrame::of(&self.glottal_state(), self.key.unwrap_or(0));
                }
            } else {
                self.drive_source(flows, 0, n);
            }
            self.tracts.render(flows, 0.0, out);
        }
    }

    /// Steps the source through `n` samples into `flows` from index `first` on: the
    /// envelope, the pressure, the aspiration, the source's steps, and, for a consonant,
    /// its airflow ([`drive_airflow`](Self::drive_airflow)). Returns the last sample's
    /// subglottal pressure, Pa (less the oral pressure: what a coupled tube's glottal end
    /// takes).
    #[inline]
    fn drive_source(&mut self, flows: &mut FlowBlock, first: usize, n: usize) -> f64 {
        if self.period.aero {
            flows.frication = true;
            return self.drive_airflow(flows, first, n);
        }
        if flows.frication {
            // A consonant left its noise in the scratch space.
            flows.frication = false;
            flows.frication_pa.fill(0.0);
        }
        let mut inputs = PieceInputs::new();
        self.piece_inputs(n, &mut inputs, &mut flows.gain[first..first + n]);
        let p = self.period;
        let os = flows.os;
        // From one start of the fold to the next, or sample by sample while the geometry
        // moves.
        // A length that moves alone goes with the pressure, sample by sample, into runs
        // as long as when it stands.
        let mut length_m = [0.0; CONTROL_PERIOD];
        let lengths = if p.length_moves {
            for (s, l) in length_m[..n].iter_mut().enumerate() {
                *l = p.length_at(p.fraction(s));
            }
            &length_m[..n]
        } else {
            &[]
        };
        let mut s = 0;
        while s < n {
            let later = inputs.starts & !((2u64 << s) - 1);
            let end =
                if p.geometry_moves { s + 1 } else { (later.trailing_zeros() as usize).min(n) };
            if inputs.starts & (1 << s) != 0 {
                self.source.start(inputs.swing_m[s]);
            }
            if p.geometry_moves {
                self.source.set_checked_params(p.glottis_at(p.fraction(s)));
            }
            let source_inputs = SourceInputs {
                ps_pa: &inputs.ps_pa[s..end],
                swing_m: &inputs.swing_m[s..end],
                gain: &flows.gain[first + s..first + end],
                length_m: lengths.get(s..end).unwrap_or(&[]),
            };
            let own = &mut flows.own[(first + s) * os..(first + end) * os];
            let host = &mut flows.host[first + s..first + end];
            self.source.render(p.f0_hz, source_inputs, own, host);
            s = end;
        }
        self.period.pos += n;
        if n > 0 { inputs.ps_pa[n - 1] } else { 0.0 }
    }

    /// [`drive_source`](Self::drive_source) with a consonant's airflow, sample by sample:
    /// each sample solves the oral pressure Po for the glottis's opening of the step
    /// before (see `articulation`), and the fold is driven by `Ps − Po`: the flow of eq.
    /// (13) and the force of eq. (12) both take the pressure across the glottis. The
    /// regulated seesaw's swing follows the note's pressure scaled by the share of it left
    /// across the glottis, so that it falls silent when `Ps − Po` falls below the phonation
    /// threshold (the physics of voicing in a closure, Stevens 1998 ch. 2), and while the
    /// glottis is abducted past the area where the folds vibrate. Shimmer perturbs the
    /// folds' vibration, so a glottis spread for a voiceless consonant passes none of it on
    /// to the pressure. The turbulence at the glottis joins the flow; the constriction's
    /// goes to `flows.frication_pa`. The source takes the samples in one run
    /// ([`VoiceSource::render_driven`]), asking [`Airflow`] for each.
    fn drive_airflow(&mut self, flows: &mut FlowBlock, first: usize, n: usize) -> f64 {
        let ramp = PressureRamp::of(self);
        ramp.breath(self, &mut flows.gain[first..first + n]);
        let piece = AirflowPiece::of(self, &ramp, n);
        let os = flows.os;
        let Self { source, articulator, period, voiced, .. } = self;
        let mut airflow = Airflow {
            piece: &piece,
            period,
            articulator,
            gain: &flows.gain[first..first + n],
            frication_pa: &mut flows.frication_pa[first..first + n],
            voiced,
            s: 0,
            aspiration_m3_per_s: 0.0,
            ps_pa: 0.0,
        };
        let own = &mut flows.own[first * os..(first + n) * os];
        let host = &mut flows.host[first..first + n];
        source.render_driven(period.f0_hz, n, &mut airflow, own, host);
        let ps_pa = airflow.ps_pa;
        self.period.pos += n;
        ps_pa
    }
}

/// What a consonant's airflow hands the source on each sample of a piece that does not
/// hang on the oral pressure, worked out for the piece before the source steps through it.
struct AirflowPiece {
    /// How far each sample lies through the voice's own period (the airflow's ramps).
    w: [f64; CONTROL_PERIOD],
    /// The note's pressure on each sample before the envelope, Pa: Ps at the note's
    /// velocity with the shimmer that the glottis's spread lets through (a glottis spread
    /// for a voiceless consonant passes none of it on).
    ps_note_pa: [f64; CONTROL_PERIOD],
    /// The envelope's level on each sample.
    level: [f64; CONTROL_PERIOD],
    /// The samples (bit `i` for sample `i`) on which the note is held, and those on which
    /// the glottis is abducted past the area where the folds vibrate.
    held: u64,
    abducted: u64,
}

impl AirflowPiece {
    /// The next `n` samples of `voice`'s period with the pressure's `ramp`; steps the
    /// envelope through them.
    fn of(voice: &mut Voice, ramp: &PressureRamp, n: usize) -> Self {
        let p = &voice.period;
        let mut piece = Self {
            w: [0.0; CONTROL_PERIOD],
            ps_note_pa: [0.0; CONTROL_PERIOD],
            level: [0.0; CONTROL_PERIOD],
            held: 0,
            abducted: 0,
        };
        let (from_m2, to_m2) = p.abduction_m2;
        let samples = piece.w.iter_mut().zip(&mut piece.ps_note_pa).zip(&INDEX[..n]);
        for (i, ((w, ps_note), &k)) in samples.enumerate() {
            *w = ramp.w(k);
            let abduction_m2 = from_m2 + (to_m2 - from_m2) * *w;
            let spread = (abduction_m2 / p.voicing_area_m2).min(1.0);
            let shimmer = ramp.shimmer(k);
            *ps_note = ramp.ps_note(k, shimmer + (1.0 - shimmer) * spread);
            piece.abducted |= u64::from(abduction_m2 >= p.voicing_area_m2) << i;
        }
        voice.articulator.geometry(&piece.w[..n]);
        piece.held = voice.envelope.levels(&mut piece.level[..n]);
        piece
    }
}

/// A consonant's airflow handing the source each sample's inputs
/// ([`Voice::drive_airflow`]).
struct Airflow<'a> {
    piece: &'a AirflowPiece,
    period: &'a Period,
    articulator: &'a mut Articulator,
    /// The breath's factor on each sample's flow, and the frication of each, Pa.
    gain: &'a [f64],
    frication_pa: &'a mut [f64],
    voiced: &'a mut bool,
    /// The sample whose inputs were handed last, its aspiration as a flow, m³/s, and the
    /// pressure across the glottis, Pa.
    s: usize,
    aspiration_m3_per_s: f64,
    ps_pa: f64,
}

impl SampleDriver for Airflow<'_> {
    #[inline(always)]
    fn inputs(&mut self, source: &mut VoiceSource) -> SampleInputs {
        let (s, p, piece) = (self.s, self.period, self.piece);
        let (ps_note, level) = (piece.ps_note_pa[s], piece.level[s]);
        let held = piece.held >> s & 1 != 0;
        let ps_lungs = ps_note * level * level;
        let air = self.articulator.sample(ps_lungs, source.observe().a2_m2, (s, piece.w[s]));
        let ps_pa = (ps_lungs - air.po_pa).max(0.0);
        let share = if ps_lungs > 0.0 { ps_pa / ps_lungs } else { 1.0 };
        let above_pa = ps_note * share - p.threshold_pa;
        let above_pa = if piece.abducted >> s & 1 != 0 { above_pa.min(0.0) } else { above_pa };
        let swing_m = aimed_swing_m(above_pa, level, held);
        let voiced = above_pa > 0.0;
        // Started again whenever it stands nearly still while the pressure across it is
        // above the threshold: a fold that voiced weakly into a closure would else grow
        // back from a tiny swing at the drive's slow rate.
        let started = held && voiced && source.start_in_place(swing_m);
        *self.voiced = voiced;
        let moved = hand_geometry(p, source, s);
        self.aspiration_m3_per_s = air.aspiration_m3_per_s;
        self.frication_pa[s] = air.frication_pa;
        self.ps_pa = ps_pa;
        SampleInputs { ps_pa, swing_m, gain: self.gain[s], moved: started || moved }
    }

    #[inline(always)]
    fn take(&mut self, own: &mut [f64], host: &mut f64) {
        let (u, gain) = (self.aspiration_m3_per_s, self.gain[self.s]);
        *host += u;
        own.iter_mut().for_each(|x| *x += u * gain);
        self.s += 1;
    }
}

/// Hands the fold what moves of its geometry for the `s`-th sample from the period's
/// position: every parameter the flow reads at once, or the length alone. Whether it
/// handed anything.
#[inline]
fn hand_geometry(p: &Period, source: &mut VoiceSource, s: usize) -> bool {
    if !(p.geometry_moves || p.length_moves) {
        return false;
    }
    let fraction = p.fraction(s);
    if p.geometry_moves {
        source.set_checked_params(p.glottis_at(fraction));
    } else {
        source.set_checked_length_m(p.length_at(fraction));
    }
    true
}
