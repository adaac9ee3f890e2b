//! Formant measurement from a tract's impulse response, for tests and reports (offline:
//! allocates freely).
//!
//! The impulse response of a linear tract is transformed with a zero-padded FFT; the
//! formants are the local maxima of its magnitude, refined by parabolic interpolation of
//! the log magnitude around each maximum. Since the tracts output the radiated pressure
//! `∝ dU/dt`, the spectrum is first divided by the frequency to measure the resonances
//! of the flow transfer function U_lips/U_glottis, as formants are defined (Fant 1960).

use core::f64::consts::PI;

/// The first `n` output samples of `tick` for a unit impulse input (1 at sample 0).
pub fn impulse_response(mut tick: impl FnMut(f64) -> f64, n: usize) -> Vec<f64> {
    (0..n).map(|i| tick(if i == 0 { 1.0 } else { 0.0 })).collect()
}

/// Magnitude of the DFT of `x` zero-padded to `n_fft` (a power of two, at least
/// `x.len()`), bins 0 to `n_fft/2`. Bin `i` is at `i·fs/n_fft`.
pub fn magnitude_spectrum(x: &[f64], n_fft: usize) -> Vec<f64> {
    let n = n_fft.next_power_of_two().max(x.len().next_power_of_two());
    let mut re = vec![0.0; n];
    let mut im = vec![0.0; n];
    re[..x.len()].copy_from_slice(x);
    fft(&mut re, &mut im);
    (0..=n / 2).map(|i| re[i].hypot(im[i])).collect()
}

/// In-place iterative radix-2 FFT (`re.len()` must be a power of two).
pub(crate) fn fft(re: &mut [f64], im: &mut [f64]) {
    let n = re.len();
    let mut j = 0;
    for i in 1..n {
        let mut bit = n >> 1;
        while j & bit != 0 {
            j ^= bit;
            bit >>= 1;
        }
        j |= bit;
        if i < j {
            re.swap(i, j);
            im.swap(i, j);
        }
    }
    let mut len = 2;
    while len <= n {
        let w = -2.0 * PI / len as f64;
        // Each twiddle factor once per stage, for every butterfly that uses it (the
        // butterflies of a stage are independent, so their order does not matter).
        for k in 0..len / 2 {
            let (s, c) = (w * k as f64).sin_cos();
            for start in (0..n).step_by(len) {
                let (a, b) = (start + k, start + k + len / 2);
                let (xr, xi) = (re[b] * c - im[b] * s, re[b] * s + im[b] * c);
                re[b] = re[a] - xr;
                im[b] = im[a] - xi;
                re[a] += xr;
                im[a] += xi;
            }
        }
        len <<= 1;
    }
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
pub(crate) trait TakeWhileMin {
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
