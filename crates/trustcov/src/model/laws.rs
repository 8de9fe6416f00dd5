//! The control laws: the position law (eq. 8) and the trust-weight laws
//! (eqs. 9 and 14, their variants `resilient` and `heavy-ball`, and the two
//! reference laws `fixed` and `oracle`).

use crate::geometry::Vec2;
use serde::{Deserialize, Serialize};

/// A trust-weight law, selected by name in scenario files and on the command
/// line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TrustLaw {
    /// Eq. (14): neighbors' readings compared at the midpoint `q_c` of each
    /// shared edge.
    Point,
    /// Eq. (9): readings integrated along each shared edge.
    Boundary,
    /// The weights never change (the paper's runs "without adaptive
    /// weightings", Figs. 4 and 6).
    Fixed,
    /// `w_i = h_i` from the start, never changed (the "sensor qualities known
    /// beforehand" reference of Remark 3).
    Oracle,
    /// Eq. (14) with W-MSR trimming (LeBlanc et al. 2013): each robot drops
    /// up to `F` of its largest positive and `F` of its most negative neighbor
    /// differences before summing ([`crate::model::resilient`]).
    Resilient,
    /// Eq. (14) with Polyak (heavy-ball) momentum carried in each robot's
    /// mass-weighted flow `z_i = M_i dw_i`:
    /// `z_i <- beta z_i + dt M_i w_dot_i`, `w_i += z_i / M_i`
    /// (`beta` = [`ControlParams::momentum`]). Euler only; see
    /// [`crate::simulation::engine::Simulator::advance`] and docs/equations.md.
    #[serde(rename = "heavy-ball")]
    HeavyBall,
}

impl TrustLaw {
    /// Every law, in the order `point`, `boundary`, `fixed`, `oracle`,
    /// `resilient`, `heavy-ball`.
    pub const ALL: [TrustLaw; 6] = [
        TrustLaw::Point,
        TrustLaw::Boundary,
        TrustLaw::Fixed,
        TrustLaw::Oracle,
        TrustLaw::Resilient,
        TrustLaw::HeavyBall,
    ];

    /// The law's name as written in files.
    pub fn name(self) -> &'static str {
        match self {
            TrustLaw::Point => "point",
            TrustLaw::Boundary => "boundary",
            TrustLaw::Fixed => "fixed",
            TrustLaw::Oracle => "oracle",
            TrustLaw::Resilient => "resilient",
            TrustLaw::HeavyBall => "heavy-ball",
        }
    }

    /// True for the laws that change the weights (`point`, `boundary`,
    /// `resilient`, `heavy-ball`).
    pub fn is_adaptive(self) -> bool {
        matches!(
            self,
            TrustLaw::Point | TrustLaw::Boundary | TrustLaw::Resilient | TrustLaw::HeavyBall
        )
    }
}

impl std::fmt::Display for TrustLaw {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A law name that is not one of [`TrustLaw::ALL`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "unknown trust law `{0}`: expected point, boundary, fixed, oracle, resilient or heavy-ball"
)]
pub struct UnknownLaw(pub String);

impl std::str::FromStr for TrustLaw {
    type Err = UnknownLaw;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        TrustLaw::ALL
            .into_iter()
            .find(|l| l.name() == s)
            .ok_or_else(|| UnknownLaw(s.to_string()))
    }
}

/// The controller's parameters: gains, speed limit, trust law and the
/// vanishing-cell limiter switch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlParams {
    /// Position gain k_p of eq. (8).
    pub k_p: f64,
    /// Weight gain k_w of eqs. (9) and (14).
    pub k_w: f64,
    /// Optional speed limit: `|p_dot|` is scaled down to at most this value.
    pub max_speed: Option<f64>,
    /// The trust law.
    pub law: TrustLaw,
    /// Whether the vanishing-cell limiter is on (see [`crate::model::robot`]).
    /// On by default; turning it off is for experiments that show the
    /// instability it prevents.
    pub mass_floor: bool,
    /// `resilient` only: how many of the largest and of the smallest neighbor
    /// differences each robot may drop (W-MSR's F; default 1).
    pub resilient_f: usize,
    /// `heavy-ball` only: the momentum beta, `0 <= beta < 1` (default
    /// [`DEFAULT_MOMENTUM`]); `beta = 0` is the point law. Ignored by the
    /// other laws.
    pub momentum: f64,
}

/// The default momentum of the `heavy-ball` law. On paper-a (its own gain,
/// `k_w dt = 0.01`) the spread of `w - h` falls below 1e-3 in 908 steps with
/// it, against 9,606 for the point law; 0.95 takes 348 and 0.97 about 420 (past
/// critical damping the slow modes ring). A lower beta only slows the law
/// down; docs/performance.md, "A faster law?", tells how to tune it.
pub const DEFAULT_MOMENTUM: f64 = 0.9;

impl Default for ControlParams {
    fn default() -> Self {
        ControlParams {
            k_p: 1.0,
            k_w: 1.0,
            max_speed: None,
            law: TrustLaw::Point,
            mass_floor: true,
            resilient_f: 1,
            momentum: DEFAULT_MOMENTUM,
        }
    }
}

/// The position law (eq. 8), `p_dot_i = k_p (C_Wi - p_i)`, scaled down to
/// `max_speed` when it is given. A robot with an empty cell (no centroid)
/// stays still.
pub fn position_rate(k_p: f64, max_speed: Option<f64>, p: Vec2, centroid: Option<Vec2>) -> Vec2 {
    let Some(c) = centroid else {
        return Vec2::ZERO;
    };
    let v = (c - p) * k_p;
    match max_speed {
        Some(s) => {
            let speed = v.norm();
            if speed > s && speed > 0.0 {
                v * (s / speed)
            } else {
                v
            }
        }
        None => v,
    }
}
