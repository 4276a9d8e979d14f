//! Exports for quality systems: one line per cycle as CSV ([`CycleLine`], the same rows
//! `ringcenter history --csv` lists), results as OPC UA's result-transfer and GMS
//! characteristic objects in JSON ([`json`]), and the Q-DAS ASCII transfer format ([`dfq`]).
//! All three carry the same five characteristics per cycle ([`characteristics`]).

pub mod dfq;
pub mod json;

use crate::store::CycleRow;
use serde::{Deserialize, Serialize};

/// Version of the JSON documents' shape, the CLI's one (`ringcenter_runner::output`).
pub use ringcenter_runner::output::SCHEMA_VERSION;

/// One cycle as a line of a table: units in the names, empty (null) where there is no value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct CycleLine {
    /// The cycle's id (26 characters, sorting as the cycles ended).
    pub id: String,
    /// Station and part preset names.
    pub station: String,
    pub part: String,
    /// The part's serial number, if the line gave one.
    pub serial: Option<String>,
    /// Wall clock at the start and end, UTC (RFC 3339).
    pub started_utc: String,
    pub ended_utc: String,
    /// ok, not_ok or not_decidable; the rule or fault that decided; the fault's name.
    pub verdict: String,
    pub decided_by: String,
    pub fault: Option<String>,
    /// The station's final estimate of the part's offset from the axis and its expanded
    /// uncertainty (k = 2).
    pub final_offset_um: Option<f64>,
    pub final_offset_u_um: Option<f64>,
    /// The first valid model's offset.
    pub initial_offset_um: Option<f64>,
    pub pushes: usize,
    /// Station time to the verdict.
    pub cycle_time_s: f64,
    /// RONt about the least-squares circle and the MMC radius of the final revolution.
    pub ront_um: Option<f64>,
    pub mmc_radius_mm: Option<f64>,
    /// Mean live friction estimate; the adaptation's offset P after the last judged push.
    pub friction_mu_static: Option<f64>,
    pub adaptation_p_um: Option<f64>,
    /// The configuration's tolerance.
    pub tolerance_um: f64,
    /// A cycle on the twin, and its seed.
    pub simulated: bool,
    pub seed: Option<u64>,
    /// The twin's true final offset (simulated cycles).
    pub final_offset_true_um: Option<f64>,
    /// The software that recorded it, and the SHA-256 of its configuration.
    pub software: String,
    pub config_hash: String,
}

impl From<&CycleRow> for CycleLine {
    fn from(r: &CycleRow) -> CycleLine {
        let um = |v: Option<f64>| v.map(|x| x * 1e6);
        CycleLine {
            id: r.id.clone(),
            station: r.station.clone(),
            part: r.part.clone(),
            serial: r.serial.clone(),
            started_utc: r.started_utc.clone(),
            ended_utc: r.ended_utc.clone(),
            verdict: r.verdict.name().to_string(),
            decided_by: r.decided_by.clone(),
            fault: r.fault.clone(),
            final_offset_um: um(r.final_offset),
            final_offset_u_um: um(r.final_offset_u),
            initial_offset_um: um(r.initial_offset),
            pushes: r.pushes,
            cycle_time_s: r.cycle_time,
            ront_um: um(r.ront),
            mmc_radius_mm: r.mmc_radius.map(|m| m * 1e3),
            friction_mu_static: r.friction,
            adaptation_p_um: um(r.adaptation_p),
            tolerance_um: r.tolerance * 1e6,
            simulated: r.simulated,
            seed: r.seed,
            final_offset_true_um: um(r.final_offset_true),
            software: r.software.clone(),
            config_hash: r.config_hash.clone(),
        }
    }
}

/// Write `rows` as CSV with a header (the [`CycleLine`] field names).
pub fn csv(rows: &[CycleRow], out: impl std::io::Write) -> Result<(), String> {
    let mut w = csv::Writer::from_writer(out);
    for r in rows {
        w.serialize(CycleLine::from(r)).map_err(|e| format!("cannot write CSV: {e}"))?;
    }
    if rows.is_empty() {
        // The header alone, so an empty export still says what its columns would be.
        w.write_record(CycleLine::HEADER).map_err(|e| format!("cannot write CSV: {e}"))?;
    }
    w.flush().map_err(|e| format!("cannot write CSV: {e}"))
}

impl CycleLine {
    pub const HEADER: [&'static str; 24] = [
        "id",
        "station",
        "part",
        "serial",
        "started_utc",
        "ended_utc",
        "verdict",
        "decided_by",
        "fault",
        "final_offset_um",
        "final_offset_u_um",
        "initial_offset_um",
        "pushes",
        "cycle_time_s",
        "ront_um",
        "mmc_radius_mm",
        "friction_mu_static",
        "adaptation_p_um",
        "tolerance_um",
        "simulated",
        "seed",
        "final_offset_true_um",
        "software",
        "config_hash",
    ];
}

/// A characteristic a quality system charts, for one cycle: the figure and its specification.
#[derive(Debug, Clone, PartialEq)]
pub struct Characteristic {
    /// Short identifier (Q-DAS K2001, OPC UA CharacteristicIdentifier).
    pub id: &'static str,
    /// What it is, in at most 80 characters (Q-DAS K2002).
    pub description: &'static str,
    /// Unit of the value and limits (Q-DAS K2142; mm, s, or empty for a count).
    pub unit: &'static str,
    /// Decimal places worth showing (Q-DAS K2022).
    pub decimals: usize,
    pub nominal: Option<f64>,
    /// The lower limit, and whether it is a natural boundary (a value that cannot be below
    /// it, like 0 for an eccentricity) rather than a specification limit.
    pub lower: Option<f64>,
    pub lower_is_natural: bool,
    pub upper: Option<f64>,
    pub value: Option<f64>,
}

/// Characteristics per cycle.
pub const CHARACTERISTICS: usize = 5;

/// The five characteristics of a cycle, in the unit they are exported in: the final
/// eccentricity (the station's estimate, upper limit the tolerance), RONt about the LSC of the
/// final revolution, the MMC radius about the axis (nominal: the preset's radius), the cycle
/// time to the verdict (upper limit the timeout) and the pushes made (upper limit the cycle's
/// limit). The part's drawing gives RONt's and the MMC's tolerances; the presets do not, so
/// they go without limits.
pub fn characteristics(r: &CycleRow) -> [Characteristic; CHARACTERISTICS] {
    let mm = |v: Option<f64>| v.map(|x| x * 1e3);
    [
        Characteristic {
            id: "final_eccentricity",
            description: "Final eccentricity: part centre to table axis, station estimate",
            unit: "mm",
            decimals: 5,
            nominal: Some(0.0),
            lower: Some(0.0),
            lower_is_natural: true,
            upper: Some(r.tolerance * 1e3),
            value: mm(r.final_offset),
        },
        Characteristic {
            id: "ront_lsc",
            description: "Roundness RONt about the least-squares circle, final revolution (ISO 12181)",
            unit: "mm",
            decimals: 5,
            nominal: Some(0.0),
            lower: Some(0.0),
            lower_is_natural: true,
            upper: None,
            value: mm(r.ront),
        },
        Characteristic {
            id: "mmc_radius",
            description: "MMC: largest radius about the table axis, final revolution",
            unit: "mm",
            decimals: 4,
            nominal: Some(r.part_radius * 1e3),
            lower: None,
            lower_is_natural: false,
            upper: None,
            value: mm(r.mmc_radius),
        },
        Characteristic {
            id: "cycle_time",
            description: "Cycle time to the verdict (station time)",
            unit: "s",
            decimals: 2,
            nominal: None,
            lower: Some(0.0),
            lower_is_natural: true,
            upper: Some(r.timeout),
            value: Some(r.cycle_time),
        },
        Characteristic {
            id: "push_count",
            description: "Pushes made",
            unit: "",
            decimals: 0,
            nominal: None,
            lower: Some(0.0),
            lower_is_natural: true,
            upper: Some(r.max_pushes as f64),
            value: Some(r.pushes as f64),
        },
    ]
}

/// A value of a faulted cycle is kept but marked invalid: the cycle stopped before it was a
/// measurement of the finished part.
pub fn value_is_valid(r: &CycleRow, c: &Characteristic) -> bool {
    c.value.is_some_and(f64::is_finite) && r.fault.is_none()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn characteristics_fit_the_qdas_field_lengths() {
        // K2001 holds 20 characters, K2002 80 (the format's field lengths).
        let r = crate::store::tests_support::row();
        for c in characteristics(&r) {
            assert!(c.id.len() <= 20 && c.description.len() <= 80 && c.description.is_ascii(), "{}", c.id);
        }
        // The header an empty export writes names the fields a line has, in their order.
        let mut csv = Vec::new();
        super::csv(std::slice::from_ref(&r), &mut csv).unwrap();
        let first = String::from_utf8(csv).unwrap().lines().next().unwrap().to_string();
        assert_eq!(first, CycleLine::HEADER.join(","));
    }
}
