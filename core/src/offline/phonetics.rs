//! Phonetic measurements on rendered speech: where the voice is voiced, where a stop's
//! closure is silent and where its burst comes, and the voice onset time between them
//! (Lisker & Abramson 1964: from the release to the first glottal pulse). Offline only.

use super::analysis::{db, rms};

/// The hop of the short-time measurements, s.
const HOP_S: f64 = 0.001;

/// The level that stands for digital silence, dB.
const SILENT_DB: f64 = -300.0;

/// The periodicity from which a window counts as voiced.
const VOICED_PERIODICITY: f64 = 0.9;

/// The levels of `x` in windows of `window_s` every millisecond, dB re full scale: the
/// i-th covers `[i ms, i ms + window_s)`.
pub fn short_time_levels_db(x: &[f64], fs_hz: f64, window_s: f64) -> Vec<f64> {
    let window = ((window_s * fs_hz).round() as usize).max(1);
    let hop = (HOP_S * fs_hz).max(1.0);
    let mut out = Vec::new();
    let mut i = 0;
    loop {
        let start = (i as f64 * hop).round() as usize;
        if start + window > x.len() {
            return out;
        }
        out.push(db(rms(&x[start..start + window])));
        i += 1;
    }
}

/// How periodic `x` is at `f0_hz` over two periods from `start`: the largest normalised
/// autocorrelation at a lag within ±20% of the period (1 for a periodic signal, near 0 for
/// noise), and 0 where the signal is silent or the window runs past its end.
pub fn periodicity(x: &[f64], fs_hz: f64, f0_hz: f64, start: usize) -> f64 {
    let period = fs_hz / f0_hz;
    let n = (2.0 * period).round() as usize;
    let (lo, hi) = ((0.8 * period).floor() as usize, (1.2 * period).ceil() as usize);
    if start + n + hi > x.len() || lo == 0 {
        return 0.0;
    }
    let a = &x[start..start + n];
    let energy_a: f64 = a.iter().map(|v| v * v).sum();
    (lo..=hi)
        .map(|lag| {
            let b = &x[start + lag..start + lag + n];
            let energy_b: f64 = b.iter().map(|v| v * v).sum();
            let dot: f64 = a.iter().zip(b).map(|(p, q)| p * q).sum();
            let norm = (energy_a * energy_b).sqrt();
            if norm > 0.0 { dot / norm } else { 0.0 }
        })
        .fold(0.0, f64::max)
}

/// Whether `x` is voiced at `f0_hz` from `start`: periodic at its pitch (a periodicity of
/// at least 0.9) and loud (within `floor_db` of `reference_db`, the level of the voice
/// elsewhere, in windows of two periods), so that a tract still ringing at its formants or
/// a residue far down is not taken for voice.
fn voiced(
    x: &[f64],
    fs_hz: f64,
    f0_hz: f64,
    start: usize,
    reference_db: f64,
    floor_db: f64,
) -> bool {
    let n = (2.0 * fs_hz / f0_hz).round() as usize;
    start + n <= x.len()
        && db(rms(&x[start..start + n])) >= reference_db - floor_db
        && periodicity(x, fs_hz, f0_hz, start) >= VOICED_PERIODICITY
}

/// The first instant at or after `from_s` (s) from which `x` stays voiced at `f0_hz` for
/// three periods: the onset of voicing, s. `reference_db` is the voice's level (two-period
/// windows) and `floor_db` how far below it voicing may lie. The instant is the start of
/// the first of the voiced windows, stepped by 1 ms; `None` if the voice never starts.
pub fn voicing_onset_s(
    x: &[f64],
    fs_hz: f64,
    f0_hz: f64,
    from_s: f64,
    reference_db: f64,
    floor_db: f64,
) -> Option<f64> {
    let hop = (HOP_S * fs_hz).max(1.0);
    let period = fs_hz / f0_hz;
    let first = (from_s * fs_hz).max(0.0) as usize;
    let mut k = 0usize;
    loop {
        let start = first + (k as f64 * hop) as usize;
        if start + (5.0 * period) as usize > x.len() {
            return None;
        }
        let sustained = (0..3).all(|p| {
            let at = start + (p as f64 * period) as usize;
            voiced(x, fs_hz, f0_hz, at, reference_db, floor_db)
        });
        if sustained {
            return Some(start as f64 / fs_hz);
        }
        k += 1;
    }
}

/// The longest stretch within `from_s..to_s` (s) where the level in 5 ms windows stays at
/// least `below_db` under `reference_db`: a closure's silence, as (start, length), s.
pub fn quiet_stretch_s(
    x: &[f64],
    fs_hz: f64,
    from_s: f64,
    to_s: f64,
    reference_db: f64,
    below_db: f64,
) -> (f64, f64) {
    let levels = short_time_levels_db(x, fs_hz, 0.005);
    let (from, to) = ((from_s / HOP_S) as usize, ((to_s / HOP_S) as usize).min(levels.len()));
    let (mut best, mut run_start, mut run) = ((0.0, 0.0), 0, 0usize);
    for (i, &l) in levels.iter().enumerate().take(to).skip(from) {
        if l <= reference_db - below_db {
            if run == 0 {
                run_start = i;
            }
            run += 1;
            // The windows of the run cover 5 ms more than their starts.
            let length = (run - 1) as f64 * HOP_S + 0.005;
            if length > best.1 {
                best = (run_start as f64 * HOP_S, length);
            }
        } else {
            run = 0;
        }
    }
    best
}

/// A stop's burst: the first instant within `from_s..to_s` (s) where the level of `x`'s
/// first difference (which favours the burst's high frequencies over the voice bar's low
/// ones) in 1 ms windows rises `rise_db` above the quietest it has been since `from_s`,
/// s. `None` if it never does.
pub fn burst_s(x: &[f64], fs_hz: f64, from_s: f64, to_s: f64, rise_db: f64) -> Option<f64> {
    let d: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let levels = short_time_levels_db(&d, fs_hz, 0.001);
    let (from, to) = ((from_s / HOP_S) as usize, ((to_s / HOP_S) as usize).min(levels.len()));
    let mut quietest = f64::INFINITY;
    for (i, &l) in levels.iter().enumerate().take(to).skip(from) {
        // Digital silence counts as far down, not as −∞.
        let l = l.max(SILENT_DB);
        quietest = quietest.min(l);
        if l >= quietest + rise_db {
            return Some(i as f64 * HOP_S);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsp::Noise;

    const FS: f64 = 48_000.0;

    /// 0.1 s of a 200 Hz tone, 50 ms of silence, a 1 ms click, 40 ms of noise, then the
    /// tone again.
    fn vcv() -> Vec<f64> {
        let tone = |n: usize| {
            (0..n)
                .map(|i| {
                    let t = i as f64 / FS * 200.0 * core::f64::consts::TAU;
                    0.3 * t.sin() + 0.1 * (2.0 * t).sin()
                })
                .collect::<Vec<f64>>()
        };
        let mut noise = Noise::new(3);
        let mut x = tone(4800);
        x.extend(vec![0.0; 2400]);
        x.extend((0..48).map(|_| 0.3 * noise.gaussian()));
        x.extend((0..1920).map(|_| 0.01 * noise.gaussian()));
        x.extend(tone(4800));
        x
    }

    #[test]
    fn a_vcv_has_its_silence_burst_and_voicing_where_they_are() {
        let x = vcv();
        let reference = db(rms(&x[..4800]));
        let (start, length) = quiet_stretch_s(&x, FS, 0.05, 0.25, reference, 30.0);
        assert!((start - 0.1).abs() < 0.002 && (length - 0.05).abs() < 0.006, "{start} {length}");
        let burst = burst_s(&x, FS, 0.11, 0.25, 20.0).unwrap();
        assert!((burst - 0.15).abs() < 0.0015, "burst at {burst}");
        let onset = voicing_onset_s(&x, FS, 200.0, burst, reference, 20.0).unwrap();
        assert!((onset - 0.191).abs() < 0.002, "voicing from {onset}");
        assert!(periodicity(&x, FS, 200.0, 100) > 0.99);
        assert!(periodicity(&x, FS, 200.0, 7300) < 0.5, "noise is not periodic");
    }
}
