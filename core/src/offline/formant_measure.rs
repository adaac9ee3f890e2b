//! Formant measurement from a tract's impulse response, for tests and reports (offline:
//! allocates freely).
//!
//! The impulse response of a linear tract is transformed with a zero-padded FFT; the
//! formants are the local maxima of its magnitude, refined by parabolic interpolation of
//! the log magnitude around each maximum. Since the tracts output the radiated pressure
//! `∝ dU/dt`, the spectrum is first divided by the frequency to measure the resonances
//! of the flow transfer function U_lips/U_glottis, as formants are defined (Fant 1960).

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
    let mut out = Vec::new();
    for i in 2..top {
        if !(db[i] > db[i - 1] && db[i] >= db[i + 1]) {
            continue;
        }
        let left_min = db[..i].iter().rev().take_while_min();
        let right_min = db[i + 1..].iter().take_while_min();
        if db[i] - left_min.max(right_min) < min_prominence_db {
            continue;
        }
        let (a, b, c) = (db[i - 1], db[i], db[i + 1]);
        let denom = a - 2.0 * b + c;
        let offset = if denom.abs() > 1e-300 { 0.5 * (a - c) / denom } else { 0.0 };
        out.push((i as f64 + offset) * df);
    }
    out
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
    use core::f64::consts::PI;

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
