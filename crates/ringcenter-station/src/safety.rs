//! Every fault to one stop category (IEC 60204-1, 9.2.2), in one table, in the manner of PX4's
//! failsafe table: the same [`RULES`] drives the code ([`stop_category`], [`stop`]), the
//! documentation (docs/faults.md holds [`markdown_table`]'s output, checked by a test) and the
//! fault-injection record (`ringcenter run --inject`).
//!
//! The categories:
//! - 0, power removed: the drives are switched off at once (safe torque off with the brakes).
//!   For faults where any further motor force can hurt: a collision, an axis that does not
//!   follow its commands, a link the drives no longer hear.
//! - 1, E-stop deceleration, then power off: the axes are braked under power at the emergency
//!   rate, then disabled. For faults that blind the controller (a sensor it steers by, its
//!   own timing), where a retract could not be watched.
//! - 2, controlled stop: the move in progress is stopped, the slide retracted, the spindle spun
//!   down, power kept. For faults of the process (a timeout, a slip, an undecidable
//!   measurement), where every sensor still works.

use crate::events::Fault;
use ringcenter_hal::{Command, HalError, Station, StationInfo};
use serde::{Deserialize, Serialize};

/// IEC 60204-1 stop categories.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum StopCategory {
    /// Stop category 0: immediate removal of power.
    #[serde(rename = "0")]
    PowerRemoved,
    /// Stop category 1: controlled (emergency) deceleration, then removal of power.
    #[serde(rename = "1")]
    EStopThenOff,
    /// Stop category 2: controlled stop with power kept.
    #[serde(rename = "2")]
    Controlled,
}

impl StopCategory {
    pub fn number(self) -> u8 {
        match self {
            StopCategory::PowerRemoved => 0,
            StopCategory::EStopThenOff => 1,
            StopCategory::Controlled => 2,
        }
    }
}

/// One row of the table: a fault, its stop, why, and how it is detected (the bounds in servo
/// periods, 10 ms at the default 100 Hz).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Rule {
    /// `Fault::name()`.
    pub fault: &'static str,
    pub category: StopCategory,
    /// Why this category.
    pub reason: &'static str,
    /// The detection rule and its bound (`cycle::plausibility` holds the sensors' checks).
    pub detection: &'static str,
}

use StopCategory::{Controlled, EStopThenOff, PowerRemoved};

/// The table. Every `Fault` variant has exactly one row (tested).
pub const RULES: &[Rule] = &[
    Rule {
        fault: "collision",
        category: PowerRemoved,
        reason: "more motor force only presses harder on what was hit",
        detection: "the force's peak since the last reading (the sensor's peak hold) above `collision_force`, or in a push's controlled move and settling above twice the push's model (the breakaway at the largest friction the estimate accepts plus the elastic impact at the planned closing speed): 1 period",
    },
    Rule {
        fault: "drive_not_following",
        category: PowerRemoved,
        reason: "an axis that ignores its commands cannot be stopped by commanding it",
        detection: "the slide encoder more than 0.5 mm (plus the measured force over the loop's stiffness) off the motion board's reference replayed from the commands, or the board reporting another mode than commanded for 2 periods; the spindle turning more than 50 counts off its commanded ramp; the probe's lift-off reporting another state than commanded for longer than its travel time plus 1.5 periods",
    },
    Rule {
        fault: "spindle_stall",
        category: PowerRemoved,
        reason: "a spindle that stands still while commanded to turn is jammed or its drive does not follow",
        detection: "the spindle encoder still for 2 periods while the commanded ramp would turn it 10 counts or more, or standing more than 50 counts behind the ramp",
    },
    Rule {
        fault: "communication_loss",
        category: PowerRemoved,
        reason: "the drives no longer hear the controller: they stop themselves (their watchdog), the controller cannot",
        detection: "drive side: no heartbeat for `safety.watchdog_ms`; controller side: `Feedback::watchdog`, a command refused with a communication error, or reads failing past the watchdog time with the heartbeat refused too",
    },
    Rule {
        fault: "unplanned_contact",
        category: EStopThenOff,
        reason: "something touches the pusher outside a push; the force is still below the collision limit, so a braked stop keeps the axes under control",
        detection: "the force's peak above `unplanned_contact_force` outside a push's controlled move and its settling (the jump-in and the pause included): 1 period",
    },
    Rule {
        fault: "estop",
        category: EStopThenOff,
        reason: "the station's E-stop circuit: emergency deceleration, then the drives off",
        detection: "`Feedback::estop`",
    },
    Rule {
        fault: "stale_feedback",
        category: EStopThenOff,
        reason: "without fresh readings the controller steers blind; the drives still obey, so they are braked under power",
        detection: "reads failing for longer than the watchdog time (`safety.watchdog_ms`) while the heartbeat gets through: the cycle's stale tick stops",
    },
    Rule {
        fault: "deadline_missed",
        category: EStopThenOff,
        reason: "a late servo tick leaves the last command running unwatched",
        detection: "a tick's work (`VirtualTime::compute_cost`) running more than one period past the tick",
    },
    Rule {
        fault: "probe_over_range",
        category: EStopThenOff,
        reason: "the probe is what keeps the pusher off the part; lost, the slide must stop at once",
        detection: "three readings in a row out of the stroke further from the surface's predicted path than the part can move (3 periods); a surface leaving the stroke gradually is chased, and lost for a quarter turn with a model whose offset cannot leave it",
    },
    Rule {
        fault: "probe_stuck",
        category: EStopThenOff,
        reason: "a frozen probe reads a surface that is not there: the follower drives toward the part",
        detection: "the counts unchanged for 5 periods while the model of the still part says the reading had to move 20 counts plus 4 model residuals, or pressed without force with counts unchanged (2 periods), or unchanged for as many readings as the probe's noise needs to move them but with probability 1e-9 (41 at 100 Hz)",
    },
    Rule {
        fault: "probe_dead",
        category: EStopThenOff,
        reason: "a dead channel reads a constant; the follower and the model would both trust it",
        detection: "three readings in a row at one value the probe jumped to off the surface's path, or at the end of the stroke without its flag (3 periods)",
    },
    Rule {
        fault: "force_sensor_dead",
        category: EStopThenOff,
        reason: "collision detection is blind: no move may go on that relies on it",
        detection: "2 periods of a push with the probe showing the pusher 50 um into the part and 0.5 N or less, or one reading for as many samples as the sensor's noise needs to move it but with probability 1e-9 (890 at 100 Hz)",
    },
    Rule {
        fault: "encoder_jump",
        category: EStopThenOff,
        reason: "the table angle is no longer known: push timing and the model are void",
        detection: "a spindle count step more than twice the commanded ramp's step plus 2 counts off it: 1 period",
    },
    Rule {
        fault: "sensor_fault",
        category: EStopThenOff,
        reason: "a reading that is not a number: the controller steers blind",
        detection: "a non-finite force reading, or three probe readings in a row outside its stroke",
    },
    Rule {
        fault: "probe_spikes",
        category: Controlled,
        reason: "the readings are unusable for the model, but the follower still holds the surface: stop and retract under control",
        detection: "more than 5 of the last 50 readings rejected for leaving the surface's predicted path (the part turning at its offset, its own sliding before a model, the table's acceleration, 50 um of form and noise)",
    },
    Rule {
        fault: "timeout",
        category: Controlled,
        reason: "the process took too long; every sensor works",
        detection: "the cycle's `--timeout-s`; the executor's net at the timeout plus 30 s E-stops a cycle whose stop did not end",
    },
    Rule {
        fault: "part_slipped",
        category: Controlled,
        reason: "the part moved by itself; the axes are fine",
        detection: "successive models without a push disagree beyond their bands, or the surface leaves the stroke with a model whose offset cannot",
    },
    Rule {
        fault: "part_knocked",
        category: Controlled,
        reason: "the part was moved from outside; the axes are fine",
        detection: "three readings in a row off the surface's predicted path with a live probe: the surface stepped and stays (3 periods)",
    },
    Rule {
        fault: "part_runs_away",
        category: Controlled,
        reason: "the pushes throw the part away; stop pushing, retract",
        detection: "a push leaves the part further off than it found it by `runaway_growth`, or three pushes in a row throw it across",
    },
    Rule {
        fault: "no_part",
        category: Controlled,
        reason: "nothing to centre; nothing is wrong with the station",
        detection: "no contact within the probe's stroke for a turn, or a model whose offset reaches its radius",
    },
    Rule {
        fault: "too_many_pushes",
        category: Controlled,
        reason: "the process does not converge",
        detection: "`max_pushes` pushes without reaching the tolerance",
    },
    Rule {
        fault: "planning",
        category: Controlled,
        reason: "no plan: stop and retract",
        detection: "the planner refuses its input, or the station refuses a planned command",
    },
    Rule {
        fault: "planning_overrun",
        category: Controlled,
        reason: "a plan that came late is stale; the servo kept its period, so stop under control",
        detection: "a tick's work above `executor::TICK_BUDGET` (half) of the servo period",
    },
    Rule {
        fault: "stop_requested",
        category: Controlled,
        reason: "the operator asked for a stop; nothing is wrong",
        detection: "`POST /api/stop` to the station service, taken by the servo at its next tick",
    },
    Rule {
        fault: "not_decidable",
        category: Controlled,
        reason: "the measurement cannot decide the centre; nothing is wrong with the axes",
        detection: "too few distinct angles, too short an arc, a constant signal, or an estimate beyond the radius",
    },
];

/// The row of a fault.
pub fn rule(f: &Fault) -> &'static Rule {
    let name = f.name();
    // Every name has a row: `every_fault_has_exactly_one_rule` checks each variant.
    RULES.iter().find(|r| r.fault == name).expect("every fault has a row in the stop-category table")
}

/// The stop category of a fault.
pub fn stop_category(f: &Fault) -> StopCategory {
    rule(f).category
}

/// Command the stop of `category` on the station now. Category 2's retract and spin-down are
/// the cycle's sequence; here it is the first step (slide stop and spindle stop at their
/// normal limits). Categories 0 and 1 both use the drives' emergency reaction: the twin's
/// drives have one (the E-stop deceleration, then disabled), which is what a linear motor
/// without a holding brake must do when its power is removed (docs/faults.md).
pub fn stop(category: StopCategory, station: &mut dyn Station) -> Result<(), HalError> {
    match category {
        PowerRemoved | EStopThenOff => station.command(Command::EStop),
        Controlled => {
            let info: StationInfo = station.info().clone();
            let slide = station.command(Command::SlideStop { decel: info.slide_max_accel });
            let spindle = station.command(Command::SpindleSpeed { speed: 0.0, accel: info.spindle_max_accel });
            slide.and(spindle)
        }
    }
}

/// The table as docs/faults.md shows it.
pub fn markdown_table() -> String {
    let mut s = String::from("| fault | stop category | why | detection |\n| --- | --- | --- | --- |\n");
    for r in RULES {
        s.push_str(&format!("| `{}` | {} | {} | {} |\n", r.fault, r.category.number(), r.reason, r.detection));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One example of every variant. The match below has no wildcard, so a new variant does
    /// not compile until it is listed here, and then the test asks for its row.
    fn every_fault() -> Vec<Fault> {
        let s = || String::new();
        let all = vec![
            Fault::Timeout { after_s: 1.0 },
            Fault::Collision { force_n: 1.0 },
            Fault::UnplannedContact { force_n: 1.0 },
            Fault::EStop,
            Fault::NoPart { detail: s() },
            Fault::PartSlipped { detail: s() },
            Fault::PartRunsAway { detail: s() },
            Fault::ProbeOverRange,
            Fault::SensorFault { detail: s() },
            Fault::TooManyPushes { pushes: 1 },
            Fault::Planning { detail: s() },
            Fault::CommunicationLoss { detail: s() },
            Fault::StaleFeedback { for_s: 1.0 },
            Fault::DriveNotFollowing { axis: s(), detail: s() },
            Fault::ProbeStuck { detail: s() },
            Fault::ProbeSpikes { count: 1 },
            Fault::ProbeDead { detail: s() },
            Fault::ForceSensorDead { detail: s() },
            Fault::EncoderJump { counts: 1 },
            Fault::SpindleStall { detail: s() },
            Fault::DeadlineMissed { late_s: 1.0 },
            Fault::PlanningOverrun { cost_s: 1.0 },
            Fault::NotDecidable { detail: s() },
            Fault::PartKnocked { detail: s() },
            Fault::StopRequested,
        ];
        for f in &all {
            match f {
                Fault::Timeout { .. }
                | Fault::Collision { .. }
                | Fault::UnplannedContact { .. }
                | Fault::EStop
                | Fault::NoPart { .. }
                | Fault::PartSlipped { .. }
                | Fault::PartRunsAway { .. }
                | Fault::ProbeOverRange
                | Fault::SensorFault { .. }
                | Fault::TooManyPushes { .. }
                | Fault::Planning { .. }
                | Fault::CommunicationLoss { .. }
                | Fault::StaleFeedback { .. }
                | Fault::DriveNotFollowing { .. }
                | Fault::ProbeStuck { .. }
                | Fault::ProbeSpikes { .. }
                | Fault::ProbeDead { .. }
                | Fault::ForceSensorDead { .. }
                | Fault::EncoderJump { .. }
                | Fault::SpindleStall { .. }
                | Fault::DeadlineMissed { .. }
                | Fault::PlanningOverrun { .. }
                | Fault::NotDecidable { .. }
                | Fault::PartKnocked { .. }
                | Fault::StopRequested => {}
            }
        }
        all
    }

    #[test]
    fn every_fault_has_exactly_one_rule() {
        let all = every_fault();
        for f in &all {
            assert_eq!(RULES.iter().filter(|r| r.fault == f.name()).count(), 1, "{}", f.name());
        }
        assert_eq!(RULES.len(), all.len(), "a row without a fault");
    }

    #[test]
    fn the_issue_s_categories() {
        // Issue 12: collision, drive not following and communication loss remove power;
        // timeout, part slip and not decidable are controlled stops.
        let cat = |f: Fault| stop_category(&f);
        assert_eq!(cat(Fault::Collision { force_n: 3000.0 }), PowerRemoved);
        assert_eq!(cat(Fault::DriveNotFollowing { axis: "slide".into(), detail: String::new() }), PowerRemoved);
        assert_eq!(cat(Fault::CommunicationLoss { detail: String::new() }), PowerRemoved);
        assert_eq!(cat(Fault::EStop), EStopThenOff);
        assert_eq!(cat(Fault::Timeout { after_s: 60.0 }), Controlled);
        assert_eq!(cat(Fault::PartSlipped { detail: String::new() }), Controlled);
        assert_eq!(cat(Fault::NotDecidable { detail: String::new() }), Controlled);
    }

    #[test]
    fn docs_faults_md_holds_the_table() {
        let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/faults.md")).expect("docs/faults.md");
        assert!(doc.contains(&markdown_table()), "docs/faults.md must hold the table as safety::markdown_table() prints it:\n{}", markdown_table());
    }

    #[test]
    fn stops_command_the_drives() {
        use ringcenter_hal::mock::MockStation;
        use ringcenter_hal::{Lifecycle, VirtualTime};
        let mut m = MockStation::new(MockStation::thesis_info(), 0.2);
        m.configure().unwrap();
        m.activate().unwrap();
        m.command(Command::SpindleSpeed { speed: 2.0, accel: 4.0 }).unwrap();
        stop(Controlled, &mut m).unwrap();
        assert_eq!(m.lifecycle(), Lifecycle::Active, "a controlled stop keeps power");
        assert!(matches!(m.log.last(), Some((_, Command::SpindleSpeed { speed, .. })) if *speed == 0.0));
        stop(EStopThenOff, &mut m).unwrap();
        m.advance_to(1.0).unwrap();
        assert_eq!(m.lifecycle(), Lifecycle::Fault);
        assert!(m.read().unwrap().estop);
    }
}
