//! The nose: a side branch of the tube at the velum, joined to the tube by a three-port
//! junction and radiating at the nostrils.
//!
//! Its areas are `assets/phonemes/nasal-tract.csv`'s: 19 sections of 0.6 cm from the
//! velum to the nostrils (Dang, Honda & Suzuki 1994, subject 1, as VocalTractLab takes
//! them), both passages together, scaled with the voice (lengths × s, areas × s², s the
//! tract's length over the man's 17 cm); the port tapers into the fixed nose as
//! VocalTractLab sets it, `A_i = A_port + i²·(A_4 − A_port)/16` over the first four
//! table sections. The paranasal sinuses of the table are left out.
//!
//! The nose's sections are `m` steps of the tube's internal rate long, `m` the most that
//! keeps its own rate (the internal rate over `m`) at least [`MIN_NOSE_RATE_HZ`]: two at
//! 80–96 kHz, four at 192 kHz. A lattice whose every delay is `m` steps is `m` lattices
//! of one-step sections at the rate over `m`, taking the steps in turn, each the whole
//! nose; its response is the single lattice's `H(zᵐ)`. So each step scatters one of them,
//! an `m`-th of the junctions of a nose laid at the internal rate, and below half its own
//! rate (20 kHz and more) it responds as a nose laid at that rate. At every host rate the
//! nose so has nearly the same sections (0.73–0.875 cm, against the table's 0.6), and its
//! length is rounded to whole ones (within half a section, 0.44 cm at 40 kHz). Each
//! section takes the table's mean over its span (`Nose::lay`).
//!
//! The junction at the velum (the table's place, 0.527 of the tract from the glottis, the
//! top of Stevens' pharynx) joins the tube's two sections there and the nose's first,
//! whose area is the velopharyngeal port's: the pressure is the same in all three and
//! the flows sum to zero. In power-normalised waves `w = p/√Z`, with `vᵢ = √(Aᵢ/ΣA)`,
//! the junction's pressure is `2·Σ vᵢ·wᵢ⁺` (over √Z̄ of the three in parallel) and each
//! wave leaving is `vᵢ·p − wᵢ⁺`: a reflection about `v`, orthogonal, so the junction
//! conserves the waves' energy whatever the areas do, and with the port closed it is the
//! tube's two-port junction. The nostrils radiate as the lips do (Flanagan's load through
//! the nostrils' 0.76 cm² × s²), and their flow adds to the lips' at the listener.
//!
//! With the port closed the branch is skipped: once the waves left in it have died away
//! (below [`SILENT_ENERGY`]) it costs nothing and the tube sounds as it did without it.

use std::sync::OnceLock;

use super::JUNCTION_GROUP as GROUP;
use super::constriction::CLOSURE_FLOOR_M2;
use super::params::TubeParams;
use crate::dsp::simd::Lanes;
use crate::tract::radiation::{LipReflection, lip_reflection};
use crate::vowel::{DataError, data_error, data_number, data_rows, mean_section_area};

/// The least rate the nose's own lattices run at, Hz: sections of at most c/40 kHz,
/// 0.875 cm at the default speed of sound, against the table's 0.6 cm, and a response true
/// to 20 kHz, above what the glottis puts into it.
pub(super) const MIN_NOSE_RATE_HZ: f64 = 40_000.0;

/// Where the nose joins the tract, a fraction of its length from the glottis
/// (`nasal-tract.csv`'s junction row: the man's pharynx, 8.9 of 16.9 cm, Stevens 1998
/// Table 1.1, used for every voice).
pub(super) const VELUM_PLACE_FRAC: f64 = 0.527;

/// The man's tract length the table's nose belongs to, cm.
const TABLE_TRACT_LENGTH_CM: f64 = 17.0;

/// The table sections over which the port tapers into the fixed nose (VocalTractLab's
/// four).
const TAPER_SECTIONS: f64 = 4.0;

/// The energy of the nose's waves (the sum of their squares, in the tube's normalised
/// waves of about 0.1 for a sung vowel) below which a closed nose is silent and skipped:
/// 10⁻²⁴, waves a million million times below the voice's.
const SILENT_ENERGY: f64 = 1e-24;

/// The loss of the nose's own walls, as the bandwidth it adds to a resonance whose waves
/// lie in the nose, Hz, on top of the tube's. The nasal passages are narrow, folded and
/// lined with soft mucosa, so that their resonances are far wider than the oral tract's
/// (Dang, Honda & Suzuki 1994; the murmur's first resonance is about 100 Hz wide, Stevens
/// 1998 ch. 6, `assets/phonemes/SOURCES.md`). With the tube's loss alone the nose was
/// almost lossless: the murmur's first resonance was a few hertz wide, and a narrow peak
/// near 1 kHz took a harmonic and lit up the woman's hum. This figure gives the murmur of
/// every voice about its 100 Hz (an impulse through the held tube of `[M]`).
const NASAL_LOSS_BANDWIDTH_HZ: f64 = 200.0;

/// The waves each lattice holds, and the junctions' slots: enough for the longest tract's
/// nose at the highest lattice rate (just under twice [`MIN_NOSE_RATE_HZ`]) in whole
/// groups of junctions and one more (`the_longest_nose_fits`), fixed so that the steps'
/// indices, clamped below it, need no checks.
const WAVES: usize = 64;

const FILE: &str = "assets/phonemes/nasal-tract.csv";
const NASAL_CSV: &str = include_str!("../../../../assets/phonemes/nasal-tract.csv");
const HEADER: &str = "kind,voice,index,length_cm,area_cm2,volume_cm3,attach_section,place_frac";

/// The man's nose as the table gives it.
#[derive(Clone, Debug, PartialEq)]
struct NasalTable {
    /// The sections' length, m, and their areas from the velum to the nostrils, m².
    section_m: f64,
    areas_m2: Vec<f64>,
    /// Their logarithms.
    logs: Vec<f64>,
    /// The radiating area of the nostrils, m².
    nostril_m2: f64,
    /// Where the branch joins, a fraction of the tract.
    place: f64,
}

fn nasal_table() -> Result<&'static NasalTable, DataError> {
    static TABLE: OnceLock<Result<NasalTable, DataError>> = OnceLock::new();
    TABLE.get_or_init(|| parse(NASAL_CSV)).as_ref().map_err(Clone::clone)
}

fn parse(text: &'static str) -> Result<NasalTable, DataError> {
    let mut sections = Vec::new();
    let (mut nostril, mut place, mut length) = (None, None, None);
    for (line, f) in data_rows(FILE, text, HEADER)? {
        if f.len() != 8 {
            return Err(data_error(FILE, line, format!("expected 8 fields, found {}", f.len())));
        }
        if f[1] != "man" {
            continue;
        }
        match f[0] {
            "section" => {
                let index = data_number(FILE, line, f[2], "index")? as usize;
                if index != sections.len() {
                    return Err(data_error(FILE, line, format!("section {index} out of order")));
                }
                let l = data_number(FILE, line, f[3], "length_cm")?;
                if length.is_some_and(|x| x != l) {
                    return Err(data_error(FILE, line, "the sections' lengths differ"));
                }
                length = Some(l);
                sections.push(data_number(FILE, line, f[4], "area_cm2")? * 1e-4);
            }
            "nostril" => nostril = Some(data_number(FILE, line, f[4], "area_cm2")? * 1e-4),
            "junction" => place = Some(data_number(FILE, line, f[7], "place_frac")?),
            _ => {}
        }
    }
    let missing = |what: &str| data_error(FILE, 0, format!("no {what} for the man"));
    if sections.len() <= TAPER_SECTIONS as usize {
        return Err(missing("sections"));
    }
    if sections.iter().any(|&a| !(a > 0.0 && a < 1e-2)) {
        return Err(data_error(FILE, 0, "a section's area is not within (0, 100) cm²"));
    }
    Ok(NasalTable {
        section_m: length.ok_or_else(|| missing("sections"))? / 100.0,
        logs: sections.iter().map(|a| a.ln()).collect(),
        areas_m2: sections,
        nostril_m2: nostril.ok_or_else(|| missing("nostril"))?,
        place: place.ok_or_else(|| missing("junction"))?,
    })
}

/// Whether the nose sounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum State {
    /// Closed and silent: skipped.
    Off,
    /// The port open: joined to the tube.
    Open,
    /// The port closed, the waves in the nose dying away on their own.
    RingingOut,
}

/// One of the nose's interleaved lattices (see the [module](self) docs): the wave
/// arriving at the nostril end of each section and at the velum end (f32, as the tube's),
/// and the nostrils' radiation.
#[derive(Clone, Debug)]
struct Lattice {
    fwd: [f32; WAVES],
    bwd: [f32; WAVES],
    nostrils: LipReflection,
}

/// The nose's geometry, waves and junction; see the [module](self) docs.
#[derive(Clone, Debug)]
pub(super) struct Nose {
    table: &'static NasalTable,
    params: TubeParams,
    /// The nose's own rate, Hz: the tube's over the lattices' count.
    rate_hz: f64,
    /// The lattices, one stepped per step of the tube, and the one whose turn it is.
    lattices: Vec<Lattice>,
    turn: usize,
    /// The scale `s` it is laid at, its sections, and the junctions its steps scatter (in
    /// whole groups, from junction 1).
    scale: f64,
    n: usize,
    junctions: usize,
    /// Each section's area is `port_share·A_port + fixed_m2`, m²: the table's mean over
    /// its span, where the first table sections are the taper's (see [`Nose::lay`]).
    port_share: Vec<f64>,
    fixed_m2: Vec<f64>,
    /// The sections the port's area reaches into (those with a port share).
    tapered: usize,
    area_m2: Vec<f64>,
    /// Junction `j` between sections `j − 1` and `j` (index 0 unused), loss included, in
    /// f32 as the tube's (the waves scatter in the same lanes); zero from section `n` on.
    k: [f32; WAVES],
    t: [f32; WAVES],
    /// The loss gain per step of a lattice the nose's junctions were computed with: the
    /// tube's over as many steps times [`nasal_gain`](Self::nasal_gain).
    loss_gain: f64,
    /// The tube's per-step loss gain, which the three-port junction at the velum takes.
    tube_gain: f64,
    /// The nose's own extra loss per step of a lattice, [`NASAL_LOSS_BANDWIDTH_HZ`] at its
    /// rate.
    nasal_gain: f64,
    nostril_coefficients: (f64, f64, f64),
    inv_sqrt_z_last: f64,
    /// The port's area, m², where it ramps to and its step per host sample.
    port_m2: f64,
    port_target_m2: f64,
    port_step_m2: f64,
    ramp_left: usize,
    /// `vᵢ = √(Aᵢ/ΣA)` of the glottis's side, the lips' side and the nose at the junction,
    /// and the areas they were worked out from, m² (NaN before the first).
    v: (f64, f64, f64),
    v_areas_m2: (f64, f64, f64),
    state: State,
}

impl Nose {
    /// A closed nose for a tube of `params` whose internal rate is `internal_rate_hz`, its
    /// buffers large enough for the longest tract.
    pub fn new(params: TubeParams, internal_rate_hz: f64) -> Result<Self, DataError> {
        let table = nasal_table()?;
        let count = lattice_count(internal_rate_hz);
        let rate_hz = internal_rate_hz / count as f64;
        let longest = super::TRACT_LENGTH_RANGE_CM.1 / TABLE_TRACT_LENGTH_CM;
        let most = sections_for(table, longest, rate_hz, params.speed_of_sound_m_per_s);
        let len = most.min(WAVES);
        let zeros = || vec![0.0; len];
        let lattice =
            || Lattice { fwd: [0.0; WAVES], bwd: [0.0; WAVES], nostrils: LipReflection::default() };
        let mut nose = Self {
            table,
            params,
            rate_hz,
            lattices: (0..count).map(|_| lattice()).collect(),
            turn: 0,
            scale: 0.0,
            n: 2,
            junctions: GROUP,
            port_share: zeros(),
            fixed_m2: zeros(),
            tapered: 0,
            area_m2: zeros(),
            k: [0.0; WAVES],
            t: [0.0; WAVES],
            loss_gain: 1.0,
            tube_gain: 1.0,
            nasal_gain: (-core::f64::consts::PI * NASAL_LOSS_BANDWIDTH_HZ / rate_hz).exp(),
            nostril_coefficients: (-1.0, 0.0, 0.0),
            inv_sqrt_z_last: 0.0,
            port_m2: 0.0,
            port_target_m2: 0.0,
            port_step_m2: 0.0,
            ramp_left: 0,
            v: (0.0, 0.0, 0.0),
            v_areas_m2: (f64::NAN, f64::NAN, f64::NAN),
            state: State::Off,
        };
        nose.lay(params.tract_length_cm / TABLE_TRACT_LENGTH_CM, nose.nasal_gain);
        Ok(nose)
    }

    /// The place of the junction the table gives (a check of [`VELUM_PLACE_FRAC`]).
    #[cfg(test)]
    fn table_place() -> f64 {
        nasal_table().unwrap().place
    }

    /// Lays the nose for a tract `scale` times the man's, with the loss gain `g`. A
    /// section's area is the table's mean over its span: of the logarithms where it
    /// lies beyond the taper, and of the areas, linear in the port's, where it overlaps
    /// the taper's table sections `i < 4`, whose areas are `A_port + i²·(A_4 − A_port)/16`.
    /// So the port's own area spans the first table section (0.6 cm × s) whatever the
    /// rate, as in VocalTractLab.
    fn lay(&mut self, scale: f64, g: f64) {
        let table = self.table;
        let c = self.params.speed_of_sound_m_per_s;
        // The junctions scatter in whole groups of lanes, those beyond the last section with
        // k = t = 0, and the waves hold one more than them.
        let most = (WAVES - 1) / GROUP * GROUP;
        let n = sections_for(table, scale, self.rate_hz, c).clamp(2, most.min(self.fixed_m2.len()));
        let s2 = scale * scale;
        let points = table.areas_m2.len() as f64;
        let taper_end_m2 = table.areas_m2[TAPER_SECTIONS as usize];
        let mut tapered = 0;
        for i in 0..n {
            let (from, to) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
            let (a, b) = (from * points, to * points);
            if a >= TAPER_SECTIONS {
                self.port_share[i] = 0.0;
                self.fixed_m2[i] = mean_section_area(&table.logs, from, to).exp() * s2;
                continue;
            }
            tapered = i + 1;
            let (mut share, mut fixed) = (0.0, 0.0);
            for j in 0..points as usize {
                let overlap = (b.min((j + 1) as f64) - a.max(j as f64)).max(0.0);
                if j < TAPER_SECTIONS as usize {
                    let way = (j * j) as f64 / (TAPER_SECTIONS * TAPER_SECTIONS);
                    share += overlap * (1.0 - way);
                    fixed += overlap * way * taper_end_m2;
                } else {
                    fixed += overlap * table.areas_m2[j];
                }
            }
            self.port_share[i] = share / (b - a);
            self.fixed_m2[i] = fixed / (b - a) * s2;
        }
        self.tapered = tapered;
        self.scale = scale;
        self.n = n;
        self.junctions = (n - 1).div_ceil(GROUP) * GROUP;
        self.k[n..].fill(0.0);
        self.t[n..].fill(0.0);
        self.loss_gain = g;
        let last = self.fixed_m2[n - 1];
        let rho_c = self.params.radiation.air_density_kg_per_m3 * c;
        self.inv_sqrt_z_last = (last / rho_c).sqrt();
        self.nostril_coefficients =
            lip_reflection(self.params.lips, last, table.nostril_m2 * s2, self.rate_hz, c);
        self.set_areas();
    }

    /// The sections' areas for the present port, and their junctions.
    fn set_areas(&mut self) {
        self.set_port_areas(self.n);
        self.set_junctions(1..self.n);
    }

    /// The first `sections` sections' areas for the present port.
    fn set_port_areas(&mut self, sections: usize) {
        let port = self.port_m2;
        for i in 0..sections {
            self.area_m2[i] = (port * self.port_share[i] + self.fixed_m2[i]).max(CLOSURE_FLOOR_M2);
        }
    }

    fn set_junctions(&mut self, junctions: core::ops::Range<usize>) {
        for j in junctions {
            let (k, t) = self.junction(j);
            (self.k[j], self.t[j]) = (k as f32, t as f32);
        }
    }

    /// Junction `j`'s reflection and transmission, loss included, in f64.
    fn junction(&self, j: usize) -> (f64, f64) {
        let (a, b) = (self.area_m2[j - 1], self.area_m2[j]);
        let g = self.loss_gain / (a + b);
        (g * (a - b), g * 2.0 * (a * b).sqrt())
    }

    /// Whether the nose takes part in the steps (open, or ringing out).
    #[inline(always)]
    pub const fn sounding(&self) -> bool {
        !matches!(self.state, State::Off)
    }

    /// Whether the port is open, so that the junction at the velum is the three-port.
    #[inline(always)]
    pub const fn open(&self) -> bool {
        matches!(self.state, State::Open)
    }

    /// The port of the control period beginning, m², for a tract `tract_length_cm` long:
    /// the port ramps to it over `steps` host samples. A nose that opens from silence is
    /// laid anew if the tract's length changed since.
    pub fn set_port(&mut self, port_m2: f64, tract_length_cm: f64, steps: usize) {
        let port = if port_m2.is_finite() { port_m2.max(0.0) } else { 0.0 };
        if port == self.port_target_m2 {
            return;
        }
        if self.state == State::Off {
            let scale = tract_length_cm / TABLE_TRACT_LENGTH_CM;
            if scale != self.scale {
                self.lay(scale, self.loss_gain);
            }
        }
        if port > 0.0 {
            self.state = State::Open;
        }
        self.port_target_m2 = port;
        self.port_step_m2 = (port - self.port_m2) / steps.max(1) as f64;
        self.ramp_left = steps.max(1);
    }

    /// The port asked for, m².
    pub const fn port_target_m2(&self) -> f64 {
        self.port_target_m2
    }

    /// The start of a host sample: the port's ramp moves a step, and the junction at the
    /// velum takes the areas `sides_m2` of the tube's sections beside it; a closed nose
    /// checks whether it has fallen silent. `g` is the tube's per-step loss gain.
    #[inline]
    pub fn host_sample(&mut self, sides_m2: (f64, f64), g: f64) {
        if g != self.tube_gain {
            self.tube_gain = g;
            self.loss_gain = g.powi(self.lattices.len() as i32) * self.nasal_gain;
            self.set_junctions(1..self.n);
        }
        if self.ramp_left > 0 {
            self.ramp_left -= 1;
            self.port_m2 = if self.ramp_left == 0 {
                self.port_target_m2
            } else {
                self.port_m2 + self.port_step_m2
            };
            let tapered = self.tapered.min(self.n);
            self.set_port_areas(tapered);
            self.set_junctions(1..(tapered + 1).min(self.n));
            if self.ramp_left == 0 && self.port_m2 == 0.0 {
                self.state = State::RingingOut;
            }
        }
        match self.state {
            State::Open => {
                let (left, right) = sides_m2;
                let port = self.port_m2.max(CLOSURE_FLOOR_M2);
                // Worked out anew only when an area moved (a held nasal's stand still).
                if (left, right, port) != self.v_areas_m2 {
                    self.v_areas_m2 = (left, right, port);
                    let inv = 1.0 / (left + right + port);
                    self.v = ((left * inv).sqrt(), (right * inv).sqrt(), (port * inv).sqrt());
                }
            }
            State::RingingOut => {
                let n = self.n;
                let energy: f64 = (self.lattices.iter())
                    .flat_map(|l| l.fwd[..n].iter().chain(&l.bwd[..n]))
                    .map(|&w| f64::from(w * w))
                    .sum();
                if energy < SILENT_ENERGY {
                    self.silence();
                }
            }
            State::Off => {}
        }
    }

    /// One step of the three-port junction and the nose, from the tube's waves arriving
    /// at the velum's junction from the glottis's side (`from_glottis`) and from the
    /// lips' side (`from_lips`): the waves leaving it into the lips' side and into the
    /// glottis's side, and the flow out of the nostrils, m³/s.
    #[inline(always)]
    pub fn step_joined<L: Lanes>(
        &mut self,
        lanes: L,
        from_glottis: f64,
        from_lips: f64,
    ) -> (f64, f64, f64) {
        let (vl, vr, vn) = self.v;
        let g = self.tube_gain;
        let from_nose = self.arriving_at_port();
        let p = 2.0 * (vl * from_glottis + vr * from_lips + vn * from_nose);
        let to_lips = g * (vr * p - from_lips);
        let to_glottis = g * (vl * p - from_glottis);
        let into_nose = g * (vn * p - from_nose);
        let u = self.step_branch(lanes, into_nose);
        (to_lips, to_glottis, u)
    }

    /// One step of a closed nose ringing out: its first section's wave reflects at the
    /// closed port. Returns the flow out of the nostrils, m³/s.
    #[inline(always)]
    pub fn step_alone<L: Lanes>(&mut self, lanes: L) -> f64 {
        let back = self.loss_gain * self.arriving_at_port();
        self.step_branch(lanes, back)
    }

    /// The wave arriving at the port in the lattice whose turn it is.
    #[inline(always)]
    fn arriving_at_port(&self) -> f64 {
        self.lattices.get(self.turn).map_or(0.0, |l| f64::from(l.bwd[0]))
    }

    /// The junctions and the nostrils of the lattice whose turn it is, `entering` its
    /// first section at the velum; the nostrils' flow, m³/s. The next lattice's turn
    /// follows.
    #[inline(always)]
    fn step_branch<L: Lanes>(&mut self, lanes: L, entering: f64) -> f64 {
        // Below the arrays' length, as `lay` leaves them: clamped, so that no index needs
        // a check.
        let last = (self.n - 1).min(WAVES - 1);
        let m = self.junctions.min(WAVES - 2);
        let turn = self.turn;
        self.turn = if turn + 1 == self.lattices.len() { 0 } else { turn + 1 };
        let Some(lattice) = self.lattices.get_mut(turn) else { return 0.0 };
        // The junctions in whole groups, as the tube's: those from n on have k = t = 0 and
        // write zeros beyond the sections, and into bwd[n − 1], which the nostrils
        // overwrite.
        let arriving = f64::from(lattice.fwd[last]);
        lanes.scatter_in_place(
            &self.k[1..=m],
            &self.t[1..=m],
            &mut lattice.fwd[..=m],
            &mut lattice.bwd[..=m],
        );
        lattice.fwd[0] = entering as f32;
        let reflected = lattice.nostrils.tick(arriving, self.nostril_coefficients);
        lattice.bwd[last] = (self.loss_gain * reflected) as f32;
        (arriving - reflected) * self.inv_sqrt_z_last
    }

    /// Silence inside, the port closed, skipped.
    pub fn silence(&mut self) {
        for lattice in &mut self.lattices {
            lattice.fwd.fill(0.0);
            lattice.bwd.fill(0.0);
            lattice.nostrils.reset();
        }
        self.turn = 0;
        self.state = State::Off;
        if self.port_target_m2 > 0.0 {
            self.state = State::Open;
        }
    }

    /// Silence, the port where it is asked to be.
    pub fn reset(&mut self) {
        self.port_m2 = self.port_target_m2;
        self.ramp_left = 0;
        self.set_areas();
        self.silence();
    }

    /// What the frequency-domain model reads: the lattices' count, their junctions, the
    /// nostrils' reflection and 1/√Z, their per-step loss gain and the three-port's `v`;
    /// `None` if the port is closed.
    pub fn view(&self) -> Option<NoseView> {
        self.open().then(|| NoseView {
            lattices: self.lattices.len(),
            k: (0..self.n).map(|j| if j == 0 { 0.0 } else { self.junction(j).0 }).collect(),
            t: (0..self.n).map(|j| if j == 0 { 0.0 } else { self.junction(j).1 }).collect(),
            loss_gain: self.loss_gain,
            nostrils: self.nostril_coefficients,
            inv_sqrt_z_last: self.inv_sqrt_z_last,
            v: self.v,
        })
    }

    /// Its sections, for tests.
    #[cfg(test)]
    pub fn sections(&self) -> usize {
        self.n
    }
}

/// The nose's coefficients, for `offline::tube_response`.
#[derive(Clone, Debug)]
pub(crate) struct NoseView {
    /// The interleaved lattices: each section's delay, in steps of the tube.
    pub lattices: usize,
    pub k: Vec<f64>,
    pub t: Vec<f64>,
    pub loss_gain: f64,
    pub nostrils: (f64, f64, f64),
    pub inv_sqrt_z_last: f64,
    /// `vᵢ = √(Aᵢ/ΣA)` of the glottis's side, the lips' side and the nose.
    pub v: (f64, f64, f64),
}

/// The nose's interleaved lattices at the tube's internal rate `internal_rate_hz`: the
/// most that keep each at [`MIN_NOSE_RATE_HZ`] or more, at least one.
fn lattice_count(internal_rate_hz: f64) -> usize {
    (internal_rate_hz / MIN_NOSE_RATE_HZ).floor().max(1.0) as usize
}

/// Sections of a nose `scale` times the table's at `rate_hz` with sound speed `c`.
fn sections_for(table: &NasalTable, scale: f64, rate_hz: f64, c: f64) -> usize {
    let length_m = table.section_m * table.areas_m2.len() as f64 * scale;
    (length_m * rate_hz / c).round().max(2.0) as usize
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dsp::simd::BaselineLanes;

    #[test]
    fn the_table_parses_and_places_the_junction_where_the_tube_joins_it() {
        let t = nasal_table().unwrap();
        assert_eq!(t.areas_m2.len(), 19);
        assert!((t.section_m - 0.006).abs() < 1e-12);
        assert!((t.nostril_m2 - 0.76e-4).abs() < 1e-12);
        assert_eq!(Nose::table_place(), VELUM_PLACE_FRAC);
    }

    /// The man's nose in a tube at 96 kHz: two lattices at 48 kHz, 11.4 cm in 16 sections
    /// of 0.73 cm; the port's area reaches the four that overlap the taper's table
    /// sections, most of the first (whose 0.73 cm hold the port's 0.6) and less and less
    /// of the next; closed, the first section is nearly shut.
    #[test]
    fn the_nose_is_laid_at_its_length_and_tapers_from_the_port() {
        let mut nose = Nose::new(TubeParams::default(), 96_000.0).unwrap();
        assert_eq!((nose.lattices.len(), nose.sections(), nose.tapered), (2, 16, 4));
        let share = &nose.port_share;
        assert!(share[0] > 0.95 && share[1] < share[0] && share[3] < share[2], "{share:?}");
        assert!(share[4..].iter().all(|&s| s == 0.0));
        let open = nose.fixed_m2[4];
        assert!(nose.area_m2[0] < 0.02 * open, "{} of {open}", nose.area_m2[0]);
        nose.set_port(0.4e-4, 17.0, 4);
        for _ in 0..4 {
            nose.host_sample((3e-4, 3e-4), 1.0);
        }
        assert!(nose.open());
        let first = 0.4e-4 * nose.port_share[0] + nose.fixed_m2[0];
        assert!((nose.area_m2[0] - first).abs() < 1e-12 && (first - 0.4e-4).abs() < 0.1e-4);
        assert!(nose.area_m2[1] > nose.area_m2[0]);
        let (vl, vr, vn) = nose.v;
        assert!((vl * vl + vr * vr + vn * vn - 1.0).abs() < 1e-12);
    }

    /// The longest tract's nose at the highest lattice rate is laid whole: its sections'
    /// junctions, in whole groups, and one wave more fit the lattices' arrays.
    #[test]
    fn the_longest_nose_fits() {
        let rate_hz = 2.0 * MIN_NOSE_RATE_HZ - 1.0;
        let table = nasal_table().unwrap();
        let longest = super::super::TRACT_LENGTH_RANGE_CM.1 / TABLE_TRACT_LENGTH_CM;
        let c = TubeParams::default().speed_of_sound_m_per_s;
        let n = sections_for(table, longest, rate_hz, c);
        assert!((n - 1).div_ceil(GROUP) * GROUP < WAVES, "{n} sections");
        let params = TubeParams {
            tract_length_cm: super::super::TRACT_LENGTH_RANGE_CM.1,
            ..TubeParams::default()
        };
        let nose = Nose::new(params, rate_hz).unwrap();
        assert_eq!((nose.lattices.len(), nose.sections()), (1, n));
    }

    /// The three-port junction conserves the waves' energy: what leaves it is what
    /// arrived (with no loss).
    #[test]
    fn the_junction_conserves_energy() {
        let mut nose = Nose::new(TubeParams::default(), 96_000.0).unwrap();
        nose.set_port(0.5e-4, 17.0, 1);
        nose.host_sample((2e-4, 4e-4), 1.0);
        nose.lattices[0].bwd[0] = 0.25;
        let (a, b) = (0.75, -0.25);
        let before = a * a + b * b + 0.25 * 0.25;
        let n = nose.n;
        nose.lattices[0].fwd[n - 1] = 0.0;
        let (to_lips, to_glottis, _) = nose.step_joined(BaselineLanes, a, b);
        let into = f64::from(nose.lattices[0].fwd[0]);
        let after = to_lips * to_lips + to_glottis * to_glottis + into * into;
        assert!((after - before).abs() < 1e-6, "{before} {after}");
    }

    /// Closed again, the nose rings out and falls silent, skipped.
    #[test]
    fn a_closed_nose_falls_silent() {
        let mut nose = Nose::new(TubeParams::default(), 96_000.0).unwrap();
        nose.set_port(0.5e-4, 17.0, 1);
        nose.host_sample((2e-4, 4e-4), 0.999);
        for i in 0..100 {
            nose.step_joined(BaselineLanes, if i == 0 { 1.0 } else { 0.0 }, 0.0);
        }
        nose.set_port(0.0, 17.0, 1);
        nose.host_sample((2e-4, 4e-4), 0.999);
        assert!(nose.sounding() && !nose.open());
        let mut steps = 0;
        while nose.sounding() {
            nose.step_alone(BaselineLanes);
            nose.host_sample((2e-4, 4e-4), 0.999);
            steps += 1;
            assert!(steps < 1_000_000);
        }
        println!("silent after {steps} steps");
    }
}
