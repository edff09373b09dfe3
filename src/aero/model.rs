//! The aerodynamic model cases of the paper's Figures 13-14, plus the quasi-steady baseline.

use serde::{Deserialize, Serialize};

use super::strip::Circulation;

/// Which unsteady contributions a strip carries (the paper's cases 1-3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum AeroModel {
    /// w_eff = w, no states, no inflow dynamics: the baseline.
    QuasiSteady,
    /// Case 1, "Wagner": blade airfoil only (Jones states).
    Wagner,
    /// Case 2, "Wagner+": blade airfoil and Carpenter-Fridovich rotor inflow.
    WagnerInflow,
    /// Case 3, "Wagner++": blade airfoil, rotor inflow and the wake periodicity factor.
    WagnerInflowPeriodic,
}

impl AeroModel {
    pub const ALL: [AeroModel; 4] = [
        Self::QuasiSteady,
        Self::Wagner,
        Self::WagnerInflow,
        Self::WagnerInflowPeriodic,
    ];

    /// The models an analysis runs when the document names none: the paper's three cases on a
    /// rotor, Wagner alone where there is no rotor inflow.
    pub fn defaults(on_rotor: bool) -> Vec<AeroModel> {
        if on_rotor {
            vec![Self::Wagner, Self::WagnerInflow, Self::WagnerInflowPeriodic]
        } else {
            vec![Self::Wagner]
        }
    }

    pub fn circulation(self) -> Circulation {
        match self {
            Self::QuasiSteady => Circulation::QuasiSteady,
            _ => Circulation::Wagner,
        }
    }

    /// Whether the model carries the rotor inflow state (only meaningful on a rotor).
    pub fn has_inflow(self) -> bool {
        matches!(self, Self::WagnerInflow | Self::WagnerInflowPeriodic)
    }

    pub fn has_periodicity(self) -> bool {
        matches!(self, Self::WagnerInflowPeriodic)
    }

    /// The name used in documents and outputs.
    pub fn name(self) -> &'static str {
        match self {
            Self::QuasiSteady => "quasi_steady",
            Self::Wagner => "wagner",
            Self::WagnerInflow => "wagner_inflow",
            Self::WagnerInflowPeriodic => "wagner_inflow_periodic",
        }
    }

    /// The paper's label.
    pub fn paper_label(self) -> &'static str {
        match self {
            Self::QuasiSteady => "quasi-steady",
            Self::Wagner => "Wagner",
            Self::WagnerInflow => "Wagner+",
            Self::WagnerInflowPeriodic => "Wagner++",
        }
    }
}
