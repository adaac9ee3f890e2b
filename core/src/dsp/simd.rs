//! The inner loops of the tract that run in SIMD lanes, the scattering of a tube's
//! junctions, a decimator's dot product and the step of a gliding tube's coefficients,
//! each compiled twice: for the x86-64 baseline
//! (SSE2: four f32 lanes) and for AVX2 with FMA (eight lanes, fused multiply-adds). The
//! path is chosen once, when a tract is built ([`Simd::detect`]): the shipped build targets
//! plain x86-64 and loads on any such CPU, and uses AVX2/FMA where the CPU has them.
//! `FULCRUM_SIMD=baseline` in the environment forces the baseline path (to compare the
//! two; `tests` below and `core/tests/vowels.rs` show they agree).
//!
//! Both paths compute the same sums in the same order; the AVX2 path rounds each
//! multiply-add once instead of twice, so they differ by the rounding of f32 (about 6e−8
//! of each term), not bit for bit.
//!
//! A loop called once per step pays for its call and its slices' checks each time. So a
//! tract may run a whole block as a [`Kernel`]: [`Simd::run`] compiles the kernel once per
//! path, with that path's instructions, and the loops of its [`Lanes`] inline into it.
//!
//! This is the one module of the crate with `unsafe` code: calling a
//! `#[target_feature]` function is unsafe because the CPU must have the feature. Each
//! call below is made only on a [`Simd::Avx2Fma`] or an [`Avx2FmaLanes`], which exist only
//! when `is_x86_feature_detected!` found both features.
#![allow(unsafe_code)]

/// Which compiled version of the inner loops a tract runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Simd {
    /// The build's baseline instructions (SSE2 on x86-64).
    Baseline,
    /// AVX2 and FMA, detected at run time. Only [`Simd::detect`] makes one.
    Avx2Fma(Avx2FmaToken),
}

/// Proof that the CPU has AVX2 and FMA: constructed only by [`Simd::detect`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Avx2FmaToken(());

impl Simd {
    /// The best path this CPU runs, unless `FULCRUM_SIMD=baseline` asks for the baseline.
    /// Detected once per process; a tract calls it when it is built, never per sample.
    pub fn detect() -> Self {
        static DETECTED: std::sync::OnceLock<Simd> = std::sync::OnceLock::new();
        *DETECTED.get_or_init(|| {
            let forced = std::env::var("FULCRUM_SIMD").is_ok_and(|v| v == "baseline");
            if forced { Self::Baseline } else { Self::best_available() }
        })
    }

    /// The best path this CPU runs, ignoring the environment.
    pub fn best_available() -> Self {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            return Self::Avx2Fma(Avx2FmaToken(()));
        }
        Self::Baseline
    }

    /// A short name for reports: `baseline` or `avx2+fma`.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Baseline => "baseline",
            Self::Avx2Fma(_) => "avx2+fma",
        }
    }

    /// Kelly-Lochbaum scattering in place of `k.len()` junctions (see
    /// [`Lanes::scatter_in_place`]).
    #[inline]
    pub fn scatter_in_place(self, k: &[f32], t: &[f32], fwd: &mut [f32], bwd: &mut [f32]) {
        self.run(ScatterInPlace { k, t, fwd, bwd });
    }

    /// `Σ a[i]·b[i]` over the shorter of the two (see [`Lanes::dot`]).
    #[inline]
    pub fn dot(self, a: &[f32], b: &[f32]) -> f32 {
        match self {
            Self::Baseline => BaselineLanes.dot(a, b),
            Self::Avx2Fma(token) => Avx2FmaLanes(token).dot(a, b),
        }
    }

    /// `x[i] += dx[i]` and `y[i] += dy[i]` (see [`Lanes::add_assign_pair`]).
    #[inline]
    pub fn add_assign_pair(self, x: (&mut [f32], &[f32]), y: (&mut [f32], &[f32])) {
        match self {
            Self::Baseline => BaselineLanes.add_assign_pair(x, y),
            Self::Avx2Fma(token) => Avx2FmaLanes(token).add_assign_pair(x, y),
        }
    }

    /// Runs `f` out of line, compiled for this path's instructions (see
    /// [`Lanes::out_of_line`]).
    #[inline]
    pub fn out_of_line<R, F: FnOnce() -> R>(self, f: F) -> R {
        match self {
            Self::Baseline => BaselineLanes.out_of_line(f),
            Self::Avx2Fma(token) => Avx2FmaLanes(token).out_of_line(f),
        }
    }

    /// Runs `kernel` on this path: on [`Simd::Avx2Fma`] compiled for AVX2 and FMA, so
    /// that the [`Lanes`]' loops inline into it. Its [`Kernel::run`] should be
    /// `#[inline(always)]`, or it runs with the baseline's instructions around the loops.
    #[inline]
    pub fn run<K: Kernel>(self, kernel: K) -> K::Output {
        match self {
            Self::Baseline => kernel.run(BaselineLanes),
            #[cfg(target_arch = "x86_64")]
            // SAFETY: an `Avx2Fma` exists only where `best_available` detected AVX2 and FMA.
            Self::Avx2Fma(token) => unsafe { run_avx2_fma(kernel, Avx2FmaLanes(token)) },
            #[cfg(not(target_arch = "x86_64"))]
            Self::Avx2Fma(_) => kernel.run(BaselineLanes),
        }
    }
}

/// Code that runs its inner loops in one path's lanes: [`Simd::run`] compiles it once per
/// path.
pub trait Kernel {
    /// What it returns.
    type Output;
    /// Runs on `lanes`.
    fn run<L: Lanes>(self, lanes: L) -> Self::Output;
}

/// [`Simd::run`] on AVX2 and FMA.
///
/// # Safety
/// The CPU must have AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn run_avx2_fma<K: Kernel>(kernel: K, lanes: Avx2FmaLanes) -> K::Output {
    kernel.run(lanes)
}

/// The inner loops of one path, for a [`Kernel`].
pub trait Lanes: Copy {
    /// Kelly-Lochbaum scattering in place of `k.len()` junctions: junction `j + 1` takes
    /// the wave arriving from the left, `fwd[j]`, and from the right, `bwd[j + 1]`, and
    /// leaves `t·f − k·b` in `fwd[j + 1]` and `k·f + t·b` in `bwd[j]`, with `k[j]` and
    /// `t[j]`, every junction reading the waves as they were before the call; `fwd[0]`
    /// and the waves beyond the last junction are left as they were. `fwd` and `bwd`
    /// hold at least one more wave than the junctions (shorter, they shorten the loop).
    fn scatter_in_place(self, k: &[f32], t: &[f32], fwd: &mut [f32], bwd: &mut [f32]);
    /// `Σ a[i]·b[i]` over the shorter of the two, in [`DOT_LANES`] partial sums (each
    /// summing every `DOT_LANES`-th product), then added pairwise.
    fn dot(self, a: &[f32], b: &[f32]) -> f32;
    /// `x[i] += dx[i]` and `y[i] += dy[i]` over the shortest of the four slices, in one
    /// loop: the same sums on both paths.
    fn add_assign_pair(self, x: (&mut [f32], &[f32]), y: (&mut [f32], &[f32]));
    /// Runs `f` out of line, compiled for this path's instructions: work a kernel does
    /// once in a while (a gliding shape's period), whose loops then run in this path's
    /// lanes, apart from the kernel's registers. Plain code, without explicit fused
    /// multiply-adds, computes the same values on both paths.
    fn out_of_line<R, F: FnOnce() -> R>(self, f: F) -> R;
}

/// The baseline's lanes.
#[derive(Clone, Copy, Debug)]
pub struct BaselineLanes;

/// AVX2 and FMA's lanes: made only from an [`Avx2FmaToken`].
#[derive(Clone, Copy, Debug)]
pub struct Avx2FmaLanes(Avx2FmaToken);

impl Lanes for BaselineLanes {
    #[inline(always)]
    fn scatter_in_place(self, k: &[f32], t: &[f32], fwd: &mut [f32], bwd: &mut [f32]) {
        scatter_in_place_baseline(k, t, fwd, bwd);
    }

    #[inline(always)]
    fn dot(self, a: &[f32], b: &[f32]) -> f32 {
        dot_sse2(a, b)
    }

    #[inline(always)]
    fn add_assign_pair(self, x: (&mut [f32], &[f32]), y: (&mut [f32], &[f32])) {
        add_pair_from(0, x, y);
    }

    #[inline(always)]
    fn out_of_line<R, F: FnOnce() -> R>(self, f: F) -> R {
        call_baseline(f)
    }
}

impl Lanes for Avx2FmaLanes {
    #[inline(always)]
    fn scatter_in_place(self, k: &[f32], t: &[f32], fwd: &mut [f32], bwd: &mut [f32]) {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: an `Avx2FmaLanes` holds the token `best_available` makes only where it
        // detected AVX2 and FMA.
        unsafe {
            scatter_in_place_avx2_fma(k, t, fwd, bwd);
        }
        #[cfg(not(target_arch = "x86_64"))]
        scatter_in_place_baseline(k, t, fwd, bwd);
    }

    #[inline(always)]
    fn dot(self, a: &[f32], b: &[f32]) -> f32 {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as in `scatter_in_place`.
        unsafe {
            dot_avx2_fma(a, b)
        }
        #[cfg(not(target_arch = "x86_64"))]
        dot_sse2(a, b)
    }

    #[inline(always)]
    fn add_assign_pair(self, x: (&mut [f32], &[f32]), y: (&mut [f32], &[f32])) {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as in `scatter_in_place`.
        unsafe {
            add_pair_avx2(x, y);
        }
        #[cfg(not(target_arch = "x86_64"))]
        add_pair_from(0, x, y);
    }

    #[inline(always)]
    fn out_of_line<R, F: FnOnce() -> R>(self, f: F) -> R {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as in `scatter_in_place`.
        unsafe {
            call_avx2_fma(f)
        }
        #[cfg(not(target_arch = "x86_64"))]
        call_baseline(f)
    }
}

/// [`Lanes::out_of_line`] on the baseline.
#[inline(never)]
fn call_baseline<R, F: FnOnce() -> R>(f: F) -> R {
    f()
}

/// [`Lanes::out_of_line`] with AVX2 and FMA.
///
/// # Safety
/// The CPU must have AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[inline(never)]
#[target_feature(enable = "avx2,fma")]
unsafe fn call_avx2_fma<R, F: FnOnce() -> R>(f: F) -> R {
    f()
}

/// [`Simd::scatter_in_place`] as a kernel.
struct ScatterInPlace<'a> {
    k: &'a [f32],
    t: &'a [f32],
    fwd: &'a mut [f32],
    bwd: &'a mut [f32],
}

impl Kernel for ScatterInPlace<'_> {
    type Output = ();
    #[inline(always)]
    fn run<L: Lanes>(self, lanes: L) {
        lanes.scatter_in_place(self.k, self.t, self.fwd, self.bwd);
    }
}

/// The loop of [`Lanes::add_assign_pair`] from index `from` on, in lanes of whatever
/// width the calling function is compiled for: the whole loop on the baseline, the
/// remainder after the AVX2 groups.
#[inline(always)]
fn add_pair_from(from: usize, (x, dx): (&mut [f32], &[f32]), (y, dy): (&mut [f32], &[f32])) {
    let n = x.len().min(dx.len()).min(y.len()).min(dy.len());
    let (x, dx, y, dy) = (&mut x[..n], &dx[..n], &mut y[..n], &dy[..n]);
    for i in from..n {
        x[i] += dx[i];
        y[i] += dy[i];
    }
}

/// [`Lanes::add_assign_pair`] in AVX2's eight lanes.
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn add_pair_avx2(x: (&mut [f32], &[f32]), y: (&mut [f32], &[f32])) {
    use core::arch::x86_64::{_mm256_add_ps, _mm256_loadu_ps, _mm256_storeu_ps};
    let n = x.0.len().min(x.1.len()).min(y.0.len()).min(y.1.len());
    let whole = n / 8 * 8;
    let (px, pdx, py, pdy) = (x.0.as_mut_ptr(), x.1.as_ptr(), y.0.as_mut_ptr(), y.1.as_ptr());
    // SAFETY: the caller's CPU has AVX2; every load and store touches indices below
    // `whole ≤ n`, within all four slices, and x and y are `&mut`, apart from the steps.
    unsafe {
        for i in (0..whole).step_by(8) {
            let sum = _mm256_add_ps(_mm256_loadu_ps(px.add(i)), _mm256_loadu_ps(pdx.add(i)));
            _mm256_storeu_ps(px.add(i), sum);
            let sum = _mm256_add_ps(_mm256_loadu_ps(py.add(i)), _mm256_loadu_ps(pdy.add(i)));
            _mm256_storeu_ps(py.add(i), sum);
        }
    }
    add_pair_from(whole, x, y);
}

/// Partial sums of [`Simd::dot`]: two AVX registers of f32, four SSE registers.
pub const DOT_LANES: usize = 16;

/// `a·b + c`, fused when `FMA`.
#[inline(always)]
fn mul_add<const FMA: bool>(a: f32, b: f32, c: f32) -> f32 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

/// Junctions scattered per iteration of the AVX2 loop, one register. A tube lays its
/// junctions out in whole groups of this many, so the scalar remainder of the loop runs
/// only for other callers.
pub const SCATTER_GROUP: usize = 8;

/// How many junctions [`Lanes::scatter_in_place`] scatters: as many as it has
/// coefficients for and waves on both sides of.
#[inline(always)]
fn scatter_in_place_len(k: &[f32], t: &[f32], fwd: &[f32], bwd: &[f32]) -> usize {
    let waves = fwd.len().min(bwd.len()).saturating_sub(1);
    k.len().min(t.len()).min(waves)
}

/// The loop of [`Lanes::scatter_in_place`] from junction `from + 1` on, `f` the wave that
/// arrived at it from the left (`fwd[from]` before the call), written so that the
/// compiler puts it in lanes at whatever width the calling function is compiled for (the
/// baseline's four SSE lanes): the whole loop there, the remainder after the AVX2 groups.
/// Each junction's sums are the same as in the groups.
#[inline(always)]
fn scatter_in_place_from<const FMA: bool>(
    from: usize,
    mut f: f32,
    k: &[f32],
    t: &[f32],
    fwd: &mut [f32],
    bwd: &mut [f32],
) {
    let m = scatter_in_place_len(k, t, fwd, bwd);
    if from >= m {
        return;
    }
    let (k, t, fwd, bwd) = (&k[..m], &t[..m], &mut fwd[..=m], &mut bwd[..=m]);
    for j in from..m {
        let (b, kj, tj) = (bwd[j + 1], k[j], t[j]);
        // The next junction's wave from the left, before this one overwrites it.
        let next = fwd[j + 1];
        fwd[j + 1] = mul_add::<FMA>(tj, f, -(kj * b));
        bwd[j] = mul_add::<FMA>(kj, f, tj * b);
        f = next;
    }
}

/// [`Lanes::scatter_in_place`] on the baseline.
#[inline(always)]
fn scatter_in_place_baseline(k: &[f32], t: &[f32], fwd: &mut [f32], bwd: &mut [f32]) {
    let f = fwd.first().copied().unwrap_or(0.0);
    scatter_in_place_from::<false>(0, f, k, t, fwd, bwd);
}

/// The end of [`Simd::dot`], the same on every path: the eight partial sums (lane `i`
/// holds the products of every index `≡ i mod 8`) added pairwise, then the products of
/// the last `len mod 16` indices, which the lanes left over.
#[inline(always)]
fn finish_dot(lanes: [f32; 8], a: &[f32], b: &[f32], whole: usize) -> f32 {
    let quad: [f32; 4] = core::array::from_fn(|i| lanes[i] + lanes[i + 4]);
    let tail: f32 = a[whole..].iter().zip(&b[whole..]).map(|(x, y)| x * y).sum();
    ((quad[0] + quad[2]) + (quad[1] + quad[3])) + tail
}

/// [`Simd::dot`] on the x86-64 baseline: four SSE registers of four partial sums.
#[cfg(target_arch = "x86_64")]
#[inline]
fn dot_sse2(a: &[f32], b: &[f32]) -> f32 {
    use core::arch::x86_64::{
        __m128, _mm_add_ps, _mm_loadu_ps, _mm_mul_ps, _mm_setzero_ps, _mm_storeu_ps,
    };
    let len = a.len().min(b.len());
    let whole = len / DOT_LANES * DOT_LANES;
    let mut lanes = [0.0f32; 8];
    // SAFETY: SSE2 is part of the x86-64 baseline; every load reads indices below
    // `whole ≤ len` of both slices, and the store writes the eight floats of `lanes`.
    unsafe {
        let (pa, pb) = (a.as_ptr(), b.as_ptr());
        let mut acc: [__m128; 4] = [_mm_setzero_ps(); 4];
        for i in (0..whole).step_by(DOT_LANES) {
            for (r, acc) in acc.iter_mut().enumerate() {
                let (x, y) = (_mm_loadu_ps(pa.add(i + 4 * r)), _mm_loadu_ps(pb.add(i + 4 * r)));
                *acc = _mm_add_ps(*acc, _mm_mul_ps(x, y));
            }
        }
        _mm_storeu_ps(lanes.as_mut_ptr(), _mm_add_ps(acc[0], acc[2]));
        _mm_storeu_ps(lanes.as_mut_ptr().add(4), _mm_add_ps(acc[1], acc[3]));
    }
    finish_dot(lanes, a, b, whole)
}

/// [`Simd::dot`] anywhere else: the same sums in plain code.
#[cfg(not(target_arch = "x86_64"))]
#[inline]
fn dot_sse2(a: &[f32], b: &[f32]) -> f32 {
    let len = a.len().min(b.len());
    let whole = len / DOT_LANES * DOT_LANES;
    let mut acc = [0.0f32; DOT_LANES];
    for (x, y) in a[..whole].chunks_exact(DOT_LANES).zip(b[..whole].chunks_exact(DOT_LANES)) {
        for i in 0..DOT_LANES {
            acc[i] += x[i] * y[i];
        }
    }
    finish_dot(core::array::from_fn(|i| acc[i] + acc[i + 8]), a, b, whole)
}

/// [`Lanes::scatter_in_place`] with AVX2 and FMA: [`SCATTER_GROUP`] junctions per
/// iteration in one AVX register, each output one multiply and one fused multiply-add, as
/// the scalar `mul_add` sums. Each group loads the next group's waves from the left
/// before its own store overwrites the first of them.
///
/// # Safety
/// The CPU must have AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn scatter_in_place_avx2_fma(k: &[f32], t: &[f32], fwd: &mut [f32], bwd: &mut [f32]) {
    use core::arch::x86_64::{
        __m256, _mm256_fmadd_ps, _mm256_fmsub_ps, _mm256_loadu_ps, _mm256_mul_ps, _mm256_storeu_ps,
    };
    let m = scatter_in_place_len(k, t, fwd, bwd);
    if m == 0 {
        return;
    }
    let groups = m / SCATTER_GROUP;
    let whole = groups * SCATTER_GROUP;
    // The wave from the left at the first junction after the groups, before they
    // overwrite it.
    let rest = fwd[whole];
    let (pk, pt) = (k.as_ptr(), t.as_ptr());
    let (pf, pb) = (fwd.as_mut_ptr(), bwd.as_mut_ptr());
    // SAFETY: the caller's CPU has AVX2 and FMA. Group `i` (a multiple of the group up to
    // `whole − SCATTER_GROUP`) loads k and t at i…i+7 and the waves at `fwd[i…i+7]` and
    // `bwd[i+1…i+8]`, and stores `fwd[i+1…i+8]` and `bwd[i…i+7]`: every index at most
    // `whole ≤ m`, below the lengths of k and t and within fwd and bwd, which hold at
    // least `m + 1` waves. The look-ahead `fwd[i+8…i+15]` is loaded only for a group
    // that follows, within `whole` too. fwd and bwd are `&mut`, apart from k and t.
    unsafe {
        let group = |i: usize, f: __m256| {
            let (kj, tj) = (_mm256_loadu_ps(pk.add(i)), _mm256_loadu_ps(pt.add(i)));
            let b = _mm256_loadu_ps(pb.add(i + 1));
            // t·f − (k·b) and k·f + (t·b), one rounding of the product in brackets and
            // one of the fused sum: `mul_add(t, f, −(k·b))` and `mul_add(k, f, t·b)`.
            (
                _mm256_fmsub_ps(tj, f, _mm256_mul_ps(kj, b)),
                _mm256_fmadd_ps(kj, f, _mm256_mul_ps(tj, b)),
            )
        };
        if groups > 0 {
            let mut f = _mm256_loadu_ps(pf);
            for i in (0..whole - SCATTER_GROUP).step_by(SCATTER_GROUP) {
                let (right, left) = group(i, f);
                f = _mm256_loadu_ps(pf.add(i + SCATTER_GROUP));
                _mm256_storeu_ps(pf.add(i + 1), right);
                _mm256_storeu_ps(pb.add(i), left);
            }
            let i = whole - SCATTER_GROUP;
            let (right, left) = group(i, f);
            _mm256_storeu_ps(pf.add(i + 1), right);
            _mm256_storeu_ps(pb.add(i), left);
        }
    }
    scatter_in_place_from::<true>(whole, rest, k, t, fwd, bwd);
}

/// [`Simd::dot`] with AVX2 and FMA: two AVX registers of eight partial sums.
///
/// # Safety
/// The CPU must have AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn dot_avx2_fma(a: &[f32], b: &[f32]) -> f32 {
    use core::arch::x86_64::{
        _mm256_add_ps, _mm256_fmadd_ps, _mm256_loadu_ps, _mm256_setzero_ps, _mm256_storeu_ps,
    };
    let len = a.len().min(b.len());
    let whole = len / DOT_LANES * DOT_LANES;
    let mut lanes = [0.0f32; 8];
    // SAFETY: the caller's CPU has AVX2 and FMA; every load reads indices below
    // `whole ≤ len` of both slices, and the store writes the eight floats of `lanes`.
    unsafe {
        let (pa, pb) = (a.as_ptr(), b.as_ptr());
        let (mut lo, mut hi) = (_mm256_setzero_ps(), _mm256_setzero_ps());
        for i in (0..whole).step_by(DOT_LANES) {
            lo = _mm256_fmadd_ps(_mm256_loadu_ps(pa.add(i)), _mm256_loadu_ps(pb.add(i)), lo);
            hi =
                _mm256_fmadd_ps(_mm256_loadu_ps(pa.add(i + 8)), _mm256_loadu_ps(pb.add(i + 8)), hi);
        }
        _mm256_storeu_ps(lanes.as_mut_ptr(), _mm256_add_ps(lo, hi));
    }
    finish_dot(lanes, a, b, whole)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn signal(n: usize, seed: f32) -> Vec<f32> {
        (0..n).map(|i| (i as f32 * 0.37 + seed).sin() * 0.9).collect()
    }

    /// Both paths scatter and sum what a plain loop in f64 does, within f32's rounding
    /// (a few units of 6e−8 of the largest term), and add what a plain loop adds; the AVX2
    /// path only where the CPU has it.
    #[test]
    fn both_paths_compute_the_plain_sums_within_f32_rounding() {
        let paths = [Simd::Baseline, Simd::best_available()];
        for n in [1, 7, 8, 9, 45, 96, 104] {
            let (k, t) = (signal(n, 0.1), signal(n, 0.7));
            // The waves on both sides of the junctions, and two more that stay as they are.
            let (f, b) = (signal(n + 3, 1.3), signal(n + 3, 2.9));
            for simd in paths {
                let (mut fwd, mut bwd) = (f.clone(), b.clone());
                simd.scatter_in_place(&k, &t, &mut fwd, &mut bwd);
                for j in 0..n {
                    let (kj, tj) = (k[j] as f64, t[j] as f64);
                    let (fj, bj) = (f[j] as f64, b[j + 1] as f64);
                    assert!((fwd[j + 1] as f64 - (tj * fj - kj * bj)).abs() < 3e-7, "{n} {j}");
                    assert!((bwd[j] as f64 - (kj * fj + tj * bj)).abs() < 3e-7, "{n} {j}");
                }
                assert_eq!(fwd[0], f[0]);
                assert_eq!(fwd[n + 1..], f[n + 1..]);
                assert_eq!(bwd[n..], b[n..]);
                let (mut x, mut y) = (f.clone(), b.clone());
                simd.add_assign_pair((&mut x, &k), (&mut y, &t));
                for i in 0..n {
                    assert_eq!((x[i], y[i]), (f[i] + k[i], b[i] + t[i]), "{n} {i}");
                }
                assert_eq!((&x[n..], &y[n..]), (&f[n..], &b[n..]));
                let (f, b) = (&f[..n], &b[..n]);
                let exact: f64 = f.iter().zip(b).map(|(x, y)| *x as f64 * *y as f64).sum();
                let scale: f64 = f.iter().zip(b).map(|(x, y)| (*x as f64 * *y as f64).abs()).sum();
                let got = simd.dot(f, b) as f64;
                assert!(
                    (got - exact).abs() < 1e-6 * scale.max(1.0),
                    "{} {n}: {got} {exact}",
                    simd.name()
                );
            }
        }
    }
}
