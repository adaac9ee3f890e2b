//! The formant filter's building blocks: the trapezoidal state-variable resonator of the
//! cascade (and of the parallel branch, as a band-pass), the nasal pole–zero pair made
//! from it, and an antiresonator.

use core::f64::consts::PI;

/// The frequency a state-variable filter is set to for `f_hz`, held below 0.45 of the
/// rate so that a resonance stays below Nyquist at any rate, and its pre-warped
/// integrator gain `g = tan(πF/fs)`.
#[inline]
fn prewarp(f_hz: f64, fs_hz: f64) -> (f64, f64) {
    let f = f_hz.clamp(1.0, 0.45 * fs_hz);
    (f, (PI * f / fs_hz).tan())
}

/// `1/Q = B/F` of bandwidth `b_hz` at the (held) frequency `f_hz`, within 1e-3–2.
#[inline]
fn damping(f_hz: f64, b_hz: f64) -> f64 {
    (b_hz / f_hz).clamp(1e-3, 2.0)
}

/// One trapezoidal state-variable resonator (Zavalishin 2012, ch. 4): its low-pass output
/// (unity gain at DC, the cascade's resonator) or its band-pass output scaled to unity
/// gain at the resonance (the parallel branch's).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Resonator {
    a1: f64,
    a2: f64,
    a3: f64,
    /// 1/Q.
    k: f64,
    s1: f64,
    s2: f64,
}

/// A [`Resonator`]'s tuning: its integrator gain `g = tan(πF/fs)` and `1/Q`.
pub(super) type Tuning = (f64, f64);

impl Resonator {
    pub(super) fn set(&mut self, f_hz: f64, b_hz: f64, fs_hz: f64) {
        self.tune(Self::tuning(f_hz, b_hz, fs_hz));
    }

    /// The tuning of a resonance of bandwidth `b_hz` at `f_hz`, at `fs_hz`.
    pub(super) fn tuning(f_hz: f64, b_hz: f64, fs_hz: f64) -> Tuning {
        let (f, g) = prewarp(f_hz, fs_hz);
        (g, damping(f, b_hz))
    }

    /// Takes the tuning `(g, k)`, keeping its state: a resonance whose tuning moves from
    /// sample to sample, each sample's a resonance of its own, as a trapezoidal
    /// state-variable filter takes modulation well (Zavalishin 2012, ch. 4).
    #[inline]
    pub(super) fn tune(&mut self, (g, k): Tuning) {
        self.k = k;
        self.a1 = 1.0 / (1.0 + g * (g + k));
        self.a2 = g * self.a1;
        self.a3 = g * self.a2;
    }

    /// One step: the band-pass (unscaled) and low-pass outputs.
    #[inline]
    fn step(&mut self, x: f64) -> (f64, f64) {
        let v3 = x - self.s2;
        let v1 = self.a1 * self.s1 + self.a2 * v3;
        let v2 = self.s2 + self.a2 * self.s1 + self.a3 * v3;
        self.s1 = 2.0 * v1 - self.s1;
        self.s2 = 2.0 * v2 - self.s2;
        (v1, v2)
    }

    /// The low-pass output: unity gain at DC, a resonance of bandwidth B at F.
    #[inline]
    pub(super) fn tick(&mut self, x: f64) -> f64 {
        self.step(x).1
    }

    /// The band-pass output, unity gain at F.
    #[inline]
    pub(super) fn tick_band(&mut self, x: f64) -> f64 {
        self.k * self.step(x).0
    }

    pub(super) fn reset(&mut self) {
        self.s1 = 0.0;
        self.s2 = 0.0;
    }
}

/// A pole pair and a zero pair in one state-variable section, unity gain at DC: Klatt's
/// (1980) nasal pole and nasal zero (his RNP and RNZ), `H(s) = (ωp/ωz)²·(s² + 2πBz·s +
/// ωz²)/(s² + 2πBp·s + ωp²)`. The numerator is a mix of the section's high-, band- and
/// low-pass outputs, each frequency pre-warped on its own, so that with the zero on the
/// pole the section passes its input unchanged.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct PoleZeroPair {
    poles: Resonator,
    /// Weights of the high- and band-pass outputs (the low-pass output's is 1).
    high: f64,
    band: f64,
}

impl PoleZeroPair {
    pub(super) fn set(&mut self, pole: (f64, f64), zero: (f64, f64), fs_hz: f64) {
        self.poles.set(pole.0, pole.1, fs_hz);
        let (fz, gz) = prewarp(zero.0, fs_hz);
        let ratio = prewarp(pole.0, fs_hz).1 / gz;
        self.high = ratio * ratio;
        self.band = damping(fz, zero.1) * ratio;
    }

    #[inline]
    pub(super) fn tick(&mut self, x: f64) -> f64 {
        let k = self.poles.k;
        let (band, low) = self.poles.step(x);
        self.high * (x - k * band - low) + self.band * band + low
    }

    pub(super) fn reset(&mut self) {
        self.poles.reset();
    }
}

/// An antiresonator: a pair of zeros of bandwidth B at F, unity gain at DC, as Klatt's
/// (1980) antiresonator (the inverse of his impulse-invariant resonator: zeros at radius
/// `exp(−πB/fs)` and angle `2πF/fs`); finite, so it needs no poles to stay proper.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Antiresonator {
    b1: f64,
    b2: f64,
    norm: f64,
    x1: f64,
    x2: f64,
}

impl Antiresonator {
    pub(super) fn set(&mut self, f_hz: f64, b_hz: f64, fs_hz: f64) {
        let f = f_hz.clamp(1.0, 0.45 * fs_hz);
        let r = (-PI * b_hz.max(0.0) / fs_hz).exp();
        self.b1 = -2.0 * r * (2.0 * PI * f / fs_hz).cos();
        self.b2 = r * r;
        self.norm = 1.0 / (1.0 + self.b1 + self.b2);
    }

    #[inline]
    pub(super) fn tick(&mut self, x: f64) -> f64 {
        let y = self.norm * (x + self.b1 * self.x1 + self.b2 * self.x2);
        self.x2 = self.x1;
        self.x1 = x;
        y
    }

    pub(super) fn reset(&mut self) {
        self.x1 = 0.0;
        self.x2 = 0.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The steady gain of `tick` for a sine at `f_hz`, from 1 s of it after 1 s.
    fn gain_at(mut tick: impl FnMut(f64) -> f64, f_hz: f64, fs_hz: f64) -> f64 {
        let n = fs_hz as usize;
        let x = |i: usize| (2.0 * PI * f_hz * i as f64 / fs_hz).sin();
        (0..n).for_each(|i| {
            tick(x(i));
        });
        let (mut yy, mut xx) = (0.0, 0.0);
        for i in n..2 * n {
            let y = tick(x(i));
            yy += y * y;
            xx += x(i) * x(i);
        }
        (yy / xx).sqrt()
    }

    #[test]
    fn resonator_has_unity_dc_gain_and_unity_band_gain_at_its_frequency() {
        let mut r = Resonator::default();
        r.set(500.0, 50.0, 48_000.0);
        let mut y = 0.0;
        for _ in 0..100_000 {
            y = r.tick(1.0);
        }
        assert!((y - 1.0).abs() < 1e-9);
        let mut r = Resonator::default();
        r.set(3000.0, 200.0, 48_000.0);
        let g = gain_at(|x| r.tick_band(x), 3000.0, 48_000.0);
        assert!((g - 1.0).abs() < 1e-3, "{g}");
    }

    #[test]
    fn a_pair_with_its_zero_on_its_pole_passes_its_input() {
        let mut p = PoleZeroPair::default();
        p.set((270.0, 100.0), (270.0, 100.0), 48_000.0);
        for i in 0..1000 {
            let x = ((i * 7919) % 101) as f64 - 50.0;
            assert!((p.tick(x) - x).abs() < 1e-9 * 50.0);
        }
    }

    #[test]
    fn a_pair_and_an_antiresonator_null_their_zero() {
        let fs = 48_000.0;
        let mut p = PoleZeroPair::default();
        p.set((270.0, 100.0), (1100.0, 20.0), fs);
        let at_zero = gain_at(|x| p.tick(x), 1100.0, fs);
        let mut p = PoleZeroPair::default();
        p.set((270.0, 100.0), (1100.0, 20.0), fs);
        let at_pole = gain_at(|x| p.tick(x), 270.0, fs);
        assert!(at_pole / at_zero > 100.0, "{at_pole} {at_zero}");
        let mut z = Antiresonator::default();
        z.set(1100.0, 20.0, fs);
        assert!(gain_at(|x| z.tick(x), 1100.0, fs) < 0.02);
        let mut z = Antiresonator::default();
        z.set(1100.0, 20.0, fs);
        assert!((gain_at(|x| z.tick(x), 20.0, fs) - 1.0).abs() < 0.01);
    }
}
