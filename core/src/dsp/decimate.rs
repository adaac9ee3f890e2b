//! Integer-factor decimation for oversampled parts (the source, the tube): a Kaiser-windowed sinc low-pass
//! FIR evaluated only at the output instants.

/// Kaiser window shape β: sidelobes near −80 dB (Kaiser 1974, the `A ≈ 80 dB` row of his
/// design rule β = 0.1102·(A − 8.7)).
const KAISER_BETA: f64 = 7.857;

/// Taps per unit of decimation factor (97 taps for a factor of 2): the transition band
/// is then about 0.1·fs wide, from 0.4·fs to 0.5·fs of the output rate fs.
const TAPS_PER_FACTOR: usize = 48;

/// Low-pass cutoff (−6 dB point) as a fraction of the output rate: the middle of the
/// transition band above.
const CUTOFF_PER_OUTPUT_RATE: f64 = 0.45;

/// Accumulators of the dot product: independent partial sums that the compiler keeps in
/// SIMD registers (a single running sum would be one long chain of dependent additions).
const LANES: usize = 8;

/// Down-sampler by an integer factor. Allocates only in [`Decimator::new`].
///
/// The history is kept twice over (each sample is written at `pos` and `pos + len`), so
/// the newest `len` samples always lie in one contiguous slice and the output is one dot
/// product with the taps, summed in [`LANES`] partial sums. The taps are padded with
/// zeros to a multiple of [`LANES`]. Against a single running sum in tap order, this
/// changes the output only by the rounding of the sum (about 1e−16 of it).
#[derive(Clone, Debug)]
pub struct Decimator {
    /// Taps, oldest sample first, zero-padded to a multiple of [`LANES`].
    taps: Vec<f64>,
    /// Two copies of the last `taps.len()` inputs.
    ring: Vec<f64>,
    /// Where the next input goes (0 ≤ pos < taps.len()).
    pos: usize,
}

impl Decimator {
    /// A decimator by `factor` (≥ 2).
    pub fn new(factor: usize) -> Self {
        let len = TAPS_PER_FACTOR * factor + 1;
        let mid = (len / 2) as f64;
        let fc = CUTOFF_PER_OUTPUT_RATE / factor as f64; // cycles per input sample
        let i0_beta = bessel_i0(KAISER_BETA);
        let mut taps: Vec<f64> = (0..len)
            .map(|i| {
                let x = i as f64 - mid;
                let sinc = if x == 0.0 {
                    2.0 * fc
                } else {
                    (2.0 * std::f64::consts::PI * fc * x).sin() / (std::f64::consts::PI * x)
                };
                let r = x / mid;
                sinc * bessel_i0(KAISER_BETA * (1.0 - r * r).max(0.0).sqrt()) / i0_beta
            })
            .collect();
        let sum: f64 = taps.iter().sum();
        taps.iter_mut().for_each(|t| *t /= sum);
        // Leading zeros: they meet the oldest samples of the padded history.
        let padded = len.div_ceil(LANES) * LANES;
        let mut padded_taps = vec![0.0; padded - len];
        padded_taps.extend_from_slice(&taps);
        Self { taps: padded_taps, ring: vec![0.0; 2 * padded], pos: 0 }
    }

    /// Feeds one input sample.
    #[inline]
    pub fn push(&mut self, x: f64) {
        let len = self.taps.len();
        self.ring[self.pos] = x;
        self.ring[self.pos + len] = x;
        self.pos = if self.pos + 1 == len { 0 } else { self.pos + 1 };
    }

    /// The filtered signal at the newest input sample.
    #[inline]
    pub fn output(&self) -> f64 {
        let len = self.taps.len();
        // Oldest to newest: ring[pos] is the oldest sample (the FIR is symmetric).
        let history = &self.ring[self.pos..self.pos + len];
        let mut acc = [0.0; LANES];
        for (x, h) in history.chunks_exact(LANES).zip(self.taps.chunks_exact(LANES)) {
            for k in 0..LANES {
                acc[k] += x[k] * h[k];
            }
        }
        let (a, b) = acc.split_at(LANES / 2);
        let quad: [f64; LANES / 2] = core::array::from_fn(|k| a[k] + b[k]);
        (quad[0] + quad[2]) + (quad[1] + quad[3])
    }

    /// Clears the history.
    pub fn clear(&mut self) {
        self.ring.iter_mut().for_each(|x| *x = 0.0);
    }
}

/// Modified Bessel function of the first kind, order 0 (power series).
fn bessel_i0(x: f64) -> f64 {
    let mut sum = 1.0;
    let mut term = 1.0;
    let q = x * x / 4.0;
    for k in 1..60 {
        term *= q / f64::from(k * k);
        sum += term;
        if term < sum * 1e-17 {
            break;
        }
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Amplitude of the decimated output for a unit sine of `f_per_input` cycles per
    /// input sample (by correlation with the input phase at the output instants).
    fn gain(d: &mut Decimator, factor: usize, f_per_input: f64) -> f64 {
        d.clear();
        let w = 2.0 * std::f64::consts::PI * f_per_input;
        let delay = (TAPS_PER_FACTOR * factor / 2) as f64;
        let (mut s, mut c, mut count) = (0.0, 0.0, 0.0);
        for i in 0..20_000 * factor {
            d.push((w * i as f64).sin());
            if i % factor == 0 && i > 1000 {
                let y = d.output();
                let phase = w * (i as f64 - delay);
                s += y * phase.sin();
                c += y * phase.cos();
                count += 1.0;
            }
        }
        2.0 * s.hypot(c) / count
    }

    #[test]
    fn passes_the_audio_band_and_stops_what_would_alias() {
        let mut d = Decimator::new(2);
        // Output rate = half the input rate; 0.4 of the output rate = 0.2 of the input.
        assert!((gain(&mut d, 2, 0.05) - 1.0).abs() < 1e-3);
        assert!((gain(&mut d, 2, 0.19) - 1.0).abs() < 0.01);
        assert!(gain(&mut d, 2, 0.27) < 1e-3);
        assert!(gain(&mut d, 2, 0.4) < 1e-3);
    }
}
