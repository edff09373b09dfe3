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
    /// The exact returning wake: Wagner's strip (Jones states, apparent mass) whose
    /// circulatory lift is Loewy's (1957) C'(k, h, m_n) at the motion's own frequency, at every
    /// inter-blade phase index (docs/MODEL.md §3.6b). No inflow state: the wake layers are the
    /// inflow. The reference the paper's Wagner++ approximates.
    Loewy,
}

impl AeroModel {
    pub const ALL: [AeroModel; 5] = [
        Self::QuasiSteady,
        Self::Wagner,
        Self::WagnerInflow,
        Self::WagnerInflowPeriodic,
        Self::Loewy,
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

    /// Whether the strips' circulatory lift is Loewy's C' at the motion's frequency (only on a
    /// rotor): a frequency-domain model, solved by a per-mode frequency iteration.
    pub fn has_returning_wake(self) -> bool {
        matches!(self, Self::Loewy)
    }

    /// Whether the model's system differs between inter-blade phase indices: through the
    /// inflow state (driven at n = 0 only) or through the returning wake's phase m_n.
    pub fn depends_on_blade_phase(self) -> bool {
        self.has_inflow() || self.has_returning_wake()
    }

    /// The name used in documents and outputs.
    pub fn name(self) -> &'static str {
        match self {
            Self::QuasiSteady => "quasi_steady",
            Self::Wagner => "wagner",
            Self::WagnerInflow => "wagner_inflow",
            Self::WagnerInflowPeriodic => "wagner_inflow_periodic",
            Self::Loewy => "loewy",
        }
    }

    /// The paper's label.
    pub fn paper_label(self) -> &'static str {
        match self {
            Self::QuasiSteady => "quasi-steady",
            Self::Wagner => "Wagner",
            Self::WagnerInflow => "Wagner+",
            Self::WagnerInflowPeriodic => "Wagner++",
            Self::Loewy => "Loewy",
        }
    }
}
