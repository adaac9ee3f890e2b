//! The glottis parameters, in SI units, with their names, units and physical ranges.
//!
//! Defaults are the paper's Fig. 3 case (Section 4 and Table 1 of the seesaw paper):
//! r = 1, X0 = 0.04 cm, X01 = X02 = 0.0005 cm, Ps = 300 Pa, K = 80 N/m, M = 0.00016 kg,
//! B = 0, L = 0.014 m, ρ = 1.15 kg/m³. The paper leaves kt and S_M out; see
//! [`DEFAULT_KT`] and [`DEFAULT_SM_M2`] for the values chosen and their sources.

use crate::ValueError;

/// Trans-glottal pressure coefficient kt of eq. (9), `Ps − Pr = kt·Pk2`.
///
/// 1.1 is the usual empirical average of Scherer & Titze (1983), "Pressure-flow
/// relationships in a model of the laryngeal airway with a diverging glottis"; Lucero's
/// delayed one-mass model uses the same value. Titze (1988) derives the mean glottal
/// pressure with kt = 1.0; 1.1 is kept so that the flow of eq. (13) includes the
/// measured entrance and exit losses.
pub const DEFAULT_KT: f64 = 1.1;

/// The surface S_M of eq. (6) over which the mean glottal pressure drives the mass, m².
///
/// In the literature it is the fold length times the medial thickness; with the paper's
/// L = 1.4 cm and a male fold thickness of about 0.3 cm (Titze 1988; Story & Titze 1995,
/// "Voice simulation with a body-cover model of the vocal folds") it is 0.42 cm².
pub const DEFAULT_SM_M2: f64 = 4.2e-5;

/// Mucosal-wave travel time τ of eq. (14), s: Table 2 of the paper (printed there with
/// the unit m/s; the quantity is a time).
pub const DEFAULT_TAU_S: f64 = 0.00118;

/// Every parameter of the glottis models, in SI units.
///
/// Field names carry their unit. All fields may be changed between two ticks of a
/// [`Glottis`](super::Glottis); [`GlottisParams::set`] checks a value against its
/// physical range first.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlottisParams {
    /// M, the moving mass of eq. (1), kg. Table 1: 0.00016 kg.
    pub m_kg: f64,
    /// B, the damping of eq. (1), N·s/m. Table 1: 0.
    pub b_n_s_per_m: f64,
    /// K, the stiffness of eq. (1), N/m. Table 1: 80 N/m.
    pub k_n_per_m: f64,
    /// L, the length of the glottis in eq. (5), m. Table 1: 0.014 m.
    pub l_m: f64,
    /// ρ, the air density of eqs. (8) and (13), kg/m³. Table 1: 1.15 kg/m³.
    pub rho_kg_per_m3: f64,
    /// Ps, the subglottal pressure of eqs. (12) and (13), Pa. Section 4: 300 Pa.
    pub ps_pa: f64,
    /// X01, the rest opening at the glottal entry in eq. (5), m. Section 4: 0.0005 cm.
    pub x01_m: f64,
    /// X02, the rest opening at the glottal exit in eq. (5), m. Section 4: 0.0005 cm.
    pub x02_m: f64,
    /// X0, the horizontal position of the fulcrum P0 in eq. (4), m. Section 4: 0.04 cm.
    pub x0_m: f64,
    /// r = s/t, the ratio in which the fulcrum divides the glottis, eq. (3)–(4). Section 4: 1.
    pub r: f64,
    /// kt, the trans-glottal pressure coefficient of eq. (9). See [`DEFAULT_KT`].
    pub kt: f64,
    /// S_M, the driven surface of eq. (6), m². See [`DEFAULT_SM_M2`].
    pub sm_m2: f64,
    /// τ, the surface-wave travel time of eq. (14), s (surface-wave model only).
    pub tau_s: f64,
}

impl Default for GlottisParams {
    /// The paper's Fig. 3 case.
    fn default() -> Self {
        Self::fig3()
    }
}

impl GlottisParams {
    /// The paper's Fig. 3 case (Section 4, Table 1), with kt and S_M from the literature.
    pub const fn fig3() -> Self {
        Self {
            m_kg: 0.00016,
            b_n_s_per_m: 0.0,
            k_n_per_m: 80.0,
            l_m: 0.014,
            rho_kg_per_m3: 1.15,
            ps_pa: 300.0,
            x01_m: 0.0005e-2,
            x02_m: 0.0005e-2,
            x0_m: 0.04e-2,
            r: 1.0,
            kt: DEFAULT_KT,
            sm_m2: DEFAULT_SM_M2,
            tau_s: DEFAULT_TAU_S,
        }
    }

    /// Table 2, left column: the seesaw model that matches the surface-wave model.
    pub const fn table2_seesaw() -> Self {
        let mut p = Self::fig3();
        p.k_n_per_m = 86.8;
        p.b_n_s_per_m = 0.0;
        p.x0_m = 0.006e-2;
        p.r = 1.77;
        p
    }

    /// Table 2, right column: the surface-wave model of eq. (14).
    pub const fn table2_wave() -> Self {
        let mut p = Self::fig3();
        p.k_n_per_m = 80.0;
        p.b_n_s_per_m = 0.0065;
        p.tau_s = DEFAULT_TAU_S;
        p
    }

    /// The value of one parameter.
    pub const fn get(&self, id: ParamId) -> f64 {
        match id {
            ParamId::M => self.m_kg,
            ParamId::B => self.b_n_s_per_m,
            ParamId::K => self.k_n_per_m,
            ParamId::L => self.l_m,
            ParamId::Rho => self.rho_kg_per_m3,
            ParamId::Ps => self.ps_pa,
            ParamId::X01 => self.x01_m,
            ParamId::X02 => self.x02_m,
            ParamId::X0 => self.x0_m,
            ParamId::R => self.r,
            ParamId::Kt => self.kt,
            ParamId::Sm => self.sm_m2,
            ParamId::Tau => self.tau_s,
        }
    }

    /// Every parameter `w` of the way from `a` to `b`: `a + (b − a)·w` each (exactly
    /// `a` where the two are equal). The control layer's per-sample ramp of a gliding
    /// fold, written out field by field so that it costs thirteen multiply-adds.
    #[inline]
    pub(crate) fn lerp(a: &Self, b: &Self, w: f64) -> Self {
        let l = |x: f64, y: f64| x + (y - x) * w;
        Self {
            m_kg: l(a.m_kg, b.m_kg),
            b_n_s_per_m: l(a.b_n_s_per_m, b.b_n_s_per_m),
            k_n_per_m: l(a.k_n_per_m, b.k_n_per_m),
            l_m: l(a.l_m, b.l_m),
            rho_kg_per_m3: l(a.rho_kg_per_m3, b.rho_kg_per_m3),
            ps_pa: l(a.ps_pa, b.ps_pa),
            x01_m: l(a.x01_m, b.x01_m),
            x02_m: l(a.x02_m, b.x02_m),
            x0_m: l(a.x0_m, b.x0_m),
            r: l(a.r, b.r),
            kt: l(a.kt, b.kt),
            sm_m2: l(a.sm_m2, b.sm_m2),
            tau_s: l(a.tau_s, b.tau_s),
        }
    }

    pub(crate) fn slot(&mut self, id: ParamId) -> &mut f64 {
        match id {
            ParamId::M => &mut self.m_kg,
            ParamId::B => &mut self.b_n_s_per_m,
            ParamId::K => &mut self.k_n_per_m,
            ParamId::L => &mut self.l_m,
            ParamId::Rho => &mut self.rho_kg_per_m3,
            ParamId::Ps => &mut self.ps_pa,
            ParamId::X01 => &mut self.x01_m,
            ParamId::X02 => &mut self.x02_m,
            ParamId::X0 => &mut self.x0_m,
            ParamId::R => &mut self.r,
            ParamId::Kt => &mut self.kt,
            ParamId::Sm => &mut self.sm_m2,
            ParamId::Tau => &mut self.tau_s,
        }
    }

    /// Sets one parameter after checking it against its physical range; on error the
    /// parameters are unchanged. Never allocates.
    pub fn set(&mut self, id: ParamId, value: f64) -> Result<(), ValueError> {
        id.spec().check(value)?;
        *self.slot(id) = value;
        Ok(())
    }

    /// Checks every parameter against its physical range.
    pub fn validate(&self) -> Result<(), ValueError> {
        ParamId::ALL.iter().try_for_each(|&id| id.spec().check(self.get(id)))
    }
}

/// Names one field of [`GlottisParams`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ParamId {
    /// M, kg.
    M,
    /// B, N·s/m.
    B,
    /// K, N/m.
    K,
    /// L, m.
    L,
    /// ρ, kg/m³.
    Rho,
    /// Ps, Pa.
    Ps,
    /// X01, m.
    X01,
    /// X02, m.
    X02,
    /// X0, m.
    X0,
    /// r.
    R,
    /// kt.
    Kt,
    /// S_M, m².
    Sm,
    /// τ, s.
    Tau,
}

/// A parameter's short name (as the command line spells it), unit, meaning and the range
/// of values that keep the model physical.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamSpec {
    /// Short name, as in `--param NAME=VALUE`.
    pub name: &'static str,
    /// SI unit, for messages and displays (`""` for a pure number).
    pub unit: &'static str,
    /// What it is, with the paper's symbol.
    pub meaning: &'static str,
    /// Smallest accepted value.
    pub min: f64,
    /// Largest accepted value.
    pub max: f64,
}

impl ParamSpec {
    /// `Ok` when `value` is finite and within `[min, max]`.
    pub fn check(&self, value: f64) -> Result<(), ValueError> {
        ValueError::check_range(self.name, value, (self.min, self.max), self.unit).map(|_| ())
    }
}

// Ranges: wide enough for every case of the paper's Table 1 (Ps 300–3000 Pa, X01/X02
// 0.005–0.1 mm, X0 0.006–3 mm) and for playing, narrow enough that every quantity in
// eqs. (1)–(13) stays positive and finite.
const SPECS: [ParamSpec; 13] = [
    ParamSpec { name: "m", unit: "kg", meaning: "M, moving mass", min: 1e-6, max: 1e-2 },
    ParamSpec { name: "b", unit: "N·s/m", meaning: "B, damping", min: 0.0, max: 1.0 },
    ParamSpec { name: "k", unit: "N/m", meaning: "K, stiffness", min: 1.0, max: 1e5 },
    ParamSpec { name: "l", unit: "m", meaning: "L, glottis length", min: 1e-3, max: 0.05 },
    ParamSpec { name: "rho", unit: "kg/m³", meaning: "ρ, air density", min: 0.1, max: 2.0 },
    ParamSpec { name: "ps", unit: "Pa", meaning: "Ps, subglottal pressure", min: 0.0, max: 2e4 },
    ParamSpec {
        name: "x01",
        unit: "m",
        meaning: "X01, rest opening at the entry",
        min: 1e-7,
        max: 5e-3,
    },
    ParamSpec {
        name: "x02",
        unit: "m",
        meaning: "X02, rest opening at the exit",
        min: 1e-7,
        max: 5e-3,
    },
    ParamSpec { name: "x0", unit: "m", meaning: "X0, fulcrum position", min: -5e-3, max: 5e-3 },
    ParamSpec { name: "r", unit: "", meaning: "r = s/t, fulcrum ratio", min: 0.01, max: 10.0 },
    ParamSpec {
        name: "kt",
        unit: "",
        meaning: "kt, trans-glottal pressure coefficient",
        min: 0.1,
        max: 10.0,
    },
    ParamSpec { name: "sm", unit: "m²", meaning: "S_M, driven surface", min: 1e-8, max: 1e-3 },
    ParamSpec {
        name: "tau",
        unit: "s",
        meaning: "τ, surface-wave travel time",
        min: 0.0,
        max: 0.01,
    },
];

impl ParamId {
    /// Every parameter, in the order of [`ParamId`].
    pub const ALL: [Self; 13] = [
        Self::M,
        Self::B,
        Self::K,
        Self::L,
        Self::Rho,
        Self::Ps,
        Self::X01,
        Self::X02,
        Self::X0,
        Self::R,
        Self::Kt,
        Self::Sm,
        Self::Tau,
    ];

    /// Name, unit, meaning and range.
    pub const fn spec(self) -> &'static ParamSpec {
        &SPECS[self as usize]
    }

    /// The parameter with this short name (`"k"`, `"x0"`, …).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|id| id.spec().name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_are_unique() {
        for id in ParamId::ALL {
            assert_eq!(ParamId::from_name(id.spec().name), Some(id));
        }
        assert_eq!(ParamId::from_name("nope"), None);
    }

    #[test]
    fn defaults_are_valid_and_paper_cases_too() {
        GlottisParams::fig3().validate().unwrap();
        GlottisParams::table2_seesaw().validate().unwrap();
        GlottisParams::table2_wave().validate().unwrap();
    }

    #[test]
    fn set_rejects_bad_values_and_keeps_the_old_one() {
        let mut p = GlottisParams::default();
        assert!(matches!(p.set(ParamId::K, f64::NAN), Err(ValueError::NotFinite { .. })));
        assert!(matches!(p.set(ParamId::K, -1.0), Err(ValueError::OutOfRange { .. })));
        assert_eq!(p.k_n_per_m, 80.0);
        p.set(ParamId::K, 100.0).unwrap();
        assert_eq!(p.get(ParamId::K), 100.0);
    }
}
