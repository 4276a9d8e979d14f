//! The cycle's settings in SI units: rates, the estimator and validity rule, following and
//! approach, spindle rule, push moves, adaptation, limits. Built from what an operator knows
//! about the station and the part (its preset's nominal mass and diameter, never the
//! simulator's truth), then adjusted by flags.

use ringcenter_core::geometry::validity::{Band, Validity};
use ringcenter_core::geometry::{EstimatorConfig, Method};
use ringcenter_core::planning::adaptation::AdaptationConfig;
use ringcenter_core::planning::compensation::CompensationConfig;
use ringcenter_core::planning::push::MoveParams;
use ringcenter_core::planning::quantum::{design, QuantumDesign};
use ringcenter_core::planning::reaction::ReactionParams;
use ringcenter_core::planning::servo_slide::ServoSlide;
use ringcenter_hal::StationInfo;
use ringcenter_presets::{PartPreset, StationPreset};
use std::f64::consts::TAU;

/// Everything the centering cycle is told.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CycleConfig {
    /// Servo and acquisition rate, Hz (100 by default, up to 1000).
    pub servo_rate: f64,
    /// Radius of the probe's roller tip, m, when it rests on the part (0 for a sharp stylus):
    /// the estimator is fed the roller centre's radius (`geometry::roller`).
    pub roller_radius: f64,
    /// Modelling task period in spindle rotation, rad (5 deg).
    pub model_every: f64,
    /// Communication task rate, Hz.
    pub comm_rate: f64,
    /// Centred when the validated offset is within this, m (2.5 um).
    pub tolerance: f64,
    pub method: Method,
    pub estimator: EstimatorConfig,
    pub validity: Validity,
    /// A part is `not_decidable` when the expanded uncertainty of its offset exceeds this share
    /// of the tolerance on two revolutions (`policy::verdict`): the conformance zone left
    /// (tolerance less U) would then be less than half the tolerance, and a gauge whose
    /// uncertainty takes most of the tolerance cannot tell good parts from bad (the usual gauge
    /// capability rules ask for a ratio of a tenth to a quarter; half is the most a centring
    /// station's cycle can still close on).
    pub max_uncertainty_fraction: f64,
    /// The probe's noise and resolution, m (station preset), for the uncertainty budget.
    pub probe_noise: f64,
    pub probe_resolution: f64,
    /// The force sensor's noise (standard deviation) and resolution (one ADC count), N: what a
    /// live sensor shows at rest, the floor the dead-sensor check looks for.
    pub force_noise: f64,
    pub force_resolution: f64,
    /// Below this offset a push waits for a model over a full revolution: on a shorter arc the
    /// part's form error can pass for offset of this size, m.
    pub full_revolution_below: f64,
    /// Learn the part's form from full revolutions and subtract it from later samples; the
    /// local radius where the pusher meets the part comes from it too.
    pub learn_form: bool,
    /// With the form subtracted, a push below `full_revolution_below` waits for this arc
    /// only, rad.
    pub corrected_min_arc: f64,
    /// On a partial turn of a form-corrected window, fit the centre with the part's radius
    /// known from the newest full-turn model (`geometry::known_radius`): on a short arc the
    /// three-parameter fit cannot tell the offset along the arc from the radius.
    pub known_radius_fit: bool,
    /// The first push waits for a model over the whole first turn, which teaches the form map
    /// (issue 13, lever 2): on for the heavy family, off for light parts, which push on the
    /// first valid partial-turn model and learn the form on a later window's full turn (the
    /// verdict always waits for a full revolution). Measured in docs/cycle.md, "Cycle time
    /// (issue 13)": part 4 pushed early lost time (its coarse pushes, planned from a short
    /// arc, land worse and its fine regime's quanta cost 3.6 s each).
    pub form_turn_before_first_push: bool,
    /// The jump-in stops this short of the part's expected surface: the thesis's 500 um at
    /// large offsets, shrinking with the offset and the model's band to `safety_gap_min`.
    pub safety_gap_min: f64,
    /// Nominal part radius, m, and mass, kg (from the part preset).
    pub part_radius: f64,
    pub part_mass: f64,
    /// Nominal friction the planner assumes (the true one is unknown).
    pub mu_static: f64,
    pub mu_kinetic: f64,
    /// Largest offset a loaded part may have, m: sets the approach clearance.
    pub max_offset: f64,
    /// A push that leaves the part this much further off centre than it found it, or the
    /// third push in a row to throw it this far past the centre (for parts whose nominal
    /// kinetic friction is within twice the probe's force at the pusher face), faults the cycle
    /// (`Fault::PartRunsAway`), m. Over 40 seeded cycles of each thesis part, at nominal
    /// friction and 40 % above it, no push grew the offset by more than 40 um and none threw
    /// the part a millimetre across twice in a row; with friction 40 % low a light part whose
    /// kinetic friction is below the probe's force at the pusher face lands 5-7 mm across on
    /// every push; a heavy part 40 % low is thrown 2-7 mm across up to 11 times running too, but
    /// by pushes planned on the nominal friction, which the live estimate corrects.
    pub runaway_growth: f64,
    /// Lift the probe off the part for each push and the part's free slide after it: on
    /// stations with a lift-off, for parts whose nominal kinetic friction is less than twice
    /// the plunger's force collapsed at the pusher face. The true friction may be a third
    /// below the nominal (rings: mu_s 0.10 to 0.25 against the nominal 0.15), and a part whose
    /// kinetic friction the probe's force overcomes slides on after every push until the
    /// plunger's spring has extended: 0.5 kg at mu_s 0.15 (kinetic 0.55 N against the
    /// probe's 0.69 N at the face) could not be centred at all.
    pub lift_probe: bool,
    /// The probe's gauging force at the following set point and collapsed at the pusher face,
    /// N (station preset).
    pub probe_force_following: f64,
    pub probe_force_at_face: f64,
    /// Plunger extension at the pusher face as the controller believes it, m (calibration;
    /// `--following-gap-error-um` mis-calibrates it for the adaptation experiment).
    pub face_extension: f64,
    /// Following: set point extension, gains.
    pub follow_set_point: f64,
    pub follow_kp: f64,
    pub follow_ki: f64,
    /// Slide velocity while searching for the part, m/s.
    pub search_velocity: f64,
    /// Clearance between the pusher and the largest possible surface after the approach (the
    /// ready position), m (station preset `slide.ready_clearance_mm`).
    pub approach_clearance: f64,
    /// Clearance between the fully extended probe tip and the largest possible surface where
    /// the slide parks between parts, m (station preset `slide.loading_clearance_mm`).
    pub loading_clearance: f64,
    pub spindle_safety_factor: f64,
    /// The table turns no faster than lets the surface move at this fraction of the slide's
    /// top speed along the probe line (offset times table rate).
    pub follow_reach: f64,
    /// A heavy part's fine regime starts below this offset, m: its fine pushes (`fine_velocity`)
    /// and its quantum endgame.
    pub fine_below: f64,
    /// Pushes from offsets below this are made with the table standing still at the push
    /// angle, m (`None`: always on the turning table). On a turning table a push's direction is
    /// the table's angle at the breakaway, whose moment is uncertain by some milliseconds: at 20
    /// rpm the 70 kg ring's 90 um quanta went 1-8 deg off their aim and landed 3-14 um from the
    /// centre; standing still, the direction is the encoder's angle (89.8-89.9 um within 0.5
    /// deg). The heavy family's fine regime.
    pub still_table_below: Option<f64>,
    /// Below `fine_below` push at this velocity, m/s (`None`: the energy balance). A heavy
    /// part pushed slowly moves in stick-slip quanta of its breakaway jump; above the
    /// stick-slip velocity (friction drop over sqrt(k m), ~80-160 mm/min for 18.9 kg with the
    /// slide's compliance) and below contact loss (~250 mm/min) it slides with the pusher and
    /// the move follows the travel.
    pub fine_velocity: Option<f64>,
    pub spindle_min_speed: f64,
    pub spindle_max_speed: f64,
    /// Force the spindle to this speed, rad/s (fault-injection: above the centrifugal limit).
    pub spindle_override: Option<f64>,
    pub moves: MoveParams,
    /// Coefficient of restitution for the energy balance (thesis: 0.85).
    pub restitution: f64,
    /// Push velocity cap, m/s (thesis: 5000 mm/min).
    pub max_push_velocity: f64,
    /// Replace the energy balance by a constant push velocity, m/s.
    pub fixed_velocity: Option<f64>,
    pub adaptation: bool,
    pub adaptation_config: AdaptationConfig,
    /// Free-sliding compensation (thesis ch. 5): shorten and slow pushes by the free slide the
    /// planner's reaction model predicts.
    pub compensation: bool,
    /// Stiction-resonance shaping (thesis ch. 5): above `bandstop_min_mass` the controlled move
    /// is streamed through a 3rd-order Butterworth bandstop around the resonance the planner's
    /// reaction model predicts (width ratio 4), starting at the part, the filter's lag in the
    /// lead angle. Played plain: quantum pushes (one breakaway jump, nothing to smooth), pushes
    /// slower than the model's contact loss (no resonance to take out) and profiles the slide
    /// cannot follow. On by default (`--no-bandstop` turns it off): on part 4 it cuts overshoots
    /// by a third and the median by 1.5-4 s, and with the endgame's robust quantum and the
    /// second revolution at the limit every one of 400 part-4 cycles (seeds 1-4, alone and in
    /// the 4-part batch) centres with it (docs/cycle.md, "Making the endgame sure").
    pub bandstop: bool,
    pub bandstop_min_mass: f64,
    /// The planner's reaction model of the part (nominal values, not the truth).
    pub reaction: ReactionParams,
    /// The slide's carriage and position loop as the station preset gives them (mass,
    /// stiffness bandwidth, servo rate). The friction estimate's model pushes with this
    /// compliant pusher; compensation keeps the rigid pusher of `reaction` (docs/planning.md,
    /// "The servo-compliant pusher", has the batches behind that choice).
    pub slide_loop: Option<ServoSlide>,
    pub compensation_config: CompensationConfig,
    /// Live friction estimation (thesis ch. 6): after each judged push, estimate mu_s from
    /// its peak force and free slide and plan the next pushes with it. On by default
    /// (`--no-friction-estimation`): at nominal friction it changes no light part's cycle and
    /// loses none of part 4's; 40 % below nominal it is what centres part 4 (docs/cycle.md).
    pub friction_estimation: bool,
    /// Use the sampled peak force in the estimate (the free slide is always used). The peak
    /// of a fast push is an impact a few ms long: a 100 Hz servo samples it at random.
    pub friction_from_force: bool,
    /// Only pushes asking for at least this move teach the estimate, m: short ones slide too
    /// little (and heavy parts' short pushes move by breakaway quanta the model lacks).
    pub friction_min_move: f64,
    /// The running estimate is held within this factor of the nominal mu_s.
    pub friction_max_factor: f64,
    /// A running estimate within this fraction of the nominal mu_s plans with the nominal
    /// (the per-push estimates scatter by about that much on the twin, docs/planning.md).
    pub friction_dead_band: f64,
    /// While a planned push waits for its start angle the window keeps filling: each fresher
    /// valid model may end the cycle centred or re-plan the (plain) push from the longer arc.
    /// On for every part. Light parts: 4-part 50-cycle batches, seeds 1-3, medians 0.1-2.2 s
    /// lower, 0.3-1.4 fewer pushes. The heavy family had it off (it cost part 4 3.4-6.8 s of
    /// median on the code of that time); on the present code it pays there too, and it is what
    /// keeps a push decided on the first short arc after the last one from being played as
    /// planned: part 4's 32 deg model 7 deg off in direction brought the contact into the
    /// jump-in's pause, an `unplanned_contact` (1000 cycles, `--seed 7000 --start-parked`: 999 ok
    /// -> 1000 ok, median 21.1 -> 20.3 s, 6.17 -> 5.85 pushes; docs/cycle.md).
    pub replan_while_waiting: bool,
    /// Table turn between those decisions, rad.
    pub replan_every: f64,
    /// Aim a push on the turning table where the planar model of the part on it says its move
    /// will point at the axis (`planning::table_slide`), not only by the lead angle. Off by
    /// default: with it the moves land closer, but their leftover lies along the probe line,
    /// where the next push's angle tends to come round before its model is made, and the push
    /// waits a turn (1000 cycles of part 1 parked: median 7.3 -> 8.1 s, 3.70 -> 3.80 pushes;
    /// docs/cycle.md, "The push's timing on the turning table").
    #[serde(default)]
    pub aim_by_turning_model: bool,
    /// Wait after a push before collecting data again, s (the part may still slide).
    pub settle: f64,
    /// Contact force that counts as a collision, N.
    pub collision_force: f64,
    /// Force seen while no push is planned that counts as unplanned contact, N.
    pub unplanned_contact_force: f64,
    /// The cycle gives up after this, s.
    pub timeout: f64,
    /// Hard limit on pushes per cycle.
    pub max_pushes: usize,
    /// Fault injection: E-stop when this push (1-based) starts its controlled move.
    pub estop_on_push: Option<usize>,
    /// The smallest move a push that breaks the part loose makes, m, if it exceeds the
    /// tolerance (heavy parts: the contact stores F_s / k before breakaway and the part jumps
    /// when friction drops to kinetic). Offsets below it cannot be pushed to the centre
    /// directly; the cycle overshoots on purpose to an offset it can push from. Learnt up from
    /// the jumps it sees. `None`: every move size is reachable (light parts).
    pub min_move: Option<f64>,
    /// The deliberate overshoot leaves the part this many `min_move`s past the centre.
    pub detour_factor: f64,
    /// Heavy parts' endgame by breakaway quanta (`None`: detours instead).
    pub quantum: Option<QuantumPush>,
}

/// A slow push into a heavy part moves it in stick-slip quanta, and over a wide range of
/// travel past contact exactly one quantum (the twin's 18.9 kg part: 35-36 um for 32-50 um of
/// travel at 30 mm/min). The cycle learns the quantum and finishes with at most two such
/// pushes: one aimed off the centre so the part lands one quantum from it, one at the centre.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct QuantumPush {
    /// Push velocity, m/s.
    pub velocity: f64,
    /// Travel past first contact, m (inside the one-quantum plateau), at the nominal friction.
    pub travel: f64,
    /// The plateau's middle lies this many quanta past the breakaway compression F_s / k (the
    /// planner model's design: 0.6-0.8 over the design range); the endgame places its travel
    /// there with the breakaway force and the quantum it measures.
    pub past_breakaway: f64,
    /// The contact stiffness the breakaway compression is F_s over, N/m.
    pub contact_stiffness: f64,
    /// First guess of the quantum, m, until one is seen.
    pub initial: f64,
    /// A quantum push from an estimate less than this above the tolerance waits for a full
    /// revolution's model, m: the push throws the part a quantum out and costs at least two
    /// more pushes, while the half-turn model of a rough heavy part is off the truth by up to
    /// about 0.9 um, so the part may well be centred already.
    pub confirm_margin: f64,
}

/// Following and push gains of a part family (issue 5's gain schedule).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// Following PI gains, 1/s and 1/s^2.
    pub follow_kp: f64,
    pub follow_ki: f64,
    /// Energy-balance restitution (eq. 5.25).
    pub restitution: f64,
    /// Fine-push velocity, m/s (`None`: the energy balance at every offset).
    pub fine_velocity: Option<f64>,
}

/// How a part moves under the station's pusher, from its nominal mass and friction and the
/// station's contact and slide (the planner's own reaction model, never the twin's truth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartPhysics {
    /// Breakaway and kinetic friction forces, N.
    pub breakaway_force: f64,
    pub kinetic_force: f64,
    /// The pusher's slow one-quantum push, if the part moves in breakaway quanta: the heavy
    /// family. A part that slides with a slow pusher (the model shows no plateau of moves
    /// against travel: up to about 6 kg on the thesis's station) is the light family.
    pub quantum: Option<QuantumDesign>,
    /// Slowest push velocity at which the part slides with the pusher instead of sticking and
    /// slipping, (F_s - F_k) / sqrt(k m), and the fastest before it loses contact,
    /// sqrt(F_k^2 - (F_s - F_k)^2) / sqrt(k m), m/s (SEED-NOTES section 9; k the contact).
    pub stick_slip_velocity: f64,
    pub contact_loss_velocity: f64,
}

/// The slow push that finds a heavy part's quanta, m/s (30 mm/min: the twin's 18.9 kg part moves
/// by one quantum over 32-50 um of travel at it, docs/cycle.md).
pub const QUANTUM_VELOCITY: f64 = 0.5e-3;

impl PartPhysics {
    /// The part on the planner's model of the slide (`model`, nominal friction).
    pub fn of(model: &ReactionParams, decel: f64) -> Result<PartPhysics, String> {
        let quantum = design(model, QUANTUM_VELOCITY, decel).map_err(|e| e.to_string())?;
        let (fs, fk) = (model.static_force(), model.kinetic_force());
        let root = (model.stiffness * model.mass).sqrt();
        Ok(PartPhysics {
            breakaway_force: fs,
            kinetic_force: fk,
            quantum,
            stick_slip_velocity: (fs - fk) / root,
            contact_loss_velocity: (fk * fk - (fs - fk) * (fs - fk)).max(0.0).sqrt() / root,
        })
    }

    pub fn heavy(&self) -> bool {
        self.quantum.is_some()
    }

    /// A heavy part's fine push: between sticking and contact loss, at their geometric mean
    /// (the part slides with the pusher, and the move follows the travel).
    pub fn fine_velocity(&self) -> Option<f64> {
        self.heavy().then(|| (self.stick_slip_velocity * self.contact_loss_velocity).sqrt())
    }
}

impl Gains {
    /// The schedule for a part that names no gains: every part follows with the values tuned in
    /// issue 4; heavy parts (the physics' family) add the slow fine push.
    pub fn for_physics(physics: &PartPhysics) -> Gains {
        Gains { follow_kp: 30.0, follow_ki: 200.0, restitution: 0.85, fine_velocity: physics.fine_velocity() }
    }

    /// The part's own `[gains]` keys over the schedule.
    pub fn for_part(part: &PartPreset, physics: &PartPhysics) -> Gains {
        let mut g = Gains::for_physics(physics);
        if let Some(p) = &part.gains {
            g.follow_kp = p.follow_kp_per_s.unwrap_or(g.follow_kp);
            g.follow_ki = p.follow_ki_per_s2.unwrap_or(g.follow_ki);
            g.restitution = p.push_restitution.unwrap_or(g.restitution);
            if let Some(v) = p.fine_push_velocity_mm_per_min {
                g.fine_velocity = (v > 0.0).then_some(v / 6e4);
            }
        }
        g
    }
}

impl CycleConfig {
    /// Defaults for a part on a station, from their presets.
    pub fn new(station: &StationPreset, part: &PartPreset) -> Self {
        let rpm = TAU / 60.0;
        let stroke = station.probe.stroke_mm * 1e-3;
        let mu = 0.15;
        let kinetic = 0.75 * mu * part.mass_kg * ringcenter_core::planning::G;
        let lift_probe = station.probe.lift_off_ms > 0.0 && kinetic < 2.0 * station.probe.force_at_face_n();
        let reaction = ReactionParams {
            mass: part.mass_kg,
            mu_static: mu,
            mu_kinetic: 0.75 * mu,
            // The preset default (0.1 N s/mm per 18.9 kg), not the part's true value.
            viscous: PartPreset::default_viscous_n_s_per_m(part.mass_kg),
            stiffness: station.pusher.stiffness_n_per_mm * 1e3,
            damping: station.pusher.damping_n_s_per_mm * 1e3,
            // The probe, collapsed to the pusher face, presses on the part with nearly its
            // full gauging force while the part slides free after a push, unless it is lifted.
            bias_force: if lift_probe { 0.0 } else { station.probe.force_at_face_n() },
            slide: None,
        };
        let slide_loop = ServoSlide::triple_pole(station.slide.moving_mass_kg, station.slide.stiffness_bandwidth_hz, station.slide.servo_rate_hz).ok();
        // How the part moves under a slow push on the station's slide (the probe's small force
        // left out: it does not decide whether the part moves in quanta). A model the presets
        // validated cannot fail; if it did, the part is treated as light.
        let physics_model = ReactionParams { slide: slide_loop, bias_force: 0.0, ..reaction };
        let decel = station.slide.max_accel_mm_per_s2 * 1e-3;
        let physics = PartPhysics::of(&physics_model, decel).unwrap_or(PartPhysics {
            breakaway_force: physics_model.static_force(),
            kinetic_force: physics_model.kinetic_force(),
            quantum: None,
            stick_slip_velocity: 0.0,
            contact_loss_velocity: 0.0,
        });
        let heavy = physics.heavy();
        let gains = Gains::for_part(part, &physics);
        // Centred within this, m (the station's 2.5 um).
        let tolerance = 2.5e-6;
        // The 1-D jump after breakaway under a still pusher: 2 (F_s - F_k) / k; the twin's
        // compliant slide and the turning table make it about twice that, and that twice is
        // what must exceed the tolerance (it asked the single jump to, so 2-4 kg parts, whose
        // true jumps reach 5-12 um at high friction, had no detour).
        let min_move = {
            let k = station.pusher.stiffness_n_per_mm * 1e3;
            let jump = 2.0 * (mu - 0.75 * mu) * part.mass_kg * 9.80665 / k;
            (2.0 * jump > tolerance).then_some(2.0 * jump)
        };
        let mut estimator = EstimatorConfig::default();
        estimator.probe_line.offset = station.probe.line_offset_mm * 1e-3;
        estimator.capacity = 16384;
        CycleConfig {
            servo_rate: 100.0,
            roller_radius: if station.probe.bridging { station.probe.roller_radius_mm * 1e-3 } else { 0.0 },
            model_every: 5f64.to_radians(),
            comm_rate: 10.0,
            tolerance,
            method: Method::Taubin,
            estimator,
            validity: Validity { band: Band::Covariance, ..Validity::default() },
            max_uncertainty_fraction: 0.5,
            probe_noise: station.probe.noise_um * 1e-6,
            probe_resolution: station.probe.resolution_nm * 1e-9,
            force_noise: station.force_sensor.noise_n,
            // The ADC spans -range..range.
            force_resolution: 2.0 * station.force_sensor.range_n / 2f64.powi(station.force_sensor.adc_bits as i32),
            full_revolution_below: 30e-6,
            learn_form: true,
            corrected_min_arc: std::f64::consts::PI,
            // The centre of a partial turn at the radius a full turn measured: the windows
            // after a push are valid on a quarter turn instead of a half where the form is
            // known (docs/cycle.md, "The centre at a known radius").
            known_radius_fit: true,
            form_turn_before_first_push: heavy,
            safety_gap_min: 20e-6,
            part_radius: part.radius_m(),
            part_mass: part.mass_kg,
            mu_static: mu,
            mu_kinetic: 0.75 * mu,
            max_offset: 25e-3,
            runaway_growth: 1e-3,
            lift_probe,
            probe_force_following: station.probe.gauging_force_n(0.8 * station.probe.stroke_mm),
            probe_force_at_face: station.probe.force_at_face_n(),
            face_extension: station.probe.face_extension_mm * 1e-3,
            // 20 mm out on the 25 mm stroke: 0.14 N of the gauge's 0.7 N. The gauging force
            // presses the part into its presliding range (F / F_s x 3 um) along the probe
            // line, which turns under the table; at mid-stroke's 0.35 N that deflection (0.9
            // um on part 1) pushed the last micrometre-scale pushes sideways (light parts'
            // angular error below 1 mm 16-29 deg, 5.3-6.2 pushes; at 20 mm 3-4 deg and
            // 4.5-5.4 pushes, 50-cycle batches, seeds 1 and 2). 5 mm of headroom still
            // follows a receding surface; at 22.5 mm the follower loses it more often.
            follow_set_point: 0.8 * stroke,
            follow_kp: gains.follow_kp,
            follow_ki: gains.follow_ki,
            search_velocity: 20e-3,
            approach_clearance: station.slide.ready_clearance_mm * 1e-3,
            loading_clearance: station.slide.loading_clearance_mm * 1e-3,
            spindle_safety_factor: 2.0,
            follow_reach: 0.7,
            // A heavy part's fine regime: its last few quanta (five, or the 150 um the 18.9 kg
            // part's were tuned on, whichever is more).
            fine_below: physics.quantum.map_or(150e-6, |q| (5.0 * q.quantum).max(150e-6)),
            still_table_below: physics.quantum.map(|q| (5.0 * q.quantum).max(150e-6)),
            fine_velocity: gains.fine_velocity,
            spindle_min_speed: 5.0 * rpm,
            spindle_max_speed: station.spindle.max_speed_rpm * rpm,
            spindle_override: None,
            moves: MoveParams { aim_fraction: 0.25, ..MoveParams::THESIS },
            restitution: gains.restitution,
            // The thesis caps the energy balance at 5000 mm/min, its jump-in's speed, and
            // splits a longer move; each push is bound to a turn, so a split costs one. A part
            // every move size of which is reachable (no smallest move beyond the tolerance: up
            // to about 2 kg here) pushes up to the slide's own speed, one push making about
            // twice the move (light medians -0.8 s, docs/cycle.md). Heavier parts keep the
            // thesis's cap: the heavy family's long pushes land less well at speed (the 70 kg
            // ring and the bar slower) and one stopped mid-push slides farther past the axis;
            // the 2-6 kg class was no better for it (297 of 300 ok either way) and one of its
            // regression cycles reached the stalled endgame with it (sweep part 5114).
            max_push_velocity: if min_move.is_some() { 5.0 / 60.0 } else { station.slide.max_velocity_mm_per_s * 1e-3 },
            fixed_velocity: None,
            adaptation: true,
            // Long pushes learn the part's response (actual over asked move, log-averaged with
            // weight 0.5): the planner's model of a fast push is far off for heavy parts (a 60 kg
            // ring at mu_s 0.10 moved twice as far as asked, and the live friction estimate read
            // 0.16-0.21 for it); with it that ring went from 26 to 30 of 30 cycles ok, at 1-2 s
            // more median on the other heavy parts (docs/cycle.md).
            // Pushes asked more than 30 um may take the running offset P down only to zero: a
            // light part's push of 40-60 um, at 190-250 mm/min, slides past its aim by the
            // breakaway jump the planner's model lacks (1.5-7.5 um), an error of its speed and
            // not a constant offset, and the negative P it taught made the 3 um push after it
            // stop short and stall (docs/cycle.md, "A push's overshoot no longer shortens the
            // smallest pushes").
            adaptation_config: AdaptationConfig {
                max_abs: 200e-6,
                learn_below: 300e-6,
                shorten_below: 30e-6,
                max_step_fraction: 0.5,
                response_gain: 0.5,
                ..AdaptationConfig::THESIS
            },
            compensation: true,
            bandstop: true,
            bandstop_min_mass: 15.0,
            compensation_config: CompensationConfig {
                // Past first contact the pusher must compress the contact and the presliding
                // spring (a few um) before the part breaks loose.
                min_contact_travel: Some(2.0 * mu * part.mass_kg * 9.80665 / (station.pusher.stiffness_n_per_mm * 1e3) + 6e-6),
                min_velocity: 0.5e-3,
                max_free_slide_fraction: 0.1,
                ..CompensationConfig::ON
            },
            // With the servo-compliant model, the turning table and the dead band it loses no
            // cycle at nominal friction in the 4-part batches and rescues part 4 at -40 %
            // (docs/planning.md, docs/cycle.md).
            friction_estimation: true,
            friction_from_force: false,
            friction_min_move: 300e-6,
            friction_max_factor: 2.0,
            friction_dead_band: 0.15,
            reaction,
            slide_loop,
            replan_while_waiting: true,
            replan_every: 30f64.to_radians(),
            aim_by_turning_model: false,
            settle: 0.2,
            collision_force: 2000.0,
            unplanned_contact_force: 20.0,
            timeout: 60.0,
            max_pushes: 60,
            estop_on_push: None,
            min_move,
            detour_factor: 1.5,
            // The one-quantum push of the planner's model: its plateau's middle and its quantum as
            // the first guess (the model's quanta run 10-15 % short of the twin's, well inside
            // the sightings' window).
            quantum: physics.quantum.map(|q| QuantumPush {
                velocity: QUANTUM_VELOCITY,
                travel: q.travel,
                past_breakaway: (q.travel - physics.breakaway_force / reaction.stiffness) / q.quantum,
                contact_stiffness: reaction.stiffness,
                initial: q.quantum,
                confirm_margin: 1.0e-6,
            }),
        }
    }

    /// Can this station centre this part at all? Refused before any motion, with what the part
    /// and the station give and what would make it work (issue 11: the design range's light
    /// end, thesis ch. 3: "the minimum weight part able to be centered is 0.5 kg" for a 0.7 N
    /// gauge at mu_s 0.15).
    pub fn feasibility(&self, info: &StationInfo) -> Result<(), String> {
        let mg = self.part_mass * ringcenter_core::planning::G;
        let (fs, fk) = (self.mu_static * mg, self.mu_kinetic * mg);
        // Measuring: the plunger at its following extension must not move the part; half its
        // nominal breakaway leaves room for a friction a third below the nominal.
        if self.probe_force_following >= 0.5 * fs {
            return Err(format!(
                "the part ({} kg) cannot be measured on this station: the probe's {:.2} N gauging force at its following extension is {:.0} % of the part's nominal breakaway force {fs:.2} N (mu_s {}), and would move it; a gauge of at most {:.2} N there (or a heavier part) would do",
                self.part_mass,
                self.probe_force_following,
                100.0 * self.probe_force_following / fs,
                self.mu_static,
                0.5 * fs
            ));
        }
        // Pushing: collapsed at the pusher face the plunger keeps pressing while the part
        // slides free; a part whose kinetic friction it overcomes never stops.
        if !self.lift_probe && self.probe_force_at_face >= fk {
            return Err(format!(
                "the part ({} kg) cannot be centred on this station: its nominal kinetic friction {fk:.2} N (mu_k {:.3}) is below the probe's {:.2} N at the pusher face, which would drive it on after every push; a probe lift-off ([probe] lift_off_ms in the station preset) or a gauge of at most {:.2} N collapsed would make it work",
                self.part_mass, self.mu_kinetic, self.probe_force_at_face, fk
            ));
        }
        // Loading: the slide must park with the probe clear of the largest part with its offset.
        let park = self.park_position(info);
        if park > info.slide_max_position {
            return Err(format!(
                "the part (OD {:.1} mm) does not fit the station: loading needs the slide parked at {:.1} mm (radius, {:.0} mm of loading offset, the probe's {:.1} mm reach past the pusher and {:.0} mm loading clearance) and it travels to {:.1} mm",
                2e3 * self.part_radius,
                park * 1e3,
                self.max_offset * 1e3,
                (info.probe_stroke - self.face_extension) * 1e3,
                self.loading_clearance * 1e3,
                info.slide_max_position * 1e3
            ));
        }
        if self.part_radius <= self.max_offset {
            return Err(format!(
                "the part (OD {:.1} mm) is too small for this station's loading offset of up to {:.0} mm: a part off by that much would not cover the spindle axis",
                2e3 * self.part_radius,
                self.max_offset * 1e3
            ));
        }
        Ok(())
    }

    /// Where the approach ends, m (world x of the pusher face): the ready clearance outside the
    /// largest surface a loaded part can present.
    pub fn ready_position(&self) -> f64 {
        self.part_radius + self.max_offset + self.approach_clearance
    }

    /// Where the slide parks between parts, m: the fully extended probe tip the loading
    /// clearance outside that surface. A cycle retracts here, and the next part's approach
    /// starts here (the station's home is only where the slide rests at start-up).
    pub fn park_position(&self, info: &StationInfo) -> f64 {
        self.part_radius + self.max_offset + (info.probe_stroke - self.face_extension) + self.loading_clearance
    }

    /// The model the friction estimate inverts: the nominal part on the slide's loop.
    pub fn estimation_model(&self) -> ReactionParams {
        ReactionParams { slide: self.slide_loop, ..self.reaction }
    }

    pub fn servo_period(&self) -> f64 {
        1.0 / self.servo_rate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn part(mass_kg: f64) -> PartPreset {
        PartPreset::parse(&format!("mass_kg = {mass_kg}\nouter_diameter_mm = 179\nmu_static = 0.14\n"), "test").unwrap()
    }

    #[test]
    fn the_heavy_family_is_the_parts_that_move_in_quanta() {
        let station = ringcenter_presets::load_station("thesis-prototype").unwrap();
        // The thesis's light rings slide with a slow pusher; its 18.9 kg ring and the 70 kg end
        // of the design range move by breakaway quanta, larger for the heavier part.
        let light = CycleConfig::new(&station, &part(0.77));
        assert!(light.quantum.is_none() && light.fine_velocity.is_none() && !light.form_turn_before_first_push);
        let heavy = CycleConfig::new(&station, &part(18.9));
        let heavier = CycleConfig::new(&station, &part(70.0));
        let (q, qq) = (heavy.quantum.unwrap(), heavier.quantum.unwrap());
        assert!(q.initial > 2.5e-6 && qq.initial > 2.0 * q.initial, "{q:?} {qq:?}");
        // Its travel lies past the breakaway compression F_s / k of the nominal friction.
        assert!(q.travel > 0.15 * 18.9 * 9.80665 / 1.2e6);
        // The fine push lies between sticking and contact loss (about 80-250 mm/min for 18.9 kg).
        let v = heavy.fine_velocity.unwrap() * 6e4;
        assert!(v > 80.0 && v < 250.0, "{v} mm/min");
        assert!(heavy.still_table_below.is_some() && light.still_table_below.is_none());
        assert!(heavy.form_turn_before_first_push && heavier.form_turn_before_first_push);
    }

    #[test]
    fn gains_come_from_the_part_or_its_physics() {
        let text = "mass_kg = 18.9\nouter_diameter_mm = 179\nmu_static = 0.14\n[gains]\nfollow_kp_per_s = 40\nfine_push_velocity_mm_per_min = 0\n";
        let part = PartPreset::parse(text, "test").unwrap();
        let station = ringcenter_presets::load_station("thesis-prototype").unwrap();
        let g = CycleConfig::new(&station, &part);
        let g = Gains { follow_kp: g.follow_kp, follow_ki: g.follow_ki, restitution: g.restitution, fine_velocity: g.fine_velocity };
        assert_eq!((g.follow_kp, g.follow_ki, g.fine_velocity), (40.0, 200.0, None));
        let bad = "mass_kg = 1\nouter_diameter_mm = 100\nmu_static = 0.14\n[gains]\npush_restitution = 1.5\n";
        let e = PartPreset::parse(bad, "bad.toml").unwrap_err().to_string();
        assert!(e.contains("gains.push_restitution") && e.contains("line 5"), "{e}");
    }
}
