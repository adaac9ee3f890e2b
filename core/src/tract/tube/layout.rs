//! Where the area functions fall on the tube's sections. A length becomes whole sections
//! and a fraction of one, which lengthens the first section (see the module docs of
//! [`crate::tract`] for why at the glottis end); each of the morph's two shapes, stretched
//! to the length, gives every section the geometric mean of its areas over the section
//! (the mean of their logarithms). And when a sounding tube whose length moves lays its
//! shapes anew ([`Relays`]).

use crate::dsp::fastmath;
use crate::vowel::{MAX_SHAPE_SECTIONS, mean_section_area};

/// The most whole sections a sounding tube adds or drops in one move of its length
/// ([`super::Tube::move_tract_length_cm`]): the fractional section's delays hold the waves
/// of one section, so only one can be added or dropped at a time.
pub const MAX_MOVE_SECTIONS: usize = 1;

/// A sounding tube whose length moves on every control period lays its shapes over the
/// sections anew on every this many moves (and on every move that adds or drops a
/// section, and one glide period after the moves stop): its delays follow each move at
/// once, and only the shapes' layout lags, by a few control periods, well within the
/// shape's own glide of [`crate::tract::SMOOTHING_TIME_S`]. Laying the shapes (a division
/// and an exponential per section and shape) was most of what a moving length cost.
pub(super) const RELAY_MOVES: usize = 4;

/// How many whole sections a tube has and the fraction of one that lengthens its first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Grid {
    /// Active sections; the first one is `1 + frac` sections long.
    pub n: usize,
    pub frac: f64,
}

impl Grid {
    /// The grid of a tube `cm` long at `rate_hz` with sound speed `c_m_per_s`: at least
    /// two sections and at most `max_sections`.
    pub fn for_length(cm: f64, rate_hz: f64, c_m_per_s: f64, max_sections: usize) -> Self {
        let exact = cm / 100.0 * rate_hz / c_m_per_s;
        let n = (exact.floor() as usize).clamp(2, max_sections);
        Self { n, frac: (exact - n as f64).clamp(0.0, 1.0) }
    }
}

/// One area function as the layout reads it: its areas, their logarithms, and the
/// running sums of the logarithms (from 0, one more than the areas), from which a moving
/// tube takes each section's mean logarithm at the cost of its two ends.
#[derive(Clone, Debug)]
struct LogShape {
    areas_m2: Vec<f64>,
    logs: Vec<f64>,
    sums: Vec<f64>,
}

impl LogShape {
    fn new() -> Self {
        Self {
            areas_m2: Vec::with_capacity(MAX_SHAPE_SECTIONS),
            logs: Vec::with_capacity(MAX_SHAPE_SECTIONS),
            sums: Vec::with_capacity(MAX_SHAPE_SECTIONS + 1),
        }
    }

    /// Keeps `areas` (checked, within the buffers' capacity) and their logarithms.
    fn store(&mut self, areas: &[f64]) {
        self.areas_m2.clear();
        self.areas_m2.extend_from_slice(areas);
        self.logs.clear();
        self.logs.extend(areas.iter().map(|x| x.ln()));
        self.sums.clear();
        self.sums.push(0.0);
        let mut sum = 0.0;
        for l in &self.logs {
            sum += l;
            self.sums.push(sum);
        }
    }

    /// The area at the lips, m².
    fn lip_area_m2(&self) -> f64 {
        self.areas_m2.last().copied().unwrap_or(1e-4)
    }

    /// The geometric mean of the shape over each section of `grid`, into `sections`.
    fn lay(&self, grid: Grid, sections: &mut [f64]) {
        let Grid { n, frac } = grid;
        let exact = n as f64 + frac;
        for (i, section) in sections[..n].iter_mut().enumerate() {
            // Section 0 is `1 + frac` sections long.
            let from = if i == 0 { 0.0 } else { (i as f64 + frac) / exact };
            let to = (i as f64 + 1.0 + frac) / exact;
            *section = mean_section_area(&self.logs, from, to).exp();
        }
    }

    /// [`lay`](Self::lay) for a tube whose length moves: each section's mean logarithm
    /// from the running sums at its two ends (each end shared by two sections), and
    /// [`fastmath::exp`]. The same means as `lay`'s to rounding (the test
    /// `moved_sections_are_the_laid_ones` of the tube), at about a third of the cost. A
    /// tube laid afresh, as the tuner lays it, keeps `lay`, so that the tuned table's
    /// digits depend on nothing else.
    #[inline(always)]
    fn lay_moved(&self, grid: Grid, sections: &mut [f64]) {
        let Grid { n, frac } = grid;
        let (logs, sums) = (&self.logs[..], &self.sums[..]);
        let Some(last) = logs.len().checked_sub(1) else {
            return;
        };
        // A section but the first spans `points / (n + frac)` of the shape's points.
        let per_section = logs.len() as f64 / (n as f64 + frac);
        let inv_span = 1.0 / per_section;
        let sections = &mut sections[..n];
        let sums = &sums[..=last];
        // The integral of the logarithms from the shape's start to `p` points (0…len):
        // the running sum up to the point `p` falls in, `⌊p⌋` at most the last, and that
        // point's share. The ends rise from section to section, so the point is found by
        // walking on from the last one (and counted in floating point too, exactly).
        let (mut point, mut at) = (0usize, 0.0f64);
        // Section 0 is `1 + frac` sections long.
        let mut below = 0.0;
        for (i, section) in sections.iter_mut().enumerate() {
            let p = (i as f64 + 1.0 + frac) * per_section;
            while point < last && at + 1.0 <= p {
                (point, at) = (point + 1, at + 1.0);
            }
            let up_to = sums[point] + (p - at) * logs[point];
            *section = if i == 0 { up_to / p } else { (up_to - below) * inv_span };
            below = up_to;
        }
        // Apart, so that the exponentials run in lanes.
        for section in sections {
            *section = fastmath::exp(*section);
        }
    }
}

/// The morph's two shapes and their areas over each section of the grid.
#[derive(Clone, Debug)]
pub(super) struct Layout {
    grid: Grid,
    /// The most sections the tube's buffers hold.
    max_sections: usize,
    a: LogShape,
    b: LogShape,
    /// The two shapes are the same.
    same: bool,
    /// The areas of `a` and of `b` over each section, m²: computed when a shape or the
    /// grid changes, so that a moving morph only mixes them.
    laid_a: Vec<f64>,
    laid_b: Vec<f64>,
}

impl Layout {
    /// A layout for up to `max_sections` sections, of the shape `areas` at the grid's
    /// smallest, not yet laid.
    pub fn new(max_sections: usize, areas: &[f64]) -> Self {
        let mut layout = Self {
            grid: Grid { n: 2, frac: 0.0 },
            max_sections,
            a: LogShape::new(),
            b: LogShape::new(),
            same: true,
            laid_a: vec![0.0; max_sections + 1],
            laid_b: vec![0.0; max_sections + 1],
        };
        layout.store_shapes(areas, areas);
        layout
    }

    pub const fn grid(&self) -> Grid {
        self.grid
    }

    pub const fn n(&self) -> usize {
        self.grid.n
    }

    /// The grid of a tube `cm` long (see [`Grid::for_length`]).
    pub fn grid_for(&self, cm: f64, rate_hz: f64, c_m_per_s: f64) -> Grid {
        Grid::for_length(cm, rate_hz, c_m_per_s, self.max_sections)
    }

    /// Takes `grid`; the shapes are laid over it by [`lay`](Self::lay).
    pub fn set_grid(&mut self, grid: Grid) {
        self.grid = grid;
    }

    /// The two shapes, as stored.
    pub fn shapes(&self) -> (&[f64], &[f64]) {
        (&self.a.areas_m2, &self.b.areas_m2)
    }

    /// Keeps the two shapes of the morph (checked ones).
    pub fn store_shapes(&mut self, a: &[f64], b: &[f64]) {
        self.a.store(a);
        self.b.store(b);
        self.same = a == b;
    }

    /// Lays both shapes over the grid: by exact integrals, or, for a sounding tube that
    /// follows a moving length (`moving`), by the running sums
    /// ([`LogShape::lay_moved`]).
    #[inline(always)]
    pub fn lay(&mut self, moving: bool) {
        let grid = self.grid;
        let n = grid.n;
        let shapes = [(&self.a, &mut self.laid_a), (&self.b, &mut self.laid_b)];
        for (shape, laid) in shapes.into_iter().take(if self.same { 1 } else { 2 }) {
            if moving {
                shape.lay_moved(grid, laid);
            } else {
                shape.lay(grid, laid);
            }
        }
        if self.same {
            self.laid_b[..n].copy_from_slice(&self.laid_a[..n]);
        }
    }

    /// The two shapes as laid.
    pub fn laid(&self) -> [Laid<'_>; 2] {
        let n = self.grid.n;
        [
            Laid { sections_m2: &self.laid_a[..n], lips_m2: self.a.lip_area_m2() },
            Laid { sections_m2: &self.laid_b[..n], lips_m2: self.b.lip_area_m2() },
        ]
    }
}

/// One shape laid over the grid: its areas over each section and at the lips, m².
#[derive(Clone, Copy, Debug)]
pub(super) struct Laid<'a> {
    pub sections_m2: &'a [f64],
    pub lips_m2: f64,
}

/// When a sounding tube whose length moves lays its shapes anew (see [`RELAY_MOVES`]).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Relays {
    /// A moved grid whose shapes are not yet laid.
    pending: bool,
    /// Moves since the shapes were last laid.
    moves: usize,
    /// A move came since the last glide period.
    moved: bool,
}

impl Relays {
    /// A move of the length; whether its shapes are to be laid now (always when it
    /// `resized` the grid). If not, they are pending.
    pub fn moved(&mut self, resized: bool) -> bool {
        self.moved = true;
        self.moves += 1;
        let now = resized || self.moves >= RELAY_MOVES;
        if !now {
            self.pending = true;
        }
        now
    }

    /// The start of a glide period: whether pending shapes are to be laid now, as no
    /// move came during the last period.
    pub fn period(&mut self) -> bool {
        let due = self.pending && !self.moved;
        self.moved = false;
        due
    }

    /// The shapes were laid.
    pub fn laid(&mut self) {
        (self.pending, self.moves) = (false, 0);
    }

    /// Moves since the shapes were last laid, and whether a lay is pending.
    #[cfg(test)]
    pub const fn state(&self) -> (usize, bool) {
        (self.moves, self.pending)
    }
}
