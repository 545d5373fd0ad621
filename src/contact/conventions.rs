//! Modelling conventions the thesis does not print, as options of the composed sub-models.
//!
//! Each is a reading of the thesis that moves the regime map (docs/model.md §5).
//! [`Conventions::default`] is the thesis as stated; a [`LawKind`] preset may start from other
//! choices ([`LawKind::preset_conventions`]), a named [`ConventionsPreset`] may replace some of
//! them (a scene's `[conventions] preset`), and a scene file may override any of them.

use super::LawKind;
use serde::{Deserialize, Serialize};

/// Which normal force the JKR Coulomb (sliding) and rolling limits scale with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrictionLimit {
    /// |F + 2F_c| (Thornton & Yin 1991): F the total normal force, F_c the pull-off force.
    #[default]
    TotalPlusPullOff,
    /// The net normal force |F|.
    Net,
    /// The elastic Hertz part alone, (4/3)E*√(R*δ)δ, zero for δ ≤ 0 (LIGGGHTS-family JKR codes).
    ElasticHertz,
    /// |F_elastic + 2F_c|, the JKR elastic force without the dashpot (LAMMPS granular `jkr`).
    ElasticPlusPullOff,
}

/// Where an attached JKR contact breaks when pulled apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JkrBreak {
    /// JKR's critical (displacement-controlled) overlap δ_c < 0, where dδ/da = 0.
    #[default]
    CriticalOverlap,
    /// Zero overlap: no necking; the contact breaks as soon as the surfaces separate.
    ZeroOverlap,
    /// The overlap of maximum tension (force-controlled pull-off, F = −F_c at a = a0/4^{1/3}),
    /// as LAMMPS's granular `jkr` does.
    MaxTension,
}

/// The radius R of the in-contact capillary force 2πRγ cos θ (eq 60).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ContactForceRadius {
    /// Eq 45's capillary radius R = 2R_iR_j/(R_i + R_j) = 2R*.
    #[default]
    Capillary,
    /// The reduced radius R* (eq 60 prints "R_eff", the symbol eqs 4–15 use for R*).
    Reduced,
}

/// The static capillary force of a bridge across a gap.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BridgeForce {
    /// Rabinovich et al. 2005 closed forms (eqs 33, 43).
    #[default]
    Rabinovich,
    /// The exact Young–Laplace solution, interpolated in capdem's built-in table.
    Exact,
}

/// The rupture distance of a bridge.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BridgeRupture {
    /// Willett et al. 2000 (eqs 52, 53).
    #[default]
    Willett,
    /// Lian et al. 1993 (eq 51).
    Lian,
    /// The exact Young–Laplace fold, from capdem's built-in table.
    Exact,
}

/// Every convention a contact law can be run with. Options that a law's sub-models do not have
/// (a JKR option on a Hertz law) are ignored by that law; a scene that sets one is refused
/// ([`crate::scene`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Conventions {
    /// JKR: the normal force behind the sliding and rolling limits (eq 11's μF_n and the
    /// rolling torque's F_n; read by [`crate::contact::Jkr`]).
    pub friction_limit: FrictionLimit,
    /// JKR: whether the normal dashpot (eqs 6–9) acts in tension (δ < 0, necking); off, the
    /// force there is the elastic JKR force of eq 13 alone ([`crate::contact::Jkr`]).
    pub dashpot_in_tension: bool,
    /// JKR: whether the tangential spring (eqs 5, 7, 9, 11) and the rolling torque act in
    /// tension (δ < 0); off, both are zero there ([`crate::contact::Mindlin`],
    /// [`crate::contact::ConstantTorque`]). Hertz contacts are never in tension.
    pub tangential_in_tension: bool,
    /// JKR: where an attached contact breaks; the neighbour range follows it.
    pub jkr_break: JkrBreak,
    /// Wet: whether the viscous (lubrication) force of eqs 55/56 acts while the solids
    /// overlap (at H_min, thesis 3.3.2.2) ([`crate::contact::NaseViscous`]).
    pub viscous_in_overlap: bool,
    /// Wet: the radius of the in-contact capillary force of a pair (eq 60; the wall keeps
    /// eq 59); Rabinovich force only ([`crate::contact::PendularBridge`]).
    pub contact_force_radius: ContactForceRadius,
    /// Wet: the capillary force across a gap.
    pub bridge_force: BridgeForce,
    /// Wet: the rupture distance, fixed when the bridge forms; the neighbour range follows it.
    pub bridge_rupture: BridgeRupture,
}

impl Conventions {
    /// The thesis as stated: Thornton & Yin limits, dashpot, spring and rolling torque active in
    /// tension, break at JKR's critical overlap; viscous force in overlap, eq 45's radius in
    /// eq 60, Rabinovich force, Willett rupture.
    pub const THESIS: Conventions = Conventions {
        friction_limit: FrictionLimit::TotalPlusPullOff,
        dashpot_in_tension: true,
        tangential_in_tension: true,
        jkr_break: JkrBreak::CriticalOverlap,
        viscous_in_overlap: true,
        contact_force_radius: ContactForceRadius::Capillary,
        bridge_force: BridgeForce::Rabinovich,
        bridge_rupture: BridgeRupture::Willett,
    };
}

impl Conventions {
    /// The thesis's conventions with LAMMPS's granular `jkr` choices
    /// ([`ConventionsPreset::LammpsMatched`]).
    pub const LAMMPS_MATCHED: Conventions =
        ConventionsPreset::LammpsMatched.over(Conventions::THESIS);
}

/// A named set of conventions that replaces some of a law preset's (a scene's
/// `[conventions] preset`; keys set beside it must agree with it).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConventionsPreset {
    /// The law preset's own conventions, the thesis as stated for `dry_jkr` (as if unset).
    #[default]
    AsStated,
    /// LAMMPS's granular `jkr` (LAMMPS manual, "pair_style granular"): the contact breaks at
    /// the pull-off force ("they experience a tensile force up to 3πγR, at which point they
    /// lose contact": [`JkrBreak::MaxTension`]), and the sliding and rolling limits scale with
    /// F_n0 = |F_ne + 2F_pulloff|, F_ne the normal force without its damping part
    /// ([`FrictionLimit::ElasticPlusPullOff`]). Everything else stays the law preset's: LAMMPS
    /// computes the damping and the tangential and rolling forces of every touching pair, in
    /// tension too, as the thesis does. What this cannot match (damping, the rolling spring):
    /// `crate::reference::mapping`.
    LammpsMatched,
}

impl ConventionsPreset {
    /// Every preset, in declaration order.
    pub const ALL: [ConventionsPreset; 2] = [
        ConventionsPreset::AsStated,
        ConventionsPreset::LammpsMatched,
    ];

    /// Its scene name.
    pub const fn name(self) -> &'static str {
        match self {
            ConventionsPreset::AsStated => "as_stated",
            ConventionsPreset::LammpsMatched => "lammps_matched",
        }
    }

    /// The [`Conventions`] fields (scene names) it replaces.
    pub const fn keys(self) -> &'static [&'static str] {
        match self {
            ConventionsPreset::AsStated => &[],
            ConventionsPreset::LammpsMatched => &["friction_limit", "jkr_break"],
        }
    }

    /// `base` with this preset's conventions in place of its own.
    pub const fn over(self, base: Conventions) -> Conventions {
        match self {
            ConventionsPreset::AsStated => base,
            ConventionsPreset::LammpsMatched => Conventions {
                friction_limit: FrictionLimit::ElasticPlusPullOff,
                jkr_break: JkrBreak::MaxTension,
                ..base
            },
        }
    }
}

impl std::fmt::Display for ConventionsPreset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for ConventionsPreset {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| {
                let names: Vec<&str> = Self::ALL.iter().map(|p| p.name()).collect();
                format!(
                    "unknown conventions preset '{s}' (one of: {})",
                    names.join(", ")
                )
            })
    }
}

impl Default for Conventions {
    fn default() -> Self {
        Conventions::THESIS
    }
}

impl LawKind {
    /// The conventions this preset starts from: the thesis's, except where the preset's name
    /// says otherwise (`dry_jkr_net_limit`: net-force limits; `wet_hertz_exact_bridge`: exact
    /// force and rupture).
    pub fn preset_conventions(self) -> Conventions {
        match self {
            LawKind::DryJkrNetLimit => Conventions {
                friction_limit: FrictionLimit::Net,
                ..Conventions::THESIS
            },
            LawKind::WetHertzExactBridge => Conventions {
                bridge_force: BridgeForce::Exact,
                bridge_rupture: BridgeRupture::Exact,
                ..Conventions::THESIS
            },
            _ => Conventions::THESIS,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The preset's keys are exactly the fields it changes, and its names parse back.
    #[test]
    fn preset_keys_are_the_fields_it_changes() {
        for p in ConventionsPreset::ALL {
            let a = serde_json::to_value(p.over(Conventions::THESIS)).unwrap();
            let b = serde_json::to_value(Conventions::THESIS).unwrap();
            let changed: Vec<&str> = a
                .as_object()
                .unwrap()
                .iter()
                .filter(|(k, v)| b[k.as_str()] != **v)
                .map(|(k, _)| k.as_str())
                .collect();
            assert_eq!(changed, p.keys(), "{p}");
            assert_eq!(p.name().parse::<ConventionsPreset>(), Ok(p));
            assert_eq!(serde_json::to_value(p).unwrap(), p.name());
        }
        assert!("lammps".parse::<ConventionsPreset>().is_err());
        assert_eq!(Conventions::LAMMPS_MATCHED.jkr_break, JkrBreak::MaxTension);
    }
}
