//! Formant measurement from a tract's impulse response, for tests and reports (offline:
//! allocates freely).
//!
//! The impulse response of a linear tract is transformed with a zero-padded FFT; the
//! formants are the local maxima of its magnitude, refined by parabolic interpolation of
//! the log magnitude around each maximum. Since the tracts output the radiated pressure
//! `∝ dU/dt`, the spectrum is first divided by the frequency to measure the resonances
//! of the flow transfer function U_lips/U_glottis, as formants are defined (Fant 1960).

use core::f64::consts::PI;

use crate::dsp::fft::magnitude_spectrum;

/// The first `n` output samples of `tick` for a unit impulse input (1 at sample 0).
pub fn impulse_response(mut tick: impl FnMut(f64) -> f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| tick(if i == 0 { 1.0 } else { 0.0 })).collect()
}

/// Resonance peaks of the impulse response `ir` at `fs_hz` below `max_hz`, ascending, Hz.
///
/// With `radiated` true, `ir` is taken to be a radiated pressure (`∝ dU/dt`) and the
/// spectrum is divided by the frequency before the peaks are picked. Peaks less than
/// `min_prominence_db` above the lower of the two minima beside them are skipped.
pub fn resonances_hz(
    ir: &[f64],
    fs_hz: f64,
    max_hz: f64,
    radiated: bool,
    min_prominence_db: f64,
) -> Vec<f64> {
    let n_fft = (1usize << 16).max(ir.len().next_power_of_two());
    let mag = magnitude_spectrum(ir, n_fft);
    let df = fs_hz / n_fft as f64;
    let db: Vec<f64> = mag
        .iter()
        .enumerate()
        .map(|(i, &m)| {
            let f = (i as f64 * df).max(df);
            let m = if radiated { m / f } else { m };
            20.0 * m.max(1e-300).log10()
        })
        .collect();
    let top = ((max_hz / df) as usize).min(db.len() - 2);
    peaks(&db, 2..top, min_prominence_db).into_iter().map(|(_, x)| x * df).collect()
}

/// The local maxima of the level `db` at indices in `range`, each at least
/// `min_prominence_db` above the lower of the minima beside it (walking away while the
/// level falls, also beyond `range`): `(index, index refined by a parabola through the
/// maximum and its neighbours)`.
pub(crate) fn peaks(
    db: &[f64],
    range: core::ops::Range<usize>,
    min_prominence_db: f64,
) -> Vec<(usize, f64)> {
    let (lo, hi) = (range.start.max(1), range.end.min(db.len().saturating_sub(1)));
    (lo..hi)
        .filter(|&i| db[i] > db[i - 1] && db[i] >= db[i + 1])
        .filter(|&i| {
            let left = db[..i].iter().rev().take_while_min();
            let right = db[i + 1..].iter().take_while_min();
            db[i] - left.max(right) >= min_prominence_db
        })
        .map(|i| {
            let (a, b, c) = (db[i - 1], db[i], db[i + 1]);
            let denom = a - 2.0 * b + c;
            let offset = if denom.abs() > 1e-300 { 0.5 * (a - c) / denom } else { 0.0 };
            (i, i as f64 + offset)
        })
        .collect()
}

/// Formants of a rendered, voiced, steady signal `x` at `fs_hz` by linear prediction,
/// ascending, Hz, below `max_hz` (at most a quarter of the analysis rate).
///
/// The classic autocorrelation method (Markel & Gray 1976, "Linear Prediction of
/// Speech"; Rabiner & Schafer 1978, ch. 8): the signal is low-passed at 5.5 kHz (a
/// Blackman-windowed sinc) and taken down to about 12 kHz, pre-emphasised
/// (`x[n] − 0.97·x[n−1]`), cut into Hamming-windowed frames of 40 ms every 10 ms, and each
/// frame's predictor of order `order` found by the Levinson-Durbin recursion. The
/// envelopes `1/|A(f)|²` of the frames are averaged in dB and its peaks (at least
/// `min_prominence_db` above the lower minimum beside them) are the formants. Like every
/// such tracker it sees the envelope only where the harmonics sample it: meant for low
/// notes (a harmonic every 100–150 Hz).
pub fn lpc_formants_hz(
    x: &[f64],
    fs_hz: f64,
    order: usize,
    max_hz: f64,
    min_prominence_db: f64,
) -> Vec<f64> {
    let factor = ((fs_hz / 12_000.0).floor() as usize).max(1);
    let rate = fs_hz / factor as f64;
    let y = decimate_for_analysis(x, fs_hz, factor);
    let emphasised: Vec<f64> = y.windows(2).map(|w| w[1] - 0.97 * w[0]).collect();
    let frame = (0.04 * rate) as usize;
    let hop = (0.01 * rate) as usize;
    let window: Vec<f64> = (0..frame)
        .map(|n| 0.54 - 0.46 * (2.0 * PI * n as f64 / (frame - 1) as f64).cos())
        .collect();
    let df = 2.0;
    let top = max_hz.min(0.45 * rate);
    let bins = (top / df) as usize;
    let mut mean_db = vec![0.0; bins + 1];
    let mut frames = 0;
    let mut start = 0;
    while start + frame <= emphasised.len() {
        let w: Vec<f64> =
            emphasised[start..start + frame].iter().zip(&window).map(|(a, b)| a * b).collect();
        if let Some(a) = levinson(&autocorrelation(&w, order)) {
            for (i, m) in mean_db.iter_mut().enumerate() {
                let omega = 2.0 * PI * i as f64 * df / rate;
                let (mut re, mut im) = (0.0, 0.0);
                for (k, ak) in a.iter().enumerate() {
                    re += ak * (omega * k as f64).cos();
                    im -= ak * (omega * k as f64).sin();
                }
                *m -= 10.0 * (re * re + im * im).max(1e-300).log10();
            }
            frames += 1;
        }
        start += hop;
    }
    if frames == 0 {
        return Vec::new();
    }
    let mean_db: Vec<f64> = mean_db.iter().map(|d| d / frames as f64).collect();
    peaks(&mean_db, 2..bins, min_prominence_db).into_iter().map(|(_, x)| x * df).collect()
}

/// `x` low-passed at 5.5 kHz and kept one sample in `factor`.
fn decimate_for_analysis(x: &[f64], fs_hz: f64, factor: usize) -> Vec<f64> {
    if factor == 1 {
        return x.to_vec();
    }
    let half = 8 * factor;
    let cutoff = 5_500.0 / fs_hz;
    let taps: Vec<f64> = (0..=2 * half)
        .map(|n| {
            let t = n as f64 - half as f64;
            let sinc =
                if t == 0.0 { 2.0 * cutoff } else { (2.0 * PI * cutoff * t).sin() / (PI * t) };
            let w = 0.42 - 0.5 * (PI * n as f64 / half as f64).cos()
                + 0.08 * (2.0 * PI * n as f64 / half as f64).cos();
            sinc * w
        })
        .collect();
    (half..x.len().saturating_sub(half))
        .step_by(factor)
        .map(|c| taps.iter().enumerate().map(|(n, h)| h * x[c + n - half]).sum())
        .collect()
}

/// Autocorrelation of `x` at lags 0..=`order`.
fn autocorrelation(x: &[f64], order: usize) -> Vec<f64> {
    (0..=order).map(|k| x[k..].iter().zip(x).map(|(a, b)| a * b).sum()).collect()
}

/// The predictor `A(z) = 1 + a1·z⁻¹ + …` of the autocorrelation `r` (Levinson-Durbin);
/// `None` for a silent frame.
fn levinson(r: &[f64]) -> Option<Vec<f64>> {
    if r[0].is_nan() || r[0] <= 0.0 {
        return None;
    }
    let p = r.len() - 1;
    let mut a = vec![0.0; p + 1];
    a[0] = 1.0;
    let mut e = r[0];
    for i in 1..=p {
        let acc: f64 = (1..i).map(|j| a[j] * r[i - j]).sum::<f64>() + r[i];
        let k = -acc / e;
        let prev = a.clone();
        for j in 1..i {
            a[j] = prev[j] + k * prev[i - j];
        }
        a[i] = k;
        e *= 1.0 - k * k;
        if e <= 0.0 {
            return None;
        }
    }
    Some(a)
}

/// The minimum reached walking away from a peak while the curve keeps falling.
trait TakeWhileMin {
    fn take_while_min(self) -> f64;
}

impl<'a, I: Iterator<Item = &'a f64>> TakeWhileMin for I {
    fn take_while_min(self) -> f64 {
        let mut last = f64::INFINITY;
        for &x in self {
            if x > last {
                break;
            }
            last = x;
        }
        last
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_two_pole_resonance() {
        let fs = 16_000.0;
        let (f, b) = (1234.0, 60.0);
        let r = (-PI * b / fs).exp();
        let w = 2.0 * PI * f / fs;
        let (a1, a2) = (-2.0 * r * w.cos(), r * r);
        let (mut y1, mut y2) = (0.0, 0.0);
        let ir = impulse_response(
            |x| {
                let y = x - a1 * y1 - a2 * y2;
                y2 = y1;
                y1 = y;
                y
            },
            16_000,
        );
        let peaks = resonances_hz(&ir, fs, 4000.0, false, 3.0);
        assert_eq!(peaks.len(), 1, "{peaks:?}");
        // The magnitude peak of a two-pole resonator lies a little below its pole
        // frequency: f·√(1 − (B/2F)²)·… — within 0.1% at this bandwidth.
        assert!((peaks[0] - f).abs() < 0.002 * f, "{peaks:?}");
    }
}
