//! The paper's model: sensor models gamma (eq. 7), the position law (eq. 8),
//! the trust-weight adaptation laws (eqs. 9 and 14) and the coverage costs
//! (eqs. 2 and 4).
//!
//! Everything a single robot computes lives in [`robot`]: [`robot::robot_update`]
//! takes the robot's own power cell and what its neighbors report (readings at
//! shared boundary points), and returns its velocity and weight rate. The
//! simulator calls it for every robot; a distributed implementation calls the
//! same function on each robot.

pub mod cost;
pub mod laws;
pub mod resilient;
pub mod robot;
pub mod sensor;
pub mod sensors;

pub use cost::{cost_h, cost_w, sensing_cost};
pub use laws::{position_rate, ControlParams, TrustLaw, UnknownLaw, DEFAULT_MOMENTUM};
pub use robot::{robot_update, Neighborhood, RobotUpdate};
pub use sensor::{Quadratic, SensorContext, SensorModel};
