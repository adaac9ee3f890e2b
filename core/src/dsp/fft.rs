//! The discrete Fourier transform, for designing filters when a voice is built and for
//! measurements (both allocate; neither runs per sample).

use core::f64::consts::PI;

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
pub fn fft(re: &mut [f64], im: &mut [f64]) {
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
