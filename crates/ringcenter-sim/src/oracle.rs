//! Ground truth of the simulated station, for tests, benchmarks and reports only. The
//! controller never sees this: it speaks to the `Station` trait.

use crate::plant::{Events, PartMode};
use serde::{Deserialize, Serialize};

/// A snapshot of the true state (SI units, table frame for the part).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Oracle {
    pub time: f64,
    pub table_angle: f64,
    pub spindle_speed: f64,
    /// Carriage (pusher face) position, world x, m.
    pub slide_position: f64,
    pub slide_velocity: f64,
    /// The motion board's filtered reference; minus `slide_position` it is the following error.
    pub slide_reference: f64,
    /// Velocity of the motion board's (unfiltered) reference, m/s.
    pub slide_reference_velocity: f64,
    /// Part centre in the table frame, m: offset d = |centre|, direction atan2(y, x).
    pub part_centre: [f64; 2],
    pub part_velocity: [f64; 2],
    pub part_mode: PartMode,
    pub contact: bool,
    /// Pusher contact force, N (0 out of contact).
    pub contact_force: f64,
    /// Presliding deflection |p - anchor| while stuck, m.
    pub presliding: f64,
    /// Largest radius of the part's outline (true MMC), m.
    pub max_radius: f64,
    /// Mechanical energy in the table frame: part kinetic + presliding and contact springs
    /// + centrifugal potential -m w^2 r^2 / 2, J.
    pub energy: f64,
    pub events: Events,
    /// The motion board's present move or stream has finished (as the board reports it).
    pub slide_motion_done: bool,
}

impl Oracle {
    pub fn offset(&self) -> f64 {
        self.part_centre[0].hypot(self.part_centre[1])
    }
    pub fn direction(&self) -> f64 {
        self.part_centre[1].atan2(self.part_centre[0])
    }
}
