//! The tube's shape and what follows from it: where the shapes are laid (`layout`), when
//! a moving length lays them anew (`layout::Relays`), how the areas glide there (`glide`),
//! and the coefficients they give, at once or along the ramp of a glide period (`ramp`).
//! The shape writes the [`Coefficients`]; the waves only read them.

use super::coefficients::{Coefficients, EndCoefficients, first_area_m2, loss_gain};
use super::constriction::{Jaw, NoiseSite, junction_at, superpose};
use super::glide::Glide;
use super::layout::{Grid, Layout, Relays};
use super::nose::VELUM_PLACE_FRAC;
use super::params::TubeParams;
use super::ramp::CoefficientRamp;
use crate::dsp::simd::Lanes;
use crate::tract::Constriction;

/// A tube's parameters and shape, and its coefficients' ramp.
#[derive(Clone, Debug)]
pub(super) struct Shape {
    pub params: TubeParams,
    /// The tube's internal rate, Hz.
    rate_hz: f64,
    pub layout: Layout,
    pub relays: Relays,
    pub glide: Glide,
    /// The coefficients' ramp over the present glide period, boxed so that a tube is not
    /// much larger than the other tracts.
    ramp: Box<CoefficientRamp>,
    /// Whether the ramp runs: the ramp's own state, kept here so that a still tube's
    /// samples do not reach into the boxed ramp.
    ramping: bool,
    /// A consonant's constriction over the glided vowel (see `constriction`), and the
    /// areas it leaves, m²: the glide smooths the vowel, the constriction moves as the
    /// phoneme timeline moves it.
    constriction: Option<Constriction>,
    jaw: Option<Jaw>,
    sounding: Vec<f64>,
    sounding_lip_m2: f64,
}

impl Shape {
    /// The shape `areas` for a tube at the host rate `fs_hz` running at `rate_hz`, with
    /// up to `sections` sections and junction arrays of length `len`; not yet laid out.
    pub fn new(
        params: TubeParams,
        (fs_hz, rate_hz): (f64, f64),
        sections: usize,
        len: usize,
        areas: &[f64],
    ) -> Self {
        Self {
            params,
            rate_hz,
            layout: Layout::new(sections - 1, areas),
            relays: Relays::default(),
            glide: Glide::new(sections, fs_hz),
            ramp: Box::new(CoefficientRamp::new(len)),
            ramping: false,
            constriction: None,
            jaw: None,
            sounding: vec![0.0; sections],
            sounding_lip_m2: 0.0,
        }
    }

    /// Takes the constriction of the period beginning and the jaw it raises: the areas
    /// move to them over the next glide period (a ramp of the coefficients), without the
    /// vowel's glide.
    pub fn set_constriction(&mut self, c: Option<Constriction>, jaw: Option<Jaw>) {
        if c != self.constriction || jaw != self.jaw {
            self.constriction = c;
            self.jaw = jaw;
            self.glide.start();
        }
    }

    /// The constriction and the jaw last set.
    pub const fn constriction(&self) -> (Option<Constriction>, Option<Jaw>) {
        (self.constriction, self.jaw)
    }

    /// The areas the sections sound with: the glided vowel's, narrowed by the
    /// constriction if there is one; and the lips' opening, m².
    pub fn sounding_areas(&self) -> (&[f64], f64) {
        match self.constriction {
            Some(_) => (&self.sounding, self.sounding_lip_m2),
            None => (self.glide.areas(), self.glide.lip_area_m2()),
        }
    }

    /// Whether the coefficients move: the areas glide, or the ramp runs.
    #[inline(always)]
    pub const fn moving(&self) -> bool {
        self.ramping || self.glide.gliding()
    }

    /// The grid of a tube `cm` long.
    pub fn grid_for(&self, cm: f64) -> Grid {
        self.layout.grid_for(cm, self.rate_hz, self.params.speed_of_sound_m_per_s)
    }

    /// The loss gain of `c` for the present length (`coupled` or not).
    pub fn set_loss_gain(&self, c: &mut Coefficients, coupled: bool) {
        c.loss_gain = loss_gain(&self.params, coupled, self.rate_hz);
    }

    /// Sections for the present length, the shapes laid over them.
    pub fn lay_out(&mut self, c: &mut Coefficients, coupled: bool) {
        let grid = self.grid_for(self.params.tract_length_cm);
        self.layout.set_grid(grid);
        // The junctions beyond the last section scatter nothing (see `Waves::steps`).
        c.silence_from(grid.n);
        self.relay(c, coupled, false);
    }

    /// The shapes laid anew over the present sections, to glide to: exactly, or for a
    /// sounding tube that follows a moving length (`moving`) by the running sums.
    #[inline(always)]
    pub fn relay(&mut self, c: &mut Coefficients, coupled: bool, moving: bool) {
        self.set_loss_gain(c, coupled);
        self.layout.lay(moving);
        self.relays.laid();
        self.glide.aim(&self.layout);
    }

    /// A move of the length to `grid` (a section added or dropped already, when it
    /// `resized` the grid): the shapes are laid anew now or within a few moves.
    #[inline(always)]
    pub fn moved(&mut self, c: &mut Coefficients, coupled: bool, grid: Grid, resized: bool) {
        self.layout.set_grid(grid);
        if self.relays.moved(resized) {
            self.relay(c, coupled, true);
        } else {
            // The delays follow at once; the coefficients (the first section's fade
            // with them) at the next glide period; the shape's layout within a few
            // moves, or one glide period after the moves stop.
            self.glide.start();
        }
    }

    /// A section added at the glottis end: the areas move up one; the coefficients keep
    /// their present values.
    pub fn add_section(&mut self) {
        self.glide.add_section(self.layout.n());
        self.stop_ramp();
    }

    /// Section 0 dropped: the areas move down one; the coefficients keep their present
    /// values.
    pub fn drop_section(&mut self) {
        self.glide.drop_section(self.layout.n());
        self.stop_ramp();
    }

    fn stop_ramp(&mut self) {
        self.ramp.stop();
        self.ramping = false;
    }

    /// Jumps to the target shape and its coefficients.
    pub fn snap(&mut self, c: &mut Coefficients) {
        self.glide.snap(self.layout.n());
        self.update_coefficients(c);
    }

    /// The coefficients of the present areas, at once (no ramp).
    pub fn update_coefficients(&mut self, c: &mut Coefficients) {
        let ends = self.aim_coefficients(c);
        self.ramp.jump(c, self.layout.n(), ends);
        self.ramping = false;
    }

    /// One host sample of a shape that glides or whose coefficients ramp: the
    /// coefficients step along the present glide period's ramp, and a new period starts
    /// when one ends and the shape is still gliding (see `ramp`). The waves move at the
    /// internal rate, the coefficients at the host rate, the shape once per period.
    #[inline(always)]
    pub fn step<L: Lanes>(&mut self, c: &mut Coefficients, coupled: bool, lanes: L) {
        if !self.ramping {
            lanes.out_of_line(|| self.glide_period(c, coupled));
        }
        self.ramp.advance(c, self.layout.n(), lanes);
        self.ramping = self.ramp.is_running();
    }

    /// Moves the areas one glide period towards their targets and starts the
    /// coefficients' ramp to them. Inline into [`Lanes::out_of_line`], with what it calls
    /// once a period, so that their loops run in the kernel's lanes.
    #[inline(always)]
    fn glide_period(&mut self, c: &mut Coefficients, coupled: bool) {
        if self.relays.period() {
            self.relay(c, coupled, true);
        }
        let n = self.layout.n();
        self.glide.period(n);
        let ends = self.aim_coefficients(c);
        self.ramp.start(c, n, ends);
        self.ramping = true;
    }

    /// The coefficients of the present areas: the junctions' into the ramp's targets,
    /// the ends' returned. (`view` computes the junctions' in f64.)
    #[inline(always)]
    fn aim_coefficients(&mut self, c: &mut Coefficients) -> EndCoefficients {
        let grid = self.layout.grid();
        let n = grid.n;
        let (area, lip_area) = match &self.constriction {
            Some(k) => {
                let lip = self.glide.lip_area_m2();
                self.sounding_lip_m2 =
                    superpose(k, self.jaw, grid, self.glide.areas(), lip, &mut self.sounding);
                (&self.sounding[..n], self.sounding_lip_m2)
            }
            None => (&self.glide.areas()[..n], self.glide.lip_area_m2()),
        };
        let first = first_area_m2(area[0], area[1], grid.frac);
        self.ramp.aim(area, first, c.loss_gain);
        let rho_c =
            self.params.radiation.air_density_kg_per_m3 * self.params.speed_of_sound_m_per_s;
        c.noise =
            self.constriction.map(|k| NoiseSite::of(&k, grid, area, rho_c)).unwrap_or_default();
        let velum = junction_at(VELUM_PLACE_FRAC, grid, false);
        c.velum_junction = velum;
        let sides = (if velum == 1 { first } else { area[velum - 1] }, area[velum]);
        let mut ends =
            EndCoefficients::of(&self.params, first, area[n - 1], lip_area, self.rate_hz);
        ends.velum_sides_m2 = sides;
        ends
    }
}
