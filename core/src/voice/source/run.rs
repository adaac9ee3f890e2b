//! The source through a run of samples: [`VoiceSource::render`], the voice's per-sample
//! path. The same steps as [`VoiceSource::sample`] sample by sample, with what holds for
//! the run (the oversampling, the corners, the decimator, the step and the drive) taken
//! once instead of on every sample.

use super::{DIVERGED_M, STALL_PERIODS, VoiceSource, decimator_index};
use crate::glottis::ParamId;

/// The inputs of [`VoiceSource::render`] for each sample of a run: the subglottal pressure,
/// Pa, the swing the regulated seesaw aims for, m, and the factor on the flow (the breath),
/// as [`VoiceSource::sample`] takes them; and the fold's length L, m, if it moves (empty
/// while it stands).
#[derive(Clone, Copy, Debug)]
pub(crate) struct SourceInputs<'a> {
    pub ps_pa: &'a [f64],
    pub swing_m: &'a [f64],
    pub gain: &'a [f64],
    pub length_m: &'a [f64],
}

impl SourceInputs<'_> {
    /// Hands the fold sample `s`'s length, if it moves.
    #[inline(always)]
    fn length_into(&self, source: &mut VoiceSource, s: usize) {
        if let Some(&l) = self.length_m.get(s) {
            source.set_checked_length_m(l);
        }
    }
}

/// One sample's inputs from a [`SampleDriver`]: as [`SourceInputs`] holds them, and whether
/// the driver started the fold in place or handed it its geometry before the sample (so
/// that the run takes the drive and the step anew).
#[derive(Clone, Copy, Debug)]
pub(crate) struct SampleInputs {
    pub ps_pa: f64,
    pub swing_m: f64,
    pub gain: f64,
    pub moved: bool,
}

/// What drives [`VoiceSource::render_driven`] where each sample's inputs follow from the
/// source's latest state (a consonant's airflow: the oral pressure from the glottis's
/// opening of the sample before), and takes each sample's flow.
pub(crate) trait SampleDriver {
    /// The next sample's inputs, from the source as the last sample left it.
    fn inputs(&mut self, source: &mut VoiceSource) -> SampleInputs;
    /// The sample's steps (`own`, times the gain) and its decimated flow (`host`).
    fn take(&mut self, own: &mut [f64], host: &mut f64);
}

/// What holds for a run of samples, taken once (and again where the fold moves).
struct Run {
    os: usize,
    blamp: bool,
    decimating: bool,
    decimator: usize,
    stall_s: f64,
    ps_max: f64,
    /// The step at the own pitch: it follows a new tuning correction from the sample
    /// after the cycle that made it.
    h_s: f64,
    retune: bool,
}

impl VoiceSource {
    /// [`sample`](Self::sample) for each sample of `inputs` at the pitch `f0_hz`: the
    /// steps of sample `s` into `own[s·os..(s + 1)·os]` and its decimated flow into
    /// `host[s]`. The same arithmetic in the same order, so the same output bit for bit.
    /// Never allocates, locks or panics.
    pub(crate) fn render(
        &mut self,
        f0_hz: f64,
        inputs: SourceInputs<'_>,
        own: &mut [f64],
        host: &mut [f64],
    ) {
        let n = inputs.ps_pa.len().min(inputs.swing_m.len()).min(inputs.gain.len());
        let os = self.oversampling();
        let n = n.min(host.len()).min(own.len() / os);
        let mut s = 0;
        while s < n {
            if self.fade > 0.0 {
                // A change of model fades out: two folds, sample by sample.
                let own = &mut own[s * os..(s + 1) * os];
                let (ps, swing, gain) = (inputs.ps_pa[s], inputs.swing_m[s], inputs.gain[s]);
                inputs.length_into(self, s);
                host[s] = self.sample(f0_hz, ps, swing, gain, own);
                s += 1;
                continue;
            }
            let inputs = SourceInputs {
                ps_pa: &inputs.ps_pa[s..n],
                swing_m: &inputs.swing_m[s..n],
                gain: &inputs.gain[s..n],
                length_m: inputs.length_m.get(s..n).unwrap_or(&[]),
            };
            let (own, host) = (&mut own[s * os..n * os], &mut host[s..n]);
            if self.coupled {
                self.run::<true>(f0_hz, inputs, own, host);
            } else {
                self.run::<false>(f0_hz, inputs, own, host);
            }
            s = n;
        }
    }

    /// [`render`](Self::render) of `n` samples whose inputs `driver` hands the source one
    /// at a time, each after the sample before: the same steps as a run of
    /// [`render`](Self::render) calls of one sample each, bit for bit, with what holds
    /// for the run taken once (and again after the driver moved the fold). Never
    /// allocates, locks or panics.
    pub(crate) fn render_driven<D: SampleDriver>(
        &mut self,
        f0_hz: f64,
        n: usize,
        driver: &mut D,
        own: &mut [f64],
        host: &mut [f64],
    ) {
        let os = self.oversampling();
        let n = n.min(host.len()).min(own.len() / os);
        let mut run = self.begin_run(f0_hz);
        for (own, host) in own.chunks_exact_mut(os).zip(host).take(n) {
            let SampleInputs { ps_pa, swing_m, gain, moved } = driver.inputs(self);
            if self.fade > 0.0 {
                // A change of model fades out: two folds, sample by sample.
                *host = self.sample(f0_hz, ps_pa, swing_m, gain, own);
                run = self.begin_run(f0_hz);
            } else {
                if moved {
                    run = self.begin_run(f0_hz);
                }
                if self.coupled {
                    self.run_sample::<true>(&mut run, f0_hz, (ps_pa, swing_m, gain), own, host);
                } else {
                    self.run_sample::<false>(&mut run, f0_hz, (ps_pa, swing_m, gain), own, host);
                }
            }
            driver.take(own, host);
        }
    }

    /// What holds for a run from here: the oversampling, the corners, the decimator, the
    /// stall's time, the drive and the step.
    #[inline(always)]
    fn begin_run(&mut self, f0_hz: f64) -> Run {
        let os = self.oversampling();
        self.fold.glottis.set_drive(self.drive_per_s());
        Run {
            os,
            blamp: self.settings.quality.blamp,
            decimating: os > 1 && self.decimating,
            decimator: decimator_index(os),
            stall_s: STALL_PERIODS * self.linear_period_s,
            ps_max: ParamId::Ps.spec().max,
            h_s: self.step_at(f0_hz, os),
            retune: false,
        }
    }

    /// [`render`](Self::render) of samples with one fold sounding, compiled apart for a
    /// fold that feels a tract's pressure (`COUPLED`) and one that does not.
    #[inline(always)]
    fn run<const COUPLED: bool>(
        &mut self,
        f0_hz: f64,
        inputs: SourceInputs<'_>,
        own: &mut [f64],
        host: &mut [f64],
    ) {
        let mut run = self.begin_run(f0_hz);
        let samples = inputs.ps_pa.iter().zip(inputs.swing_m).zip(inputs.gain);
        for (i, (((&ps_pa, &swing_m), &gain), (own, host))) in
            samples.zip(own.chunks_exact_mut(run.os).zip(host)).enumerate()
        {
            inputs.length_into(self, i);
            self.run_sample::<COUPLED>(&mut run, f0_hz, (ps_pa, swing_m, gain), own, host);
        }
    }

    /// One sample of a run: the subglottal pressure, the swing aimed for and the factor
    /// on the flow `(ps_pa, swing_m, gain)`, the steps into `own` and the decimated flow
    /// into `host`.
    #[inline(always)]
    fn run_sample<const COUPLED: bool>(
        &mut self,
        run: &mut Run,
        f0_hz: f64,
        (ps_pa, swing_m, gain): (f64, f64, f64),
        own: &mut [f64],
        host: &mut f64,
    ) {
        if run.retune {
            run.h_s = self.step_at(f0_hz, run.os);
            run.retune = false;
        }
        let h_s = run.h_s;
        // Within Ps's range; a NaN (never made by checked controls) would be 0.
        self.fold.glottis.set_checked_pressure(ps_pa.max(0.0).min(run.ps_max));
        let mut sub = 0.0;
        for slot in own.iter_mut() {
            sub = self.fold.step(h_s, run.blamp);
            let (x1, _) = self.fold.glottis.state();
            if COUPLED {
                self.measure_coupling(h_s);
            }
            if let Some(cycle) = self.tracker.track(x1, h_s) {
                self.on_cycle(cycle, swing_m);
                self.fold.glottis.set_drive(self.drive_per_s());
                run.retune = true;
            } else if self.tracker.since_crossing_s > run.stall_s {
                let swing_now_m = self.tracker.restart(x1);
                self.regulate(swing_now_m, run.stall_s, swing_m);
                self.fold.glottis.set_drive(self.drive_per_s());
            }
            *slot = sub * gain;
            if run.decimating {
                self.decimators[run.decimator].push(sub);
            }
        }
        self.last_flow_m3_per_s = sub;
        let (x1, _) = self.fold.glottis.state();
        // False for a NaN too.
        let within = x1.abs() <= DIVERGED_M;
        if !within {
            // Not reached with parameters in their ranges; should a fold ever run away, it
            // goes back to rest instead of staying lost, and the sample is 0.
            self.rest();
            own.fill(0.0);
            *host = 0.0;
            self.fold.glottis.set_drive(self.drive_per_s());
            return;
        }
        self.fold.glottis.flush_tiny();
        *host = if run.decimating {
            self.decimators[run.decimator].output()
        } else if run.os == 1 {
            sub
        } else {
            0.0
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::glottis::Model;
    use crate::voice::source::{SourceSettings, target_amplitude_m};

    const FS: f64 = 48_000.0;
    const F0: f64 = 220.0;

    /// A driver whose pressure follows the fold's latest exit area, as a consonant's
    /// airflow does, and which starts the fold in place and moves its stiffness now and
    /// then.
    struct Follow {
        i: usize,
    }

    impl SampleDriver for Follow {
        fn inputs(&mut self, source: &mut VoiceSource) -> SampleInputs {
            let i = self.i;
            self.i += 1;
            let ps_pa = 800.0 - 2e6 * source.observe().a2_m2.max(0.0);
            let swing_m = target_amplitude_m(ps_pa);
            let started = i % 500 == 0 && source.start_in_place(swing_m);
            let moved = i % 97 == 0;
            if moved {
                let mut params = source.settings().params;
                params.k_n_per_m = 80.0 + (i % 7) as f64;
                source.set_checked_params(params);
            }
            SampleInputs { ps_pa, swing_m, gain: 0.9, moved: started || moved }
        }

        fn take(&mut self, own: &mut [f64], host: &mut f64) {
            *host += 1e-6;
            own.iter_mut().for_each(|x| *x += 1e-6);
        }
    }

    /// `render_driven` over control periods gives, bit for bit, what `render` gives one
    /// sample at a time with the same inputs, uncoupled and coupled, through restarts,
    /// moves of K and a change of model that fades.
    #[test]
    fn a_driven_run_is_its_samples_rendered_one_by_one() {
        for coupled in [false, true] {
            let mut driven = VoiceSource::new(SourceSettings::default(), FS).unwrap();
            driven.set_coupled(coupled);
            driven.start(target_amplitude_m(800.0));
            let mut single = driven.clone();
            let os = driven.oversampling();
            let (mut a, mut b) = (Follow { i: 0 }, Follow { i: 0 });
            let (mut own_a, mut own_b) = (vec![0.0; 32 * os], vec![0.0; os]);
            let (mut host_a, mut host_b) = ([0.0; 32], [0.0]);
            for period in 0..300 {
                if period == 150 {
                    driven.set_model(Model::SurfaceWave);
                    single.set_model(Model::SurfaceWave);
                }
                driven.render_driven(F0, 32, &mut a, &mut own_a, &mut host_a);
                for s in 0..32 {
                    let SampleInputs { ps_pa, swing_m, gain, .. } = b.inputs(&mut single);
                    let inputs = SourceInputs {
                        ps_pa: &[ps_pa],
                        swing_m: &[swing_m],
                        gain: &[gain],
                        length_m: &[],
                    };
                    single.render(F0, inputs, &mut own_b, &mut host_b);
                    b.take(&mut own_b, &mut host_b[0]);
                    let at = format!("coupled {coupled}, period {period}, sample {s}");
                    assert_eq!(host_a[s].to_bits(), host_b[0].to_bits(), "{at}");
                    for (x, y) in own_a[s * os..(s + 1) * os].iter().zip(&own_b) {
                        assert_eq!(x.to_bits(), y.to_bits(), "{at}");
                    }
                }
            }
            // Still voicing at the end: the flow pulses.
            let (lo, hi) =
                own_a.iter().fold((f64::MAX, f64::MIN), |(l, h), &x| (l.min(x), h.max(x)));
            assert!(hi - lo > 1e-5, "coupled {coupled}: flow from {lo:e} to {hi:e} m³/s");
        }
    }
}
