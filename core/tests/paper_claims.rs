//! The paper's claims, checked on rendered data (Sections 4 and Figs. 3–6).

use fulcrum_core::GlottalSample;
use fulcrum_core::offline::analysis::{self, CycleMetrics};
use fulcrum_core::offline::paper;
use fulcrum_core::offline::simulate::Run;

const RATES_HZ: [f64; 4] = [22_050.0, 44_100.0, 48_000.0, 96_000.0];

/// Renders `seconds` of steady oscillation after `settle_s`.
fn steady(run: &Run, settle_s: f64, seconds: f64) -> Vec<GlottalSample> {
    let s = run.render(settle_s + seconds).unwrap();
    s[(settle_s * run.fs_hz).round() as usize..].to_vec()
}

fn metrics(run: &Run, settle_s: f64) -> CycleMetrics {
    let s = steady(run, settle_s, 1.0);
    analysis::cycle_metrics(&s, run.fs_hz, run.params.x02_m).expect("oscillates")
}

fn column(s: &[GlottalSample], f: impl Fn(&GlottalSample) -> f64) -> Vec<f64> {
    s.iter().map(f).collect()
}

#[test]
fn fig3_pitch_is_independent_of_the_sample_rate_and_below_the_spring_frequency() {
    let f0: Vec<f64> = RATES_HZ.iter().map(|&fs| metrics(&paper::fig3(fs), 0.0).f0_hz).collect();
    let p = paper::fig3(48_000.0).params;
    let spring_hz = (p.k_n_per_m / p.m_kg).sqrt() / (2.0 * std::f64::consts::PI);
    for (fs, f) in RATES_HZ.iter().zip(&f0) {
        println!(
            "fs {fs} Hz: f0 {f:.4} Hz, {:.2}% below sqrt(K/M)/2pi = {spring_hz:.2} Hz",
            100.0 * (1.0 - f / spring_hz)
        );
    }
    for f in &f0 {
        assert!((f / f0[0] - 1.0).abs() < 1e-3, "f0 {f} vs {} at 22.05 kHz", f0[0]);
        assert!((f / spring_hz - 1.0).abs() < 0.10, "f0 {f} vs spring {spring_hz}");
        // The aerodynamic force acts as a softening spring.
        assert!(*f < spring_hz);
    }
}

#[test]
fn fig3_waveform_is_independent_of_the_sample_rate() {
    let period = |fs: f64| {
        let s = steady(&paper::fig3(fs), 0.0, 0.2);
        let x1 = column(&s, |s| s.x1_m);
        let u = column(&s, |s| s.u_m3_per_s);
        let c = analysis::rising_crossings_s(&x1, fs);
        analysis::resample_period(&u, fs, c[1], c[2] - c[1], 256)
    };
    let (slow, fast) = (period(22_050.0), period(96_000.0));
    let r = analysis::correlation(&slow, &fast);
    assert!(r > 0.9999, "one period of U at 22.05 vs 96 kHz correlates at {r}");
}

/// The exit of the seesaw swings against its entry (Fig. 3), which eq. (4) makes so by
/// construction and no measurement of the seesaw can contradict; what can be measured is
/// that the surface-wave model, run by the same integrator, is not in antiphase: its exit
/// follows the entry with the delay of eq. (14), a phase lag of 2π·f0·τ at its own pitch.
#[test]
fn the_surface_wave_exit_lags_its_entry_by_the_mucosal_delay() {
    let fs = 96_000.0;
    let run = paper::fig6_wave(fs);
    let s = steady(&run, 0.5, 0.5);
    let (x1, x2) = (column(&s, |s| s.x1_m), column(&s, |s| s.x2_m));
    let f0 = analysis::f0_hz(&x1, fs).expect("oscillates");
    let period = (fs / f0).round() as usize;
    // The lag of X2 behind X1 at which they correlate best, refined by a parabola.
    let corr = |lag: usize| {
        analysis::correlation(&x1[..x1.len() - period], &x2[lag..x2.len() - period + lag])
    };
    let best = (0..period / 2).max_by(|&a, &b| corr(a).total_cmp(&corr(b))).unwrap();
    let (l, c, r) = (corr(best.saturating_sub(1)), corr(best), corr(best + 1));
    let lag_s = (best as f64 + 0.5 * (l - r) / (l - 2.0 * c + r)) / fs;
    let phase = 2.0 * std::f64::consts::PI * f0 * lag_s;
    let expected = 2.0 * std::f64::consts::PI * f0 * run.params.tau_s;
    println!(
        "surface wave: f0 {f0:.2} Hz, X2 lags X1 by {:.3} ms ({phase:.3} rad), 2π·f0·τ = {expected:.3} rad",
        lag_s * 1e3
    );
    // X2 = X1 − τẊ1 for a sinusoid lags by atan(ωτ) with a gain of √(1 + (ωτ)²); the
    // delay of eq. (14) is its small-angle form.
    let exact = expected.atan();
    assert!((phase - exact).abs() < 0.05 * exact, "phase lag {phase} rad, expected {exact}");
}

#[test]
fn raising_r_raises_the_flow_and_keeps_the_entry_swing() {
    // X2 = −r(X1 − X0) makes the exit's swing r times the entry's by construction; what
    // the paper's Fig. 4 claims beyond it is that the entry swings the same at every r
    // (the force of eq. 12 follows the ratio of the areas, not r) and the flow grows.
    let m: Vec<CycleMetrics> = paper::fig4(48_000.0).iter().map(|r| metrics(r, 0.0)).collect();
    let r = paper::FIG4_R;
    for i in 1..m.len() {
        assert!(m[i].peak_flow_m3_per_s > m[i - 1].peak_flow_m3_per_s, "peak flow, r = {}", r[i]);
    }
    for (i, m_i) in m.iter().enumerate() {
        let x1 = m_i.x1_amplitude_m / m[0].x1_amplitude_m;
        assert!((x1 - 1.0).abs() < 0.02, "X1 amplitude ratio {x1} at r = {}", r[i]);
    }
}

#[test]
fn raising_x0_raises_flow_lengthens_opening_and_closing_shortens_closure_keeps_pitch() {
    let m: Vec<CycleMetrics> = paper::fig5(48_000.0).iter().map(|r| metrics(r, 0.0)).collect();
    for i in 1..m.len() {
        let (a, b) = (&m[i - 1], &m[i]);
        let x0 = paper::FIG5_X0_M[i];
        assert!(b.peak_flow_m3_per_s > a.peak_flow_m3_per_s, "peak flow at X0 = {x0}");
        assert!(b.opening_s > a.opening_s, "opening phase at X0 = {x0}");
        assert!(b.closing_s > a.closing_s, "closing phase at X0 = {x0}");
        assert!(b.closed_s < a.closed_s, "closed phase at X0 = {x0}");
        assert!((b.f0_hz / m[0].f0_hz - 1.0).abs() < 0.02, "f0 {} at X0 = {x0}", b.f0_hz);
    }
}

/// One period of U, from a rising crossing of X1, resampled to 512 points.
fn one_period_of_flow(run: &Run, settle_s: f64) -> (f64, Vec<f64>) {
    let s = steady(run, settle_s, 0.5);
    let x1 = column(&s, |s| s.x1_m);
    let u = column(&s, |s| s.u_m3_per_s);
    let f0 = analysis::f0_hz(&x1, run.fs_hz).unwrap();
    let c = analysis::rising_crossings_s(&x1, run.fs_hz);
    (f0, analysis::resample_period(&u, run.fs_hz, c[2], c[3] - c[2], 512))
}

#[test]
fn fig6_seesaw_matches_the_surface_wave_model() {
    let fs = paper::PAPER_FS_HZ;
    let (f_wave, u_wave) = one_period_of_flow(&paper::fig6_wave(fs), paper::WAVE_SETTLE_S);
    let (f_seesaw, u_seesaw) = one_period_of_flow(&paper::fig6_seesaw(fs).unwrap(), 0.0);
    let r = analysis::aligned_correlation(&u_wave, &u_seesaw);
    println!("f0 wave {f_wave:.3} Hz, seesaw {f_seesaw:.3} Hz; aligned correlation of U {r:.5}");
    assert!((f_seesaw / f_wave - 1.0).abs() < 0.03);
    assert!(r >= 0.95);
}

#[test]
fn surface_wave_reaches_the_same_limit_cycle_from_different_small_starts() {
    let base = paper::fig6_wave(48_000.0);
    let cycles: Vec<CycleMetrics> = [1e-6, 1e-5, 1e-4, -5e-5]
        .iter()
        .map(|&x| metrics(&Run { x1_start_m: x, ..base }, 1.5))
        .collect();
    for m in &cycles {
        let a = &cycles[0];
        assert!((m.f0_hz / a.f0_hz - 1.0).abs() < 1e-4, "f0 {} vs {}", m.f0_hz, a.f0_hz);
        assert!((m.x1_amplitude_m / a.x1_amplitude_m - 1.0).abs() < 1e-3);
        assert!((m.peak_flow_m3_per_s / a.peak_flow_m3_per_s - 1.0).abs() < 1e-3);
    }
}

#[test]
fn seesaw_without_damping_keeps_its_amplitude_and_with_damping_dies_away() {
    let run = paper::fig3(48_000.0);
    let s = run.render(2.0).unwrap();
    let x1 = column(&s, |s| s.x1_m);
    let first = analysis::amplitude(&x1[..48_000]);
    let last = analysis::amplitude(&x1[48_000..]);
    assert!((last / first - 1.0).abs() < 1e-4, "conservative: {first} then {last}");

    let mut damped = run;
    damped.params.b_n_s_per_m = 0.01;
    let s = damped.render(2.0).unwrap();
    let x1 = column(&s, |s| s.x1_m);
    assert!(analysis::amplitude(&x1[88_000..]) < 0.1 * analysis::amplitude(&x1[..4_800]));
}
