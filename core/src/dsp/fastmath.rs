//! The sine and exponentials that a voice evaluates on every sample for its controls
//! (vibrato, pitch, shimmer), as polynomials: a few multiply-adds in place of a call into
//! the C library, with no branch but the range reduction. Each is within 1e−14 (2^x),
//! 2e−14 (e^x, relative) or 5e−14 (the sine) of `std`'s (the tests below), far below
//! anything a pitch or a level can show (1e−14 of a pitch is 2e−11 cents).
//!
//! The polynomials are the Taylor series (Abramowitz & Stegun 1964, 4.2.1 and 4.3.65),
//! truncated where the first term left out, which bounds the error of these alternating
//! and exponential series over the reduced range, is below 5e−14.

/// sin(2π·`turns`), for any finite `turns`.
///
/// Reduced to `r = turns − round(turns)` in [−½, ½], then folded to [−¼, ¼] by
/// sin(π − x) = sin(x), where the odd series to x¹⁷ is within 5e−14 (|x| ≤ π/2: the first
/// term left out, x¹⁹/19!, is below 4.4e−14).
#[inline]
pub fn sin_turns(turns: f64) -> f64 {
    let r = turns - round(turns);
    // Fold onto [−¼, ¼]: sin(2π·(½ − r)) = sin(2π·r).
    let r = if r > 0.25 {
        0.5 - r
    } else if r < -0.25 {
        -0.5 - r
    } else {
        r
    };
    let x = core::f64::consts::TAU * r;
    let x2 = x * x;
    // x·(1 − x²/3! + x⁴/5! − … + x¹⁶/17!), by Horner in x².
    let mut p = SIN_SERIES[SIN_SERIES.len() - 1];
    for &c in SIN_SERIES[..SIN_SERIES.len() - 1].iter().rev() {
        p = p * x2 + c;
    }
    x * p
}

/// (−1)^k/(2k + 1)!, k = 0…8.
const SIN_SERIES: [f64; 9] = {
    let mut c = [0.0; 9];
    let mut k = 0;
    while k < 9 {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        c[k] = sign / factorial(2 * k + 1);
        k += 1;
    }
    c
};

/// 1/k!, k = 0…11.
const EXP_SERIES: [f64; 12] = {
    let mut c = [0.0; 12];
    let mut k = 0;
    while k < 12 {
        c[k] = 1.0 / factorial(k);
        k += 1;
    }
    c
};

/// 2^`x`, for `x` in ±1000 (beyond, the limit's value; not a number stays one).
///
/// `x = n + f` with n whole and |f| ≤ ½: 2^f from the series of e^(f·ln 2) to the 11th
/// power (the first term left out, (½·ln 2)¹²/12!, is 6e−15), times 2^n built in the
/// exponent bits.
#[inline]
pub fn exp2(x: f64) -> f64 {
    let x = x.clamp(-1_000.0, 1_000.0);
    let shifted = x + ROUND_SHIFT;
    let n = shifted - ROUND_SHIFT;
    let t = (x - n) * core::f64::consts::LN_2;
    let mut p = EXP_SERIES[EXP_SERIES.len() - 1];
    for &c in EXP_SERIES[..EXP_SERIES.len() - 1].iter().rev() {
        p = p * t + c;
    }
    // The shifted sum's bits are 1.5·2^52's plus n (see `round`), so n + 1023 (in
    // 23…2023: the biased exponent of a normal number) shifted into the exponent's place
    // leaves 1.5·2^52's own bits beyond the word: 2^n without a conversion to an integer,
    // which on plain x86-64 keeps a loop of these in lanes.
    p * f64::from_bits(shifted.to_bits().wrapping_add(1023) << 52)
}

/// e^`x`, for `x` in ±690 (see [`exp2`]).
#[inline]
pub fn exp(x: f64) -> f64 {
    exp2(x * core::f64::consts::LOG2_E)
}

/// `x` rounded to a whole number (ties to even), for |x| < 2^51: adding and taking away
/// 1.5·2^52 leaves no bits below the units. (`f64::round` is a library call on x86-64
/// processors without SSE4.1, the baseline.)
#[inline]
fn round(x: f64) -> f64 {
    (x + ROUND_SHIFT) - ROUND_SHIFT
}

/// 1.5·2^52, [`round`]'s shift.
const ROUND_SHIFT: f64 = 6_755_399_441_055_744.0;

/// k! as a float (exact up to 22!).
const fn factorial(k: usize) -> f64 {
    let mut f = 1.0;
    let mut i = 2;
    while i <= k {
        f *= i as f64;
        i += 1;
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sine_is_std_s_to_rounding_over_many_turns() {
        let mut worst: f64 = 0.0;
        for i in -200_000..=200_000 {
            let turns = f64::from(i) * 1.234_567e-4;
            let want = (core::f64::consts::TAU * turns.fract()).sin();
            worst = worst.max((sin_turns(turns) - want).abs());
        }
        assert!(worst < 5e-14, "{worst:e}");
        assert_eq!(sin_turns(0.0), 0.0);
        assert!((sin_turns(0.25) - 1.0).abs() < 5e-14 && (sin_turns(-0.25) + 1.0).abs() < 5e-14);
    }

    #[test]
    fn the_exponentials_are_std_s_to_a_few_ulps() {
        let (mut worst2, mut worst_e): (f64, f64) = (0.0, 0.0);
        for i in -100_000..=100_000 {
            let x = f64::from(i) * 3.0e-4;
            worst2 = worst2.max((exp2(x) / x.exp2() - 1.0).abs());
            worst_e = worst_e.max((exp(x) / x.exp() - 1.0).abs());
        }
        // e^x also carries the rounding of x·log2(e), about |x|·1e−16.
        assert!(worst2 < 1e-14 && worst_e < 2e-14, "{worst2:e}, {worst_e:e}");
        assert_eq!(exp2(0.0), 1.0);
        assert_eq!(exp2(10.0), 1024.0);
        assert_eq!(exp2(-3.0), 0.125);
        assert!(exp2(f64::NAN).is_nan());
        assert_eq!(exp2(5_000.0), exp2(1_000.0));
        assert!(exp2(1_000.0).is_finite() && exp2(-1_000.0) > 0.0);
    }
}
