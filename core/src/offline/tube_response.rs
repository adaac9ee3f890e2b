//! The tube's transfer function in the frequency domain, for analysis and the shape
//! tuner (offline: never called in the audio path).
//!
//! It is computed from the very coefficients the time-domain [`Tube`] runs on: each
//! junction's rotation, the per-step loss, the fractional delay at the glottis, the
//! glottal reflection, the bilinear lip load, the linear interpolation that brings the
//! host-rate flow to the internal rate and the decimator that brings the output back. So
//! its peaks are the peaks of the tube's impulse response, without the impulse response:
//! the formants of a shape cost a few thousand evaluations of a 2×2 chain of junctions,
//! not half a second of simulation and an FFT.
//!
//! In the z-domain of the internal rate, with `F_j`, `B_j` the waves arriving at the lip
//! and the glottis end of section `j` (the tube's `fwd` and `bwd`), a junction is
//! `z·F_j = t_j·F_{j−1} − k_j·B_j` and `z·B_{j−1} = k_j·F_{j−1} + t_j·B_j`: solved for
//! the right side, a chain matrix. The glottis end is
//! `z·F_0 = g·D·(r_g·D·B_0 + s·U)` with `D = 1 − φ + φ·z⁻¹` (the fraction φ of a
//! section), the lips `z·B_{n−1} = g·R(z)·F_{n−1}`, and the radiated pressure
//! `G·(1 − z⁻¹)·(1 − R(z))·F_{n−1}/√Z_{n−1}`.
//!
//! With the nose open, its own chain from the velum to the nostrils gives its
//! reflectance `H(z) = B₀/F₀` seen from the port (its waves as the tube's; in `zᵐ` for
//! its `m` interleaved lattices, each of whose delays is `m` steps), and the
//! three-port junction at the velum (`z·wᵢ⁻ = g·(vᵢ·p − wᵢ⁺)`, `p = 2·Σ vᵢ·wᵢ⁺`) closed by
//! it becomes a two-port of the main chain: with `q = 2/(1 − 2g·v_n²·H/(zᵐ + g·H))`,
//! `B_J = ((z·B_{J−1} + g·F_{J−1})/(g·v_l·q) − v_l·F_{J−1})/v_r` and
//! `z·F_J = g·(v_r·p − B_J)`, `p = q·(v_l·F_{J−1} + v_r·B_J)`. The wave into the nose is
//! `X = g·v_n·p/(zᵐ + g·H)`, and the nostrils radiate as the lips do, added to them.

use crate::offline::formant_measure::{dips, peaks};
use crate::tract::{NoseView, Tube, TubeView};
use core::f64::consts::PI;
use core::ops::{Add, Div, Mul, Sub};

/// A complex number, only what the chain needs.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Complex {
    re: f64,
    im: f64,
}

impl Complex {
    const ONE: Self = Self { re: 1.0, im: 0.0 };
    const ZERO: Self = Self { re: 0.0, im: 0.0 };

    fn real(re: f64) -> Self {
        Self { re, im: 0.0 }
    }

    fn unit(angle: f64) -> Self {
        let (im, re) = angle.sin_cos();
        Self { re, im }
    }

    fn scale(self, s: f64) -> Self {
        Self { re: self.re * s, im: self.im * s }
    }

    /// `self` to the power `m` (1 for `m` = 0).
    fn powi(self, m: usize) -> Self {
        (0..m).fold(Self::ONE, |acc, _| acc * self)
    }

    fn norm(self) -> f64 {
        self.re.hypot(self.im)
    }
}

impl Add for Complex {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self { re: self.re + o.re, im: self.im + o.im }
    }
}

impl Sub for Complex {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self { re: self.re - o.re, im: self.im - o.im }
    }
}

impl Mul for Complex {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Self { re: self.re * o.re - self.im * o.im, im: self.re * o.im + self.im * o.re }
    }
}

impl Div for Complex {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let d = o.re * o.re + o.im * o.im;
        Self {
            re: (self.re * o.re + self.im * o.im) / d,
            im: (self.im * o.re - self.re * o.im) / d,
        }
    }
}

/// One junction of a chain: from the waves `(F_{j−1}, B_{j−1})` to `(F_j, B_j)`.
fn chain_step(
    (f, bw): (Complex, Complex),
    (kj, tj): (f64, f64),
    z: Complex,
    zi: Complex,
) -> (Complex, Complex) {
    let bw_next = (z * bw - f.scale(kj)).scale(1.0 / tj);
    let f_next = (f.scale(tj) - bw_next.scale(kj)) * zi;
    (f_next, bw_next)
}

/// The reflection `(b0 + b1·z⁻¹)/(1 + a1·z⁻¹)` at `zi = z⁻¹`.
fn reflection((b0, b1, a1): (f64, f64, f64), zi: Complex) -> Complex {
    (Complex::real(b0) + zi.scale(b1)) / (Complex::ONE + zi.scale(a1))
}

/// The nose at `z` and `zi` raised to its lattices' count (each of its delays is that
/// many steps of the tube): its reflectance `H = B₀/F₀` at the port, and the wave
/// arriving at the nostrils per unit of `F₀`.
fn nose_response(nose: &NoseView, z: Complex, zi: Complex) -> (Complex, Complex) {
    let mut a = (Complex::ONE, Complex::ZERO);
    let mut b = (Complex::ZERO, Complex::ONE);
    for j in 1..nose.k.len() {
        a = chain_step(a, (nose.k[j], nose.t[j]), z, zi);
        b = chain_step(b, (nose.k[j], nose.t[j]), z, zi);
    }
    let r = reflection(nose.nostrils, zi).scale(nose.loss_gain);
    let (ma, mb) = (z * a.1 - r * a.0, z * b.1 - r * b.0);
    let h = Complex::ZERO - ma / mb;
    (h, a.0 + h * b.0)
}

impl TubeView {
    /// The radiated pressure per unit of host-rate flow at `f_hz`, as a magnitude (Pa
    /// per m³/s, up to the constant gain of the radiation, which does not move peaks).
    fn magnitude(&self, f_hz: f64) -> f64 {
        let w = 2.0 * PI * f_hz / self.rate_hz;
        let z = Complex::unit(w);
        let zi = Complex::unit(-w);
        let n = self.k.len();
        let g = self.loss_gain;
        let nose = self.nose.as_ref().map(|nose| {
            let (zm, zim) = (z.powi(nose.lattices), zi.powi(nose.lattices));
            (nose, (zm, zim), nose_response(nose, zm, zim))
        });
        // Two solutions of the chain, for (F_0, B_0) = (1, 0) and (0, 1), and the wave
        // each sends into the nose.
        let mut a = (Complex::ONE, Complex::ZERO);
        let mut b = (Complex::ZERO, Complex::ONE);
        let (mut xa, mut xb) = (Complex::ZERO, Complex::ZERO);
        for j in 1..n {
            match nose {
                Some((nose, (zm, _), (h, _))) if j == self.velum_junction => {
                    let (vl, vr, vn) = nose.v;
                    let gh = h.scale(g);
                    // The wave into the nose enters its lattice `m` steps before it
                    // scatters there: `zᵐ·X = g·(v_n·p − H·X)`.
                    let q = Complex::real(2.0)
                        / (Complex::ONE - (h.scale(2.0 * g * vn * vn) / (zm + gh)));
                    let three_port = |(f, bw): (Complex, Complex)| {
                        let right =
                            ((z * bw + f.scale(g)) / q.scale(g * vl) - f.scale(vl)).scale(1.0 / vr);
                        let p = q * (f.scale(vl) + right.scale(vr));
                        let f_next = (p.scale(vr) - right).scale(g) * zi;
                        ((f_next, right), p.scale(g * vn) / (zm + gh))
                    };
                    (a, xa) = three_port(a);
                    (b, xb) = three_port(b);
                }
                _ => {
                    a = chain_step(a, (self.k[j], self.t[j]), z, zi);
                    b = chain_step(b, (self.k[j], self.t[j]), z, zi);
                }
            }
        }
        let r = reflection(self.lips, zi);
        let d = Complex::real(1.0 - self.frac) + zi.scale(self.frac);
        // Glottis: z·F0 − g·rg·D²·B0 = g·D·s·U; lips: z·B_{n−1} − g·R·F_{n−1} = 0.
        let m11 = z;
        let m12 = (d * d).scale(-g * self.glottal_reflection);
        let rhs = d.scale(g * self.inject);
        let m21 = z * a.1 - r.scale(g) * a.0;
        let m22 = z * b.1 - r.scale(g) * b.0;
        let det = m11 * m22 - m12 * m21;
        let f0 = rhs * m22 / det;
        let bk0 = Complex::ZERO - rhs * m21 / det;
        let f_last = f0 * a.0 + bk0 * b.0;
        let mut radiated = (Complex::ONE - r) * f_last.scale(self.inv_sqrt_z_last);
        if let Some((nose, (_, zim), (_, per_entering))) = nose {
            let rn = reflection(nose.nostrils, zim);
            let arriving = (f0 * xa + bk0 * xb) * per_entering;
            radiated = radiated + (Complex::ONE - rn) * arriving.scale(nose.inv_sqrt_z_last);
        }
        let mut mag = ((Complex::ONE - zi) * radiated).norm();
        // Linear interpolation up from the host rate: a triangle of `factor` steps.
        let m = self.factor as f64;
        if self.factor > 1 {
            let s = (0.5 * w).sin();
            mag *= if s.abs() < 1e-12 { 1.0 } else { ((0.5 * m * w).sin() / (m * s)).powi(2) };
            let mut h = Complex::ZERO;
            let mut zk = Complex::ONE;
            for &c in &self.decimator {
                h = h + zk.scale(c);
                zk = zk * zi;
            }
            mag *= h.norm();
        }
        mag
    }

    /// The level whose peaks are the formants: `20·log10(|P(f)|/f)`, the radiated
    /// pressure divided by the frequency, as [`crate::offline::formant_measure::resonances_hz`]
    /// measures it (the resonances of U_lips/U_glottis).
    fn level_db(&self, f_hz: f64) -> f64 {
        20.0 * (self.magnitude(f_hz) / f_hz).max(1e-300).log10()
    }
}

/// Grid of the peak search, Hz.
const GRID_HZ: f64 = 2.0;
/// How far above the searched band the level is still evaluated, Hz, for the
/// prominence of a peak near its top.
const PROMINENCE_WALK_HZ: f64 = 1000.0;
/// Lowest frequency searched, Hz.
const LOWEST_HZ: f64 = 60.0;

/// The level of a peak above the lower of the minima on either side, dB, below which
/// it is not a resonance: the 1 dB of the project's impulse-response measurement.
pub const MIN_PROMINENCE_DB: f64 = 1.0;

/// Refines a maximum of `level` bracketed by `[lo, hi]` by golden-section search.
fn refine(level: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut l1, mut l2) = (level(x1), level(x2));
    while hi - lo > 1e-3 {
        if l1 > l2 {
            hi = x2;
            (x2, l2) = (x1, l1);
            x1 = hi - g * (hi - lo);
            l1 = level(x1);
        } else {
            lo = x1;
            (x1, l1) = (x2, l2);
            x2 = lo + g * (hi - lo);
            l2 = level(x2);
        }
    }
    0.5 * (lo + hi)
}

impl Tube {
    /// The tube's resonances below `max_hz` as its impulse response shows them (the
    /// peaks of |P(f)|/f at least [`MIN_PROMINENCE_DB`] prominent), ascending, Hz, from
    /// the frequency-domain model of its present coefficients (see the module docs of
    /// `tract::response`). Offline: allocates.
    pub fn resonances_hz(&self, max_hz: f64) -> Vec<f64> {
        let view = self.view();
        let top = max_hz.min(0.45 * self.sample_rate_hz());
        let n = ((top - LOWEST_HZ) / GRID_HZ) as usize;
        // The minimum right of a peak near the top may lie above it.
        let beyond = (top + PROMINENCE_WALK_HZ).min(0.45 * self.sample_rate_hz());
        let n_grid = ((beyond - LOWEST_HZ) / GRID_HZ) as usize;
        let db: Vec<f64> =
            (0..=n_grid).map(|i| view.level_db(LOWEST_HZ + i as f64 * GRID_HZ)).collect();
        peaks(&db, 1..n.min(n_grid), MIN_PROMINENCE_DB)
            .into_iter()
            .map(|(i, _)| {
                let f = LOWEST_HZ + i as f64 * GRID_HZ;
                refine(|x| view.level_db(x), f - GRID_HZ, f + GRID_HZ)
            })
            .collect()
    }

    /// The tube's antiresonances between `lo_hz` and `hi_hz` (the dips of |P(f)|/f at
    /// least `min_depth_db` deep against the lower of the maxima on either side), each with
    /// its depth, dB, the deepest first, from the frequency-domain model of its present
    /// coefficients: the zeros a side branch makes, the nose's of a nasal among them, as
    /// [`crate::offline::formant_measure::antiresonances_hz`] measures them from an impulse
    /// response. Offline: allocates.
    pub fn antiresonances_hz(&self, lo_hz: f64, hi_hz: f64, min_depth_db: f64) -> Vec<(f64, f64)> {
        let view = self.view();
        let top = hi_hz.min(0.45 * self.sample_rate_hz());
        let beyond = (top + PROMINENCE_WALK_HZ).min(0.45 * self.sample_rate_hz());
        let n_grid = ((beyond - LOWEST_HZ) / GRID_HZ) as usize;
        let db: Vec<f64> =
            (0..=n_grid).map(|i| view.level_db(LOWEST_HZ + i as f64 * GRID_HZ)).collect();
        let lo = ((lo_hz - LOWEST_HZ) / GRID_HZ).max(1.0) as usize;
        let hi = ((top - LOWEST_HZ) / GRID_HZ) as usize;
        dips(&db, lo..hi.min(n_grid), min_depth_db)
            .into_iter()
            .map(|(i, _, depth)| {
                let f = LOWEST_HZ + i as f64 * GRID_HZ;
                (refine(|x| -view.level_db(x), f - GRID_HZ, f + GRID_HZ), depth)
            })
            .collect()
    }

    /// The resonance nearest `near_hz` within `± span_hz`, Hz, if the level has a
    /// maximum there: a local search for the tuner, which follows each formant as a
    /// shape changes a little.
    pub fn resonance_near_hz(&self, near_hz: f64, span_hz: f64) -> Option<f64> {
        let view = self.view();
        let f = refine(|x| view.level_db(x), near_hz - span_hz, near_hz + span_hz);
        // A maximum at the edge of the bracket is no resonance inside it.
        ((f - near_hz).abs() < span_hz - 0.01).then_some(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::offline::formant_measure::{impulse_response, resonances_hz};
    use crate::tract::{LipModel, TubeParams};
    use crate::vowel::{Vowel, VowelData};

    /// Integer powers are repeated products: z⁰ = 1, and zᵐ turns by m times z's angle
    /// and scales by its norm to the m-th.
    #[test]
    fn integer_powers_are_products() {
        let z = Complex::unit(0.3).scale(1.1);
        assert_eq!(z.powi(0), Complex::ONE);
        assert_eq!(z.powi(1), z);
        for m in 2..6 {
            let p = z.powi(m);
            let want = Complex::unit(0.3 * m as f64).scale(1.1f64.powi(m as i32));
            assert!((p - want).norm() < 1e-12, "z^{m} = {p:?}, not {want:?}");
        }
    }

    /// The model's peaks are the impulse response's, for every MRI vowel at three rates
    /// and both lip models, within 1e−4 (1.7e−5 measured; printed).
    #[test]
    fn the_model_finds_the_impulse_responses_peaks() {
        let data = VowelData::builtin().unwrap();
        let mut worst = 0.0f64;
        for fs in [44_100.0, 48_000.0, 96_000.0] {
            for lips in [LipModel::Radiation, LipModel::Open] {
                for v in Vowel::ALL {
                    let params = TubeParams { lips, ..TubeParams::default() };
                    let mut tube = Tube::new(fs, params, data.area_function(v)).unwrap();
                    let model = tube.resonances_hz(4000.0);
                    let ir = impulse_response(|u| tube.tick(u), (0.5 * fs) as usize);
                    let measured = resonances_hz(&ir, fs, 4000.0, true, MIN_PROMINENCE_DB);
                    assert_eq!(model.len(), measured.len(), "{v} {fs}: {model:?} {measured:?}");
                    for (a, b) in model.iter().zip(&measured) {
                        worst = worst.max((a - b).abs() / b);
                        assert!(
                            (a - b).abs() < 1e-4 * b,
                            "{v} {fs} {lips:?}: {model:?} {measured:?}"
                        );
                    }
                }
            }
        }
        println!("largest difference between model and impulse response: {:.2e}", worst);
    }

    /// With the nose open and the lips closed (an /m/), the model's resonances and its
    /// deepest antiresonance are the impulse response's, at three rates.
    #[test]
    fn the_model_with_the_nose_finds_the_impulse_responses_peaks_and_dips() {
        use crate::tract::{Articulation, Constriction};
        let data = VowelData::builtin().unwrap();
        let m = Articulation {
            constriction: Some(Constriction {
                place: 0.985,
                extent: 0.03,
                area_m2: 0.0,
                substrate_m2: 0.0,
            }),
            velum_m2: 0.4e-4,
            phoneme: None,
        };
        for fs in [44_100.0, 48_000.0, 96_000.0] {
            let mut tube =
                Tube::new(fs, TubeParams::default(), data.area_function(Vowel::Aa)).unwrap();
            tube.set_articulation(&m);
            tube.render(&[0.0; 64], &mut [0.0; 64]);
            let model = tube.resonances_hz(4000.0);
            let zero = tube.antiresonances_hz(600.0, 4000.0, 3.0)[0].0;
            let ir = impulse_response(|u| tube.tick(u), (0.5 * fs) as usize);
            let measured = resonances_hz(&ir, fs, 4000.0, true, MIN_PROMINENCE_DB);
            let measured_zero = crate::offline::formant_measure::antiresonances_hz(
                &ir, fs, 600.0, 4000.0, true, 3.0,
            )[0]
            .0;
            println!(
                "{fs} Hz: model {model:.0?}, zero {zero:.0}; impulse response {measured:.0?}, \
                 zero {measured_zero:.0}"
            );
            assert_eq!(model.len(), measured.len(), "{fs}: {model:?} {measured:?}");
            for (a, b) in model.iter().zip(&measured) {
                assert!((a - b).abs() < 1e-3 * b, "{fs}: {model:?} {measured:?}");
            }
            assert!((zero - measured_zero).abs() < 2e-3 * zero, "{fs}: {zero} {measured_zero}");
        }
    }
}
