//! The lossless-tube tract: Kelly-Lochbaum scattering between cylindrical sections of
//! equal length, in power-normalised waves. See the module docs of [`crate::tract`] for
//! how it stays independent of the sample rate.
//!
//! [`Tube`] composes one concept per part: its parameters (`params`); where the area
//! functions fall on the sections (`layout`); the areas' glide towards them (`glide`);
//! the coefficients the areas give (`coefficients`: pure functions, and the values a step
//! reads) and their ramp from one glide period to the next (`ramp`); the shape, which
//! drives layout, glide and ramp and writes the coefficients (`shape`); the waves and
//! their step, which read them (`waves`, with the coupled glottal end of `coupling`); and
//! the link with the host rate (`output`). A block renders as one [`Kernel`], compiled
//! once per SIMD path.

mod coefficients;
mod constriction;
mod coupling;
mod glide;
mod layout;
mod nose;
mod output;
mod params;
mod ramp;
mod shape;
mod view;
mod waves;

pub use layout::MAX_MOVE_SECTIONS;
pub(crate) use nose::NoseView;
pub use params::{
    DEFAULT_GLOTTAL_REFLECTION, DEFAULT_LOSS_BANDWIDTH_HZ, DEFAULT_SPEED_OF_SOUND_M_PER_S,
    DEFAULT_TRACT_LENGTH_CM, MIN_INTERNAL_RATE_HZ, TRACT_LENGTH_RANGE_CM, TubeParams,
};
pub(crate) use view::TubeView;

pub use crate::vowel::MAX_SHAPE_SECTIONS;

use super::{Articulation, TractError, check_rate};
use crate::dsp::Simd;
use crate::dsp::simd::{Kernel, Lanes};
use crate::vowel::AreaFunction;
use coefficients::Coefficients;
use nose::Nose;
use output::{HostFlow, HostRate, Inflow, InternalFlow};
use params::{check_length, check_shape};
use shape::Shape;
use waves::Waves;

/// Junctions scattered per group of SIMD lanes: eight f32 lanes of AVX2, two groups of
/// four of SSE2 (the scattering's own group, so that no junction is left to its scalar
/// remainder).
const JUNCTION_GROUP: usize = crate::dsp::simd::SCATTER_GROUP;

/// A Kelly-Lochbaum tube fed by the glottal volume flow.
///
/// [`tick`](Self::tick) takes U in m³/s and returns the pressure radiated at the
/// listener distance, Pa. It and every setter but [`set_sample_rate`](Self::set_sample_rate)
/// never allocate, lock or panic.
#[derive(Clone, Debug)]
pub struct Tube {
    rate: HostRate,
    shape: Shape,
    coefficients: Coefficients,
    waves: Waves,
    /// Which compiled version of the inner loops runs.
    simd: Simd,
}

impl Tube {
    /// A tube at the host rate `fs_hz` with the shape `shape`.
    pub fn new(fs_hz: f64, params: TubeParams, shape: &AreaFunction) -> Result<Self, TractError> {
        params.validate()?;
        check_rate(fs_hz)?;
        check_shape(shape)?;
        let rate = HostRate::new(fs_hz);
        let rate_hz = rate.internal_hz();
        let sections = (TRACT_LENGTH_RANGE_CM.1 / 100.0 * rate_hz / params.speed_of_sound_m_per_s)
            .ceil() as usize
            + 2;
        // The junction loop runs over whole groups of `JUNCTION_GROUP` (see `Waves::steps`).
        let len = sections + JUNCTION_GROUP;
        let mut tube = Self {
            shape: Shape::new(params, (fs_hz, rate_hz), sections, len, &shape.areas_m2),
            coefficients: Coefficients::new(len, &params),
            waves: Waves::new(
                len,
                params.radiation,
                rate_hz,
                Nose::new(params, rate_hz)?,
                waves::NoiseFilter::new(params.tract_length_cm, fs_hz),
            ),
            rate,
            simd: Simd::detect(),
        };
        tube.lay_out();
        tube.snap();
        Ok(tube)
    }

    /// The parameters.
    pub fn params(&self) -> &TubeParams {
        &self.shape.params
    }

    /// Host sample rate, Hz.
    pub fn sample_rate_hz(&self) -> f64 {
        self.rate.host_hz()
    }

    /// Rate the tube itself runs at (an integer multiple of the host rate), Hz.
    pub fn internal_rate_hz(&self) -> f64 {
        self.rate.internal_hz()
    }

    /// Number of sections at the internal rate for the current length.
    pub fn sections(&self) -> usize {
        self.shape.layout.n()
    }

    /// What the discretisation delays the sound by at low frequencies, host samples: the
    /// decimator's group delay at 0 Hz and the half step of the first difference that
    /// radiates the flow; the interpolation up to the internal rate adds none. The time
    /// the sound takes through the tube, L/c, is the tube's physics and is not counted.
    pub fn delay_samples(&self) -> f64 {
        self.rate.delay_samples()
    }

    /// Changes the host sample rate: rebuilds the tube (allocates), keeping the
    /// parameters and shape, with silence inside.
    pub fn set_sample_rate(&mut self, fs_hz: f64) -> Result<(), TractError> {
        let (a, b) = self.shape.layout.shapes();
        let shape = AreaFunction { source: "", section_length_m: 0.01, areas_m2: a.to_vec() };
        let (b, x) = (b.to_vec(), self.shape.glide.morph());
        let mut tube = Self::new(fs_hz, self.shape.params, &shape)?;
        tube.set_coupled(self.coupled());
        let (constriction, jaw) = self.shape.constriction();
        tube.shape.set_constriction(constriction, jaw);
        let cm = tube.shape.params.tract_length_cm;
        tube.waves.nose.set_port(self.waves.nose.port_target_m2(), cm, 1);
        tube.shape.layout.store_shapes(&shape.areas_m2, &b);
        tube.shape.glide.set_morph(x);
        tube.lay_out();
        tube.snap();
        *self = tube;
        Ok(())
    }

    /// Lays the tube at a new length, cm: when the whole number of sections changes, the
    /// waves are kept section by section from the glottis and the shape jumps to the new
    /// layout, which clicks on a sounding tube: meant for a silent tube or a jump. A
    /// sounding tube follows a moving length with
    /// [`move_tract_length_cm`](Self::move_tract_length_cm).
    pub fn set_tract_length_cm(&mut self, cm: f64) -> Result<(), TractError> {
        check_length(cm)?;
        self.shape.params.tract_length_cm = cm;
        let old_n = self.shape.layout.n();
        self.lay_out();
        let n = self.shape.layout.n();
        if n != old_n {
            self.waves.silence_from(n);
            self.snap();
        }
        Ok(())
    }

    /// Moves the length of a sounding tube to `cm`, without a click: the fractional
    /// section at the glottis end grows or shrinks, and when the whole number of sections
    /// changes a section is added or dropped at the glottis end, its waves taken from the
    /// fractional section's delays (and given back to them), so that the waves in the
    /// tube stay where they are; the shape then glides to its new layout. Adding a
    /// section is exact (the fractional section grown to a whole one is a whole section
    /// with a transparent junction); dropping one loses the reflection of the first
    /// junction at that instant (a few per cent of the wave at the glottis end).
    ///
    /// Returns `Ok(false)`, changing nothing, when the whole number of sections would
    /// change by more than [`MAX_MOVE_SECTIONS`]: such a change is a jump
    /// ([`set_tract_length_cm`](Self::set_tract_length_cm)) or a crossfade, not a move.
    /// Never allocates.
    pub fn move_tract_length_cm(&mut self, cm: f64) -> Result<bool, TractError> {
        check_length(cm)?;
        let grid = self.shape.grid_for(cm);
        let n = self.shape.layout.n();
        if grid.n.abs_diff(n) > MAX_MOVE_SECTIONS {
            return Ok(false);
        }
        let resized = grid.n != n;
        if grid.n > n {
            self.add_section();
        } else if grid.n < n {
            self.drop_section();
        }
        self.shape.params.tract_length_cm = cm;
        let coupled = self.coupled();
        let Self { shape, coefficients, simd, .. } = self;
        simd.out_of_line(
            #[inline(always)]
            || shape.moved(coefficients, coupled, grid, resized),
        );
        Ok(true)
    }

    /// Adds a section at the glottis end (see [`Waves::add_section`]): the new section
    /// continues the first, behind a transparent junction, until the shape glides to
    /// the new layout.
    fn add_section(&mut self) {
        let n = self.shape.layout.n();
        self.waves.add_section(n);
        self.shape.add_section();
        self.coefficients.add_section(n);
    }

    /// Drops section 0 (see [`Waves::drop_section`]).
    fn drop_section(&mut self) {
        let n = self.shape.layout.n();
        let c = &self.coefficients;
        self.waves.drop_section(n, (c.k[1], c.t[1]), c.loss_gain);
        self.shape.drop_section();
        self.coefficients.drop_section(n);
    }

    /// Glides to `shape` (over [`SMOOTHING_TIME_S`](crate::tract::SMOOTHING_TIME_S)).
    pub fn set_shape(&mut self, shape: &AreaFunction) -> Result<(), TractError> {
        self.set_morph(shape, shape, 0.0)
    }

    /// Glides to the shape `(1 − x)·a + x·b`: the two area functions, each stretched to
    /// the tract length, mixed section by section. `x` is clamped to 0–1.
    pub fn set_morph(
        &mut self,
        a: &AreaFunction,
        b: &AreaFunction,
        x: f64,
    ) -> Result<(), TractError> {
        // A voice sets the morph on every sample while it moves, with the same two shapes:
        // only a new shape is checked and costs the logarithms of a layout (the shapes in
        // use were checked when they were set).
        let layout = &mut self.shape.layout;
        let (sa, sb) = layout.shapes();
        if a.areas_m2 != sa || b.areas_m2 != sb {
            check_shape(a)?;
            check_shape(b)?;
            layout.store_shapes(&a.areas_m2, &b.areas_m2);
            layout.lay(false);
        }
        self.set_morph_position(x);
        Ok(())
    }

    /// Moves the mix between the two shapes of the last [`set_morph`](Self::set_morph),
    /// 0 = the first, 1 = the second.
    pub fn set_morph_position(&mut self, x: f64) {
        let shape = &mut self.shape;
        shape.glide.set_morph(x);
        self.simd.out_of_line(|| shape.glide.aim(&shape.layout));
    }

    /// Takes the articulation of the control period beginning (see [`Articulation`]): the
    /// constriction narrows the vowel's areas (`constriction`), moving there over the
    /// period without the vowel's glide, since the phoneme timeline moves it already; the
    /// velum's port opens the nose (`nose`), ramping over the period; the noise's filter
    /// takes the corner of the tract's length (`waves::NoiseFilter`). A vowel's
    /// articulation changes nothing. Never allocates.
    pub fn set_articulation(&mut self, a: &Articulation) {
        self.shape.set_constriction(a.constriction, self.jaw(a));
        let (cm, fs) = (self.shape.params.tract_length_cm, self.rate.host_hz());
        if a.constriction.is_some() {
            self.waves.noise_filter.set_corner_of(&waves::NoiseFilter::new(cm, fs));
        }
        self.waves.nose.set_port(a.velum_m2, cm, ramp::GLIDE_PERIOD);
    }

    /// The jaw that `a`'s constriction raises, if it makes its noise at the teeth (see
    /// `constriction`): the front cavity's widest area scaled with the tract (× s², s its
    /// length over the man's 17 cm), reached as far as the phoneme is.
    fn jaw(&self, a: &Articulation) -> Option<constriction::Jaw> {
        a.constriction.filter(constriction::at_the_teeth)?;
        let s = self.shape.params.tract_length_cm / DEFAULT_TRACT_LENGTH_CM;
        Some(constriction::Jaw {
            front_m2: constriction::FRONT_CAVITY_M2 * s * s,
            degree: a.phoneme.map_or(1.0, |(_, d)| d),
        })
    }

    /// Silence inside; the shape jumps to its target.
    pub fn reset(&mut self) {
        self.waves.reset();
        self.rate.reset();
        self.snap();
    }

    /// Runs the junctions and the decimator on `simd` instead of the path
    /// [`Simd::detect`] chose at construction (to compare the paths).
    pub fn set_simd(&mut self, simd: Simd) {
        self.simd = simd;
    }

    /// The multiple of the host rate the tube runs at:
    /// [`tick_at_internal_rate`](Self::tick_at_internal_rate) takes this many flow samples
    /// per host sample.
    pub const fn internal_factor(&self) -> usize {
        self.rate.factor()
    }

    /// One host sample: glottal flow `u_m3_per_s` in, radiated pressure out, Pa.
    #[inline]
    pub fn tick(&mut self, u_m3_per_s: f64) -> f64 {
        let mut out = [0.0];
        self.render(&[u_m3_per_s], &mut out);
        out[0]
    }

    /// [`render`](Self::render) with the turbulence source's pressure `frication_pa` (Pa,
    /// one value per host sample) entering at the constriction (see `constriction`).
    #[inline]
    pub fn render_with_frication(
        &mut self,
        u_m3_per_s: &[f64],
        frication_pa: &[f64],
        out: &mut [f64],
    ) {
        let flow = HostFlow::new(u_m3_per_s, self.rate.factor());
        self.simd.run(Block { tube: self, flow, noise: frication_pa, out });
    }

    /// [`render_at_internal_rate`](Self::render_at_internal_rate) with the turbulence
    /// source's pressure `frication_pa`, one value per host sample (see
    /// [`render_with_frication`](Self::render_with_frication)).
    #[inline(never)]
    pub fn render_at_internal_rate_with_frication(
        &mut self,
        u_m3_per_s: &[f64],
        frication_pa: &[f64],
        out: &mut [f64],
    ) {
        let factor = self.rate.factor();
        let flow = InternalFlow::new(u_m3_per_s, factor, u_m3_per_s.len() / factor);
        self.simd.run(Block { tube: self, flow, noise: frication_pa, out });
    }

    /// One host sample from flow already sampled at the internal rate, oldest first, Pa:
    /// `u_m3_per_s` holds [`internal_factor`](Self::internal_factor) samples (the
    /// first that many are taken; a shorter slice is padded with its last sample). The
    /// last one is at the host sample's instant, as in [`tick`](Self::tick), which
    /// interpolates them from one host sample to the next instead.
    ///
    /// An oversampled glottal source at the tube's rate feeds it this way without being
    /// decimated first: one low-pass in the chain instead of two, which saves the
    /// source's decimator and its delay.
    #[inline]
    pub fn tick_at_internal_rate(&mut self, u_m3_per_s: &[f64]) -> f64 {
        let mut out = [0.0];
        let flow = InternalFlow::new(u_m3_per_s, self.rate.factor(), 1);
        self.simd.run(Block { tube: self, flow, noise: &[], out: &mut out });
        out[0]
    }

    /// Renders `out.len()` host samples from flow at the host rate (see
    /// [`tick`](Self::tick)).
    #[inline]
    pub fn render(&mut self, u_m3_per_s: &[f64], out: &mut [f64]) {
        let flow = HostFlow::new(u_m3_per_s, self.rate.factor());
        self.simd.run(Block { tube: self, flow, noise: &[], out });
    }

    /// Renders `out.len()` host samples from flow at the internal rate,
    /// [`internal_factor`](Self::internal_factor) samples per host sample, oldest first
    /// (see [`tick_at_internal_rate`](Self::tick_at_internal_rate)).
    #[inline(never)]
    pub fn render_at_internal_rate(&mut self, u_m3_per_s: &[f64], out: &mut [f64]) {
        let factor = self.rate.factor();
        let flow = InternalFlow::new(u_m3_per_s, factor, u_m3_per_s.len() / factor);
        self.simd.run(Block { tube: self, flow, noise: &[], out });
    }

    /// Jumps to the target shape.
    fn snap(&mut self) {
        self.shape.snap(&mut self.coefficients);
    }

    /// Sections for the current length, the shapes laid over them.
    fn lay_out(&mut self) {
        let coupled = self.coupled();
        self.shape.lay_out(&mut self.coefficients, coupled);
    }
}

impl Tube {
    /// Couples the glottal end to the glottis (see `tract::tube::coupling`): instead of
    /// a flow source behind the constant glottal reflection, each step takes the flow
    /// eq. (13) would give into free air (`U0`, with the pressure of
    /// [`set_subglottal_pressure`](Self::set_subglottal_pressure)) and lets through the
    /// flow the transglottal pressure drives, Titze's (2008) wave-reflection form; a
    /// closed glottis reflects fully.
    ///
    /// The loss that the constant reflection stood for, `−ln(r)·c/(2πL)` of bandwidth on
    /// every resonance, becomes a propagation loss of the walls: with the glottis closed
    /// the formants then keep the bandwidths of the uncoupled tube (and a released note's
    /// ring dies away as fast), and while it is open the glottis adds its own, varying
    /// loss on top, as in a real voice.
    pub fn set_coupled(&mut self, coupled: bool) {
        if coupled != self.coupled() {
            self.waves.glottal_end.set_coupled(coupled);
            self.shape.set_loss_gain(&mut self.coefficients, coupled);
            self.shape.update_coefficients(&mut self.coefficients);
        }
    }

    /// Whether the glottal end is coupled ([`set_coupled`](Self::set_coupled)).
    pub const fn coupled(&self) -> bool {
        self.waves.glottal_end.coupled()
    }

    /// The subglottal pressure Ps of the coupled flow for the steps to come, Pa (no
    /// effect uncoupled).
    #[inline]
    pub fn set_subglottal_pressure(&mut self, ps_pa: f64) {
        self.waves.glottal_end.set_subglottal_pressure(ps_pa);
    }

    /// The pressure just above the glottis after the latest step, `2·p⁻ + Z1·U`, Pa:
    /// what the coupled glottis feels (0 uncoupled, where the glottis is the paper's,
    /// opening into free air).
    pub const fn supraglottal_pressure_pa(&self) -> f64 {
        let end = &self.waves.glottal_end;
        if end.coupled() { end.supra_pa } else { 0.0 }
    }

    /// The flow through the glottis of the latest step, m³/s (coupled; 0 uncoupled,
    /// whose flow is the source's).
    pub const fn coupled_flow_m3_per_s(&self) -> f64 {
        let end = &self.waves.glottal_end;
        if end.coupled() { end.flow_m3_per_s } else { 0.0 }
    }
}

/// A block of host samples through a tube, compiled once per SIMD path ([`Simd::run`]).
struct Block<'a, F> {
    tube: &'a mut Tube,
    flow: F,
    /// The turbulence source's pressure of each host sample, Pa (empty: none).
    noise: &'a [f64],
    out: &'a mut [f64],
}

impl<F: Inflow> Kernel for Block<'_, F> {
    type Output = ();

    /// A shape that moves takes its coefficients' step on every host sample; a still one
    /// renders the rest of the block at once. The waves' state stays in locals for the
    /// whole block ([`Waves::steps`]).
    #[inline(always)]
    fn run<L: Lanes>(self, lanes: L) {
        let Self { tube, mut flow, noise, out } = self;
        let Tube { rate, shape, coefficients, waves, .. } = tube;
        let coupled = waves.glottal_end.coupled();
        let mut steps = waves.steps(shape.layout.grid());
        let len = out.len().min(flow.host_samples());
        let mut s = 0;
        while s < len {
            let end = if shape.moving() {
                shape.step(coefficients, coupled, lanes);
                s + 1
            } else {
                len
            };
            let c = &*coefficients;
            let junctions = steps.junctions(c);
            let samples = (s..end).zip(&mut out[s..end]);
            // A vowel's host samples ask nothing of the nose or the noise: decided once
            // for the stretch, so that their loop is the tube's alone.
            if steps.consonant_possible(c) {
                let junctions = steps.with_velum(c, junctions);
                for (s, o) in samples {
                    let consonant = steps.host_sample(c, noise, s);
                    *o = host_sample(
                        &mut steps,
                        rate,
                        &mut flow,
                        (c, junctions),
                        lanes,
                        s,
                        consonant,
                    );
                }
            } else {
                for (s, o) in samples {
                    *o = host_sample(&mut steps, rate, &mut flow, (c, junctions), lanes, s, false);
                }
            }
            s = end;
        }
    }
}

/// One host sample `s` of a block: the internal steps from its flow (a consonant's when
/// `consonant`) and the decimated output, Pa.
#[inline(always)]
fn host_sample<F: Inflow, L: Lanes>(
    steps: &mut waves::Steps<'_>,
    rate: &mut HostRate,
    flow: &mut F,
    (c, junctions): (&Coefficients, waves::Junctions<'_>),
    lanes: L,
    s: usize,
    consonant: bool,
) -> f64 {
    flow.begin(s, rate.last_flow());
    let mut last = 0.0;
    for m in 0..rate.factor() {
        last = steps.step(c, junctions, lanes, flow.step(m), consonant);
        rate.push(last);
    }
    rate.set_last_flow(flow.end());
    rate.output(lanes, last)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vowel::{Vowel, VowelData};

    /// A block renders as its samples one by one do, to the bit, whatever the block's
    /// length, for a still shape and one whose morph and length move (the block keeps the
    /// waves' state in locals and steps a moving shape's coefficients per sample), fed at
    /// the host rate and at the internal rate, on both SIMD paths.
    #[test]
    fn a_block_renders_as_its_samples_one_by_one() {
        let data = VowelData::builtin().unwrap();
        let (a, b) = (data.area_function(Vowel::Aa), data.area_function(Vowel::Uw));
        let fs = 48_000.0;
        let flow = |i: usize| 1e-4 * (1.0 + (i as f64 * 0.031).sin()).powi(3);
        let render = |block: usize, simd: Simd, internal: bool, moving: bool| {
            // At the length the moves start from.
            let params = TubeParams { tract_length_cm: 18.0, ..TubeParams::default() };
            let mut tube = Tube::new(fs, params, a).unwrap();
            tube.set_simd(simd);
            let k = tube.internal_factor();
            let mut out = vec![0.0; 4_000];
            // A moving shape moves on every control period, as the engine moves it.
            let period = if moving { 32 } else { out.len() };
            for (p, samples) in out.chunks_mut(period).enumerate() {
                if moving {
                    let x = 0.5 + 0.5 * (p as f64 * 0.05).sin();
                    tube.set_morph(a, b, x).unwrap();
                    assert!(tube.move_tract_length_cm(17.0 + 2.0 * x).unwrap());
                }
                for (j, chunk) in samples.chunks_mut(block).enumerate() {
                    let from = p * period + j * block;
                    let to = from + chunk.len();
                    if internal {
                        let u: Vec<f64> = (from * k..to * k).map(flow).collect();
                        if block == 1 {
                            chunk[0] = tube.tick_at_internal_rate(&u);
                        } else {
                            tube.render_at_internal_rate(&u, chunk);
                        }
                    } else {
                        let u: Vec<f64> = (from..to).map(flow).collect();
                        if block == 1 {
                            chunk[0] = tube.tick(u[0]);
                        } else {
                            tube.render(&u, chunk);
                        }
                    }
                }
            }
            out
        };
        for simd in [Simd::Baseline, Simd::best_available()] {
            for (internal, moving) in [(false, false), (false, true), (true, false), (true, true)] {
                let one_by_one = render(1, simd, internal, moving);
                assert!(one_by_one.iter().any(|&y| y.abs() > 1e-3), "{simd:?}");
                for block in [5, 7, 32, 1_000] {
                    let blocks = render(block, simd, internal, moving);
                    assert!(
                        blocks.iter().zip(&one_by_one).all(|(x, y)| x.to_bits() == y.to_bits()),
                        "{} internal {internal} moving {moving}: blocks of {block}",
                        simd.name()
                    );
                }
            }
        }
    }

    /// A tube moved to a length lays the same sections, to rounding, as one laid there
    /// afresh, once its moves stop: the running sums and the crate's exponential stand
    /// for the per-section integrals and the library's exponential, nothing more. While
    /// the length moves on every control period, the layout lags by fewer than
    /// [`layout::RELAY_MOVES`] moves.
    #[test]
    fn moved_sections_are_the_laid_ones() {
        let data = VowelData::builtin().unwrap();
        let (a, b) = (data.area_function(Vowel::Aa), data.area_function(Vowel::Iy));
        let mut tube = Tube::new(48_000.0, TubeParams::default(), a).unwrap();
        tube.set_morph(a, b, 0.3).unwrap();
        let mut worst: f64 = 0.0;
        for step in 0..=40 {
            // 17 → 15 cm and back, by at most one section per move.
            let cm = 17.0 - 2.0 * (core::f64::consts::PI * f64::from(step) / 40.0).sin();
            assert!(tube.move_tract_length_cm(cm).unwrap(), "{cm} cm");
            assert!(tube.shape.relays.state().0 < layout::RELAY_MOVES);
            // The moves stop: the layout follows within two glide periods.
            for _ in 0..2 * ramp::GLIDE_PERIOD {
                tube.tick(1e-4);
            }
            assert!(!tube.shape.relays.state().1);
            let layout = &mut tube.shape.layout;
            let moved = layout.clone();
            layout.lay(false);
            for (moved, laid) in moved.laid().iter().zip(layout.laid()) {
                for (x, y) in moved.sections_m2.iter().zip(laid.sections_m2) {
                    worst = worst.max((x / y - 1.0).abs());
                }
            }
        }
        assert!(worst < 1e-12, "relative difference {worst:e}");
        let (sa, sb) = tube.shape.layout.shapes();
        assert_ne!(sa, sb);
    }
}
