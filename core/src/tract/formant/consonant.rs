//! The formant filter's consonants, in the manner of Klatt (1980): what an
//! [`Articulation`] does to the cascade, and the parallel branch that shapes the
//! frication source.
//!
//! - **Loci.** While a consonant is reached by a degree d, the cascade's F1–F3 and B1–B3
//!   move from the vowel's towards the consonant's (Klatt's Table III values), linearly in
//!   Hz as his synthesis by rule moves them, but F1 as the cavity behind the opening
//!   resonates: its compliance C = V/(ρc²) against two paths in parallel, the walls'
//!   inertance and the opening's `ρl/A` in series with the vowel's own beyond it, so that
//!   F1² is the walls' resonance squared (the locus) plus a Helmholtz term that grows as
//!   `A/(A + A_sat)` and saturates once the opening's inertance falls below the vowel's
//!   (Stevens 1998, "Acoustic Phonetics", ch. 3 and 7); the area moves linearly in d
//!   (see `voice::articulation`). F1 rises fast as a closure opens and falls late as it
//!   closes, as the tube's first resonance does (within 25% from a fiftieth of the
//!   vowel's area on, `f1_follows_the_tubes_first_resonance_as_a_closure_opens`).
//! - **Closure.** Through a constriction of area A the flow divides between the opening's
//!   acoustic mass `ρl/A` (l its length) and the yielding walls behind it, whose mass
//!   with the air's compliance `V/(ρc²)` resonates at the closed tract's frequency f_w
//!   (the walls' acoustic mass `ρc²/((2πf_w)²V)`). So the share that leaves the mouth is
//!   `A/(A + A_w)`, `A_w = l·V·(2πf_w/c)²` (0.023 cm² for a man's /s/), and the rest
//!   moves the walls, which radiate it low-passed by their resonance: the voice bar of a
//!   voiced closure (Klatt's AVS, a low-passed voicing), from the same flow. The velum's
//!   port opens a second outlet beside the mouth.
//! - **Nose.** The velum's opening mixes in Klatt's nasal pole–zero pair (FNP, FNZ: a
//!   pole near 270 Hz and a zero near 450 Hz, which in a nasal murmur cancels F1 at
//!   480 Hz), in full at a nasal's port; with the mouth closed, the closed oral cavity
//!   is a side branch whose antiresonance, at the quarter-wave frequency `c/4l` of the
//!   branch from the velum to the closure, orders the nasals by place, /m/ lowest and
//!   /ŋ/ highest (Fujimura 1962).
//! - **Frication.** The turbulence source's pressure p drives the flow through the
//!   constriction's acoustic mass, `U = p·A/(jωρl)`, which radiates `ρ/(4πr)·jωU = p·A/(4πrl)`:
//!   flat in frequency. The front cavity shapes it: the parallel resonators F2–F6 and the
//!   bypass with each phoneme's amplitudes (see [`super::klatt`]), summed with alternating
//!   signs as Klatt sums them, so that neighbouring resonances add between their peaks.
//!
//! Every gain ramps linearly over a control period, so no change of articulation clicks.

use super::klatt::{KLATT_HIGHER_HZ, KlattTable, NASAL_BANDWIDTH_HZ, NASAL_JUNCTION_FRAC};
use super::resonator::{Antiresonator, PoleZeroPair, Resonator};
use crate::period::CONTROL_PERIOD;
use crate::phoneme::Phoneme;
use crate::tract::{Articulation, Constriction, DEFAULT_SPEED_OF_SOUND_M_PER_S};
use crate::voice_type::{TRACT_LENGTHS_CM, VoiceType};

/// The shortest constriction the model takes, m: an articulation with a shorter one (or
/// none) is held to it, so that the closure's and the frication's formulas stay finite.
const MIN_CONSTRICTION_LENGTH_M: f64 = 1e-3;

/// The ramped gains, by index.
const MOUTH: usize = 0;
const NASAL: usize = 1;
const SIDE_BRANCH: usize = 2;
/// The parallel F2–F6 and the bypass, `PARALLEL..PARALLEL + 6`.
const PARALLEL: usize = 3;
const GAINS: usize = PARALLEL + 6;

/// Gains at rest: the mouth passes the whole flow, nothing else sounds.
const NEUTRAL: [f64; GAINS] = {
    let mut g = [0.0; GAINS];
    g[MOUTH] = 1.0;
    g
};

/// The signs of the parallel F2–F6 and the bypass in the sum (Klatt 1980: `−F2 + F3 − F4
/// + F5 − F6 − AB`).
const SIGNS: [f64; 6] = [-1.0, 1.0, -1.0, 1.0, -1.0, -1.0];

/// Where a consonant's opening stands, for F1 (see [`first_formant_hz`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Opening {
    /// Its area over the vowel's there, and the least it narrows to over the vowel's.
    x: f64,
    r: f64,
    /// `l·V/(c²·A_v)`, s²: the opening's length times the cavity behind it, over c² and
    /// the vowel's area there (infinite where not known).
    inertance_s2: f64,
}

impl Opening {
    /// An opening reached to the degree `d` (0 to 1) whose geometry is not known: F1² moves
    /// linearly in `d`.
    pub(super) const fn by_degree(d: f64) -> Self {
        Self { x: 1.0 - d, r: 0.0, inertance_s2: f64::INFINITY }
    }
}

/// F1 between the vowel's `vowel_hz` and the consonant's locus `locus_hz` with the
/// `opening`, Hz (see the module docs): F1² − f_l² follows `A/(A + A_sat)` from the
/// least opening to the vowel's, where `A_sat = ρl/M_v` is the area at which the
/// opening's inertance equals the vowel's own, `M_v = 1/(C·(ω_v² − ω_l²)) − ρl/A_v`
/// (C = V/(ρc²) the cavity's compliance, A_v the vowel's area at the opening). Where
/// that has no root (the vowel's F1 at or below the locus, or an opening too long and
/// narrow for it), F1² moves linearly in the area.
#[inline]
pub(super) fn first_formant_hz(vowel_hz: f64, locus_hz: f64, opening: Opening) -> f64 {
    let (v2, l2) = (vowel_hz * vowel_hz, locus_hz * locus_hz);
    let Opening { x, r, inertance_s2 } = opening;
    let q = inertance_s2 * (core::f64::consts::TAU * core::f64::consts::TAU) * (v2 - l2);
    let share = if x >= 1.0 {
        1.0
    } else if q > 0.0 && q < 1.0 {
        // A_sat over the vowel's area.
        let sigma = q / (1.0 - q);
        let h = |x: f64| x / (x + sigma);
        (h(x) - h(r)) / (h(1.0) - h(r))
    } else {
        (x - r) / (1.0 - r)
    };
    (l2 + share * (v2 - l2)).max(0.0).sqrt()
}

/// The consonant side of a formant filter: its targets, ramps and filters.
#[derive(Clone, Debug)]
pub(super) struct Consonant {
    table: &'static KlattTable,
    /// The voice's frequencies over a man's (17 cm over its tract length), and its tract
    /// length, m.
    scale: f64,
    length_m: f64,
    /// The far-field gain of a frication source through a constriction, `1/(4πr)`, 1/m.
    radiation_per_m: f64,
    /// The loci (scaled), the degree they are reached to and the opening, if any.
    loci: Option<([f64; 6], f64, Opening)>,
    /// The gains sounding, their steps per host sample, their targets, and the host
    /// samples left in the ramp.
    gains: [f64; GAINS],
    steps: [f64; GAINS],
    targets: [f64; GAINS],
    left: usize,
    /// The phoneme whose spectrum the parallel resonators are set to, and the cascade's
    /// F4 and F5 they share, Hz.
    parallel_phoneme: Option<Phoneme>,
    higher_hz: [f64; 2],
    /// The side branch's antiresonance, Hz (0: none).
    side_branch_hz: f64,
    /// The rate the filters run at, Hz.
    rate_hz: f64,
    walls: Resonator,
    nasal: PoleZeroPair,
    side_branch: Antiresonator,
    parallel: [Resonator; 5],
    /// Whether anything differs from a vowel: the filters run only then.
    active: bool,
}

impl Consonant {
    pub(super) fn new(table: &'static KlattTable, rate_hz: f64, listener_m: f64) -> Self {
        let mut c = Self {
            table,
            scale: 1.0,
            length_m: TRACT_LENGTHS_CM[0] / 100.0,
            radiation_per_m: 1.0 / (4.0 * core::f64::consts::PI * listener_m),
            loci: None,
            gains: NEUTRAL,
            steps: [0.0; GAINS],
            targets: NEUTRAL,
            left: 0,
            parallel_phoneme: None,
            higher_hz: [KLATT_HIGHER_HZ[0].0, KLATT_HIGHER_HZ[1].0],
            side_branch_hz: 0.0,
            rate_hz,
            walls: Resonator::default(),
            nasal: PoleZeroPair::default(),
            side_branch: Antiresonator::default(),
            parallel: [Resonator::default(); 5],
            active: false,
        };
        c.set_rate(rate_hz);
        c
    }

    /// Whether the consonant path runs: an articulation sounds, or its ramp runs out.
    #[inline]
    pub(super) fn active(&self) -> bool {
        self.active
    }

    /// The loci scaled to the voice, the degree they are reached to and the opening, if
    /// any.
    pub(super) fn loci(&self) -> Option<&([f64; 6], f64, Opening)> {
        self.loci.as_ref()
    }

    /// Sets the voice: its frequencies and lengths (takes effect at the next
    /// articulation).
    pub(super) fn set_voice(&mut self, voice: VoiceType) {
        self.length_m = voice.tract_length_cm() / 100.0;
        self.scale = TRACT_LENGTHS_CM[0] / voice.tract_length_cm();
        self.set_rate(self.rate_hz);
    }

    /// Sets the filters for the internal rate `rate_hz`.
    pub(super) fn set_rate(&mut self, rate_hz: f64) {
        self.rate_hz = rate_hz;
        let (f, b) = self.table.closure_resonance_hz;
        self.walls.set(f * self.scale, b, rate_hz);
        let (fp, fz) = self.table.nasal_pair_hz;
        let b = NASAL_BANDWIDTH_HZ;
        self.nasal.set((fp * self.scale, b), (fz * self.scale, b), rate_hz);
        if self.side_branch_hz > 0.0 {
            self.side_branch.set(self.side_branch_hz, b, rate_hz);
        }
        if let Some(p) = self.parallel_phoneme {
            self.set_parallel(p);
        }
    }

    /// The parallel resonators for phoneme `p`: its F2 and F3, the cascade's F4 and F5,
    /// its F6, each with Klatt's bandwidth.
    fn set_parallel(&mut self, p: Phoneme) {
        let k = &self.table.phonemes[p.index()];
        let Some(l) = k.loci_hz else { return };
        let s = self.scale;
        let resonances = [
            (l[1] * s, l[4]),
            (l[2] * s, l[5]),
            (self.higher_hz[0], KLATT_HIGHER_HZ[0].1),
            (self.higher_hz[1], KLATT_HIGHER_HZ[1].1),
            (k.f6_hz * s, KLATT_HIGHER_HZ[2].1),
        ];
        for (r, (f, b)) in self.parallel.iter_mut().zip(resonances) {
            r.set(f, b, self.rate_hz);
        }
        self.parallel_phoneme = Some(p);
    }

    /// Takes the articulation of the period beginning; `higher_hz` is the cascade's F4 and
    /// F5. Returns whether the loci changed (the cascade is then to be set again).
    pub(super) fn set(&mut self, a: &Articulation, higher_hz: [f64; 2]) -> bool {
        let phoneme = a.phoneme.filter(|(_, d)| d.is_finite());
        let velum_m2 = if a.velum_m2.is_finite() { a.velum_m2.max(0.0) } else { 0.0 };
        let constriction = a.constriction.filter(|c| {
            [c.place, c.extent, c.area_m2].iter().all(|x| x.is_finite()) && c.area_m2 >= 0.0
        });
        let loci = phoneme.and_then(|(p, d)| {
            let l = self.table.phonemes[p.index()].loci_hz?;
            let s = self.scale;
            let scaled = [l[0] * s, l[1] * s, l[2] * s, l[3], l[4], l[5]];
            let d = d.min(1.0);
            (d > 0.0).then(|| (scaled, d, self.opening(constriction.as_ref(), d)))
        });
        let loci_changed = loci != self.loci;
        self.loci = loci;
        let mut targets = NEUTRAL;
        if let Some(c) = constriction {
            let length_m = (c.extent * self.length_m).max(MIN_CONSTRICTION_LENGTH_M);
            let walls_m2 = self.walls_area_m2(length_m);
            let outlet_m2 = c.area_m2 + velum_m2;
            targets[MOUTH] = outlet_m2 / (outlet_m2 + walls_m2);
            let closed = walls_m2 / (c.area_m2 + walls_m2);
            targets[SIDE_BRANCH] = closed;
            self.set_side_branch(c);
            if let Some((p, _)) = phoneme
                && self.table.phonemes[p.index()].fricates()
            {
                if self.parallel_phoneme != Some(p) || self.higher_hz != higher_hz {
                    self.higher_hz = higher_hz;
                    self.set_parallel(p);
                }
                let through = c.area_m2 * self.radiation_per_m / length_m;
                let gains = self.table.phonemes[p.index()].parallel;
                for (t, g) in targets[PARALLEL..].iter_mut().zip(gains) {
                    *t = through * g;
                }
            }
        }
        let port_m2 = self.table.nasal_port_m2 / (self.scale * self.scale);
        targets[NASAL] = (velum_m2 / port_m2).min(1.0);
        targets[SIDE_BRANCH] *= targets[NASAL];
        if self.side_branch_hz == 0.0 {
            targets[SIDE_BRANCH] = 0.0;
        }
        self.ramp_to(targets);
        loci_changed
    }

    /// The opening of constriction `c` reached to the degree `d` (see [`first_formant_hz`]):
    /// its area over the vowel's and the least it narrows to over the vowel's (its area
    /// moves linearly in `d` between the two), and `l·V/(c²·A_v)` with the cavity from the
    /// glottis to its place taken as the tract's mean volume times the place (the filter
    /// has no area function of its own).
    fn opening(&self, c: Option<&Constriction>, d: f64) -> Opening {
        let Some(c) = c.filter(|c| c.substrate_m2.is_finite() && c.substrate_m2 > 0.0) else {
            return Opening::by_degree(d);
        };
        let x = (c.area_m2 / c.substrate_m2).min(1.0);
        let r = (1.0 - (1.0 - x) / d).clamp(0.0, x);
        let length_m = (c.extent * self.length_m).max(MIN_CONSTRICTION_LENGTH_M);
        let cavity_m3 = self.table.tract_volume_m3 / self.scale.powi(3) * c.place.clamp(0.0, 1.0);
        let c2 = DEFAULT_SPEED_OF_SOUND_M_PER_S * DEFAULT_SPEED_OF_SOUND_M_PER_S;
        Opening { x, r, inertance_s2: length_m * cavity_m3 / (c2 * c.substrate_m2) }
    }

    /// `A_w = l·V·(2πf_w/c)²` for a constriction `length_m` long, m² (see the module).
    fn walls_area_m2(&self, length_m: f64) -> f64 {
        let volume_m3 = self.table.tract_volume_m3 / self.scale.powi(3);
        let f_w = self.table.closure_resonance_hz.0 * self.scale;
        let k = 2.0 * core::f64::consts::PI * f_w / DEFAULT_SPEED_OF_SOUND_M_PER_S;
        length_m * volume_m3 * k * k
    }

    /// Places the closed oral cavity's antiresonance for a constriction at `c.place`: the
    /// quarter-wave frequency of the branch from the velum to it (none if it lies behind
    /// the velum).
    fn set_side_branch(&mut self, c: Constriction) {
        let branch_m = (c.place.min(1.0) - NASAL_JUNCTION_FRAC) * self.length_m;
        let hz =
            if branch_m > 0.0 { DEFAULT_SPEED_OF_SOUND_M_PER_S / (4.0 * branch_m) } else { 0.0 };
        if hz != self.side_branch_hz {
            self.side_branch_hz = hz;
            if hz > 0.0 {
                self.side_branch.set(hz, NASAL_BANDWIDTH_HZ, self.rate_hz);
            }
        }
    }

    /// Starts the ramp of every gain to `targets` over a control period.
    fn ramp_to(&mut self, targets: [f64; GAINS]) {
        if targets == self.targets {
            return;
        }
        self.targets = targets;
        let n = CONTROL_PERIOD as f64;
        for ((step, target), gain) in self.steps.iter_mut().zip(targets).zip(self.gains) {
            *step = (target - gain) / n;
        }
        self.left = CONTROL_PERIOD;
        self.active = true;
    }

    /// Advances the ramp by a host sample; once the gains rest at a vowel's, the path
    /// stops and its filters are silenced.
    #[inline]
    pub(super) fn advance(&mut self) {
        if self.left == 0 {
            return;
        }
        self.left -= 1;
        if self.left == 0 {
            self.gains = self.targets;
            if self.gains == NEUTRAL {
                self.active = false;
                self.silence();
            } else {
                self.silence_resting();
            }
        } else {
            self.gains.iter_mut().zip(&self.steps).for_each(|(g, s)| *g += s);
        }
    }

    /// Silences the filters whose gains have come to rest at 0, so that none starts
    /// again from what it held.
    fn silence_resting(&mut self) {
        let g = &self.gains;
        if g[MOUTH] == 1.0 {
            self.walls.reset();
        }
        if g[NASAL] == 0.0 {
            self.nasal.reset();
        }
        if g[SIDE_BRANCH] == 0.0 {
            self.side_branch.reset();
        }
        if g[PARALLEL..].iter().all(|&x| x == 0.0) {
            self.parallel.iter_mut().for_each(Resonator::reset);
        }
    }

    /// Silence inside the consonant's own filters.
    fn silence(&mut self) {
        self.walls.reset();
        self.nasal.reset();
        self.side_branch.reset();
        self.parallel.iter_mut().for_each(Resonator::reset);
    }

    /// Silent inside, the gains at their targets (the articulation kept).
    pub(super) fn reset(&mut self) {
        self.gains = self.targets;
        self.left = 0;
        self.active = self.targets != NEUTRAL;
        self.silence();
    }

    /// The flow into the cascade from the glottal flow `u`: through the nasal pair and the
    /// side branch's antiresonance, as far as the velum is open.
    #[inline]
    pub(super) fn nasalise(&mut self, u: f64) -> f64 {
        let (nasal, side) = (self.gains[NASAL], self.gains[SIDE_BRANCH]);
        let mut x = u;
        if nasal != 0.0 || self.targets[NASAL] != 0.0 {
            x += nasal * (self.nasal.tick(x) - x);
        }
        if side != 0.0 || self.targets[SIDE_BRANCH] != 0.0 {
            x += side * (self.side_branch.tick(x) - x);
        }
        x
    }

    /// The flow radiated, from the cascade's output `y` and the glottal flow `u`: the
    /// mouth's share of `y` and the walls' of `u`.
    #[inline]
    pub(super) fn outlets(&mut self, y: f64, u: f64) -> f64 {
        let mouth = self.gains[MOUTH];
        if mouth == 1.0 && self.targets[MOUTH] == 1.0 {
            return y;
        }
        mouth * y + (1.0 - mouth) * self.walls.tick(u)
    }

    /// The radiated pressure of the frication source `p_pa`, Pa.
    #[inline]
    pub(super) fn fricate(&mut self, p_pa: f64) -> f64 {
        let g = &self.gains[PARALLEL..];
        if self.parallel_phoneme.is_none() || (g.iter().all(|&x| x == 0.0) && self.left == 0) {
            return 0.0;
        }
        let mut y = SIGNS[5] * g[5] * p_pa;
        for (i, r) in self.parallel.iter_mut().enumerate() {
            y += SIGNS[i] * g[i] * r.tick_band(p_pa);
        }
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tract::formant::klatt;

    #[test]
    fn the_walls_take_the_flow_of_a_constriction_narrower_than_0_02_cm2() {
        let mut c = Consonant::new(klatt::table().unwrap(), 48_000.0, 1.0);
        // /s/: 0.1 cm², 3% of a man's 17 cm.
        let walls_cm2 = c.walls_area_m2(0.03 * 0.17) * 1e4;
        assert!((walls_cm2 - 0.023).abs() < 0.001, "{walls_cm2}");
        let s = |area_m2| Articulation {
            constriction: Some(Constriction {
                place: 0.87,
                extent: 0.03,
                area_m2,
                substrate_m2: 0.0,
            }),
            velum_m2: 0.0,
            phoneme: Some((Phoneme::S, 1.0)),
        };
        c.set(&s(0.1e-4), [3500.0, 4500.0]);
        assert!((c.targets[MOUTH] - 0.1 / (0.1 + walls_cm2)).abs() < 1e-9);
        c.set(&s(0.0), [3500.0, 4500.0]);
        assert_eq!(c.targets[MOUTH], 0.0);
        assert!(c.targets[PARALLEL..].iter().all(|&g| g == 0.0), "a closure does not fricate");
        // The woman's: the same share, her areas being the man's times s².
        c.set_voice(VoiceType::WOMAN);
        let s2 = (VoiceType::WOMAN.tract_length_cm() / 17.0).powi(2);
        c.set(&s(0.1e-4 * s2), [3500.0, 4500.0]);
        assert!((c.targets[MOUTH] - 0.1 / (0.1 + walls_cm2)).abs() < 1e-9);
    }

    #[test]
    fn f1_moves_in_its_square_from_the_vowel_to_the_locus() {
        let f1 = |v, l, d| first_formant_hz(v, l, Opening::by_degree(d));
        assert_eq!(f1(850.0, 200.0, 0.0), 850.0);
        assert_eq!(f1(850.0, 200.0, 1.0), 200.0);
        // Half open: F1² halfway, above the halfway frequency (525 Hz).
        let half = f1(850.0, 200.0, 0.5);
        assert!((half * half - 0.5 * (850.0f64.powi(2) + 200.0f64.powi(2))).abs() < 1e-6);
        assert!(half > 600.0, "{half}");
        // And the other way for a locus above the vowel's F1.
        let up = f1(300.0, 700.0, 0.5);
        assert!((500.0..700.0).contains(&up), "{up}");
    }

    /// As a closure opens, the law's F1 follows the tube's first resonance (the same
    /// opening over the same vowel, with the tube's rigid walls: a locus of 0 Hz): within
    /// 25% from a fiftieth of the vowel's area on, and nearer than F1² linear in the area
    /// (the law with an opening whose inertance is not known) at every opening, for a
    /// labial, an alveolar and a velar closure on /ɑ/, /æ/ and /ɛ/.
    #[test]
    fn f1_follows_the_tubes_first_resonance_as_a_closure_opens() {
        use crate::tract::{Tube, TubeParams};
        use crate::vowel::{Vowel, VowelData};
        let data = VowelData::builtin().unwrap();
        let c2 = DEFAULT_SPEED_OF_SOUND_M_PER_S * DEFAULT_SPEED_OF_SOUND_M_PER_S;
        let (mut worst, mut worst_linear) = (0.0f64, 0.0f64);
        for (place, extent) in [(0.985, 0.03), (0.88, 0.03), (0.68, 0.09)] {
            for vowel in [Vowel::Aa, Vowel::Ae, Vowel::Eh] {
                let shape = data.area_function(vowel);
                let substrate_m2 = shape.mean_area_m2(place - extent / 2.0, place + extent / 2.0);
                let behind = (place * shape.areas_m2.len() as f64) as usize;
                let cavity_m3 =
                    shape.areas_m2[..behind].iter().sum::<f64>() * shape.section_length_m;
                let length_m = extent * shape.length_m();
                let tube_f1 = |x: f64| {
                    let mut tube = Tube::new(48_000.0, TubeParams::default(), shape).unwrap();
                    let area_m2 = x * substrate_m2;
                    tube.set_articulation(&Articulation {
                        constriction: Some(Constriction { place, extent, area_m2, substrate_m2 }),
                        velum_m2: 0.0,
                        phoneme: None,
                    });
                    tube.render(&[0.0; 4096], &mut [0.0; 4096]);
                    tube.resonances_hz(4000.0)[0]
                };
                let vowel_hz = tube_f1(1.0);
                let inertance_s2 = length_m * cavity_m3 / (c2 * substrate_m2);
                for x in [0.02, 0.05, 0.1, 0.2, 0.4, 0.7] {
                    let tube = tube_f1(x);
                    let law = first_formant_hz(vowel_hz, 0.0, Opening { x, r: 0.0, inertance_s2 });
                    let linear = first_formant_hz(vowel_hz, 0.0, Opening::by_degree(1.0 - x));
                    let (off, off_linear) = ((law / tube - 1.0).abs(), (linear / tube - 1.0).abs());
                    assert!(
                        off < 0.25 && off < off_linear,
                        "{vowel} {place} {x}: {tube} {law} {linear}"
                    );
                    (worst, worst_linear) = (worst.max(off), worst_linear.max(off_linear));
                }
            }
        }
        println!(
            "F1 against the tube's: within {:.0}% (F1² linear in the area: {:.0}%)",
            worst * 100.0,
            worst_linear * 100.0
        );
    }

    #[test]
    fn a_vowel_articulation_leaves_the_consonant_path_at_rest() {
        let mut c = Consonant::new(klatt::table().unwrap(), 48_000.0, 1.0);
        assert!(!c.set(&Articulation::VOWEL, [3500.0, 4500.0]));
        assert!(!c.active());
        let vowel = Articulation { phoneme: Some((Phoneme::Aa, 1.0)), ..Articulation::VOWEL };
        assert!(!c.set(&vowel, [3500.0, 4500.0]));
        assert!(!c.active());
        let m = Articulation {
            constriction: Some(Constriction {
                place: 0.985,
                extent: 0.03,
                area_m2: 0.0,
                substrate_m2: 0.0,
            }),
            velum_m2: 0.4e-4,
            phoneme: Some((Phoneme::M, 1.0)),
        };
        assert!(c.set(&m, [3500.0, 4500.0]));
        assert!(c.active());
        c.reset();
        assert!(c.active(), "a reset keeps the articulation");
        assert_eq!(c.gains, c.targets);
        c.set(&Articulation::VOWEL, [3500.0, 4500.0]);
        (0..CONTROL_PERIOD).for_each(|_| c.advance());
        assert!(!c.active(), "back at rest after a period");
    }
}
