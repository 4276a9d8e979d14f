//! Results as JSON in the shape of OPC UA's result transfer (OPC 40001-101, Machinery Result
//! Transfer: `ResultMetaDataType`, `ProcessingTimesDataType`, `ResultEvaluationEnum`) with the
//! characteristics of OPC UA for Geometric Measurement Systems (OPC 40210, GMS:
//! `CharacteristicType` with `ResultValue`, `Nominal`, `LowerToleranceLimit`,
//! `UpperToleranceLimit`, `ResultEvaluation`, `IsValid`), so that an OPC UA server serves these
//! same objects later. Field names are the specifications' where one fits; the few that are
//! ours (`Station`, `Software`, `EngineeringUnits` as text, `Description`) say so in
//! docs/records.md. Enumerations are written by name (`OK`, `NotOK`, `NotDecidable`,
//! `Undefined`: OPC 40001-101 values 1, 2, 3, 0).

use super::{characteristics, value_is_valid, SCHEMA_VERSION};
use crate::store::CycleRow;
use ringcenter_station::policy::verdict::Evaluation;
use serde::{Deserialize, Serialize};

/// OPC 40001-101's ResultEvaluationEnum: Undefined 0, OK 1, NotOK 2, NotDecidable 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
pub enum ResultEvaluation {
    Undefined,
    #[serde(rename = "OK")]
    Ok,
    #[serde(rename = "NotOK")]
    NotOk,
    NotDecidable,
}

impl From<Evaluation> for ResultEvaluation {
    fn from(e: Evaluation) -> ResultEvaluation {
        match e {
            Evaluation::Ok => ResultEvaluation::Ok,
            Evaluation::NotOk => ResultEvaluation::NotOk,
            Evaluation::NotDecidable => ResultEvaluation::NotDecidable,
        }
    }
}

/// OPC 40001-101's ProcessingTimesDataType (UTC, RFC 3339).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "PascalCase")]
pub struct ProcessingTimes {
    /// The cycle's start and end, wall clock.
    pub start_time: String,
    pub end_time: String,
}

/// OPC 40001-101's ResultMetaDataType, the fields that fit a centering cycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "PascalCase")]
pub struct ResultMetaData {
    /// The cycle's id (system-wide unique).
    pub result_id: String,
    /// The result of a cycle on the digital twin.
    pub is_simulated: bool,
    /// Always false: a cycle's result is whole.
    pub is_partial: bool,
    /// 1 Completed (the cycle reached a verdict), 4 Failed (a fault stopped it).
    pub result_state: i32,
    /// The part's serial number, when the line gave one.
    pub part_id: Option<String>,
    /// The part preset (the part number).
    pub product_id: String,
    /// SHA-256 of the cycle's configuration.
    pub internal_configuration_id: String,
    /// When the result was created: the cycle's end, UTC.
    pub creation_time: String,
    pub processing_times: ProcessingTimes,
    /// The cycle's verdict.
    pub result_evaluation: ResultEvaluation,
    /// The policy rule or the fault that decided the verdict.
    pub result_evaluation_details: String,
    /// Ours: the station preset and the software that recorded the cycle.
    pub station: String,
    /// Ours: the software that recorded the cycle.
    pub software: String,
}

/// OPC 40210's CharacteristicType, as values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "PascalCase")]
pub struct CharacteristicResult {
    /// final_eccentricity, ront_lsc, mmc_radius, cycle_time or push_count.
    pub characteristic_identifier: String,
    /// Ours: what the characteristic is.
    pub description: String,
    /// The value, in `EngineeringUnits`; null without one.
    pub result_value: Option<f64>,
    /// The unit of the value and limits (the AnalogUnitType's EngineeringUnits, as its display
    /// text: mm, s, or empty for a count).
    pub engineering_units: String,
    /// Nominal value and tolerance limits, where there are ones.
    pub nominal: Option<f64>,
    pub lower_tolerance_limit: Option<f64>,
    pub upper_tolerance_limit: Option<f64>,
    /// Against the limits; the final eccentricity carries the cycle's verdict, which weighs its
    /// uncertainty (ISO 14253-1). Undefined without a value or an upper limit.
    pub result_evaluation: ResultEvaluation,
    /// A value of a cycle that reached its verdict without a fault.
    pub is_valid: bool,
}

/// OPC 40001-101's ResultDataType: the meta data and the content.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "PascalCase")]
pub struct CycleResultObject {
    pub result_meta_data: ResultMetaData,
    /// The cycle's five characteristics (docs/records.md).
    pub result_content: Vec<CharacteristicResult>,
}

/// `ringcenter export --format json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct ResultsDocument {
    /// Version of this document's shape (see `ringcenter schema export`).
    pub schema_version: u32,
    /// The software that made the document.
    pub software_version: String,
    /// One result per cycle, oldest first.
    pub results: Vec<CycleResultObject>,
}

pub fn result_object(r: &CycleRow) -> CycleResultObject {
    let content = characteristics(r)
        .iter()
        .map(|c| {
            let evaluation = if c.id == "final_eccentricity" && c.value.is_some() {
                ResultEvaluation::from(r.verdict)
            } else {
                match (c.value, c.upper) {
                    (Some(v), Some(u)) if c.lower.is_none_or(|l| v >= l) && v <= u => ResultEvaluation::Ok,
                    (Some(_), Some(_)) => ResultEvaluation::NotOk,
                    _ => ResultEvaluation::Undefined,
                }
            };
            CharacteristicResult {
                characteristic_identifier: c.id.to_string(),
                description: c.description.to_string(),
                result_value: c.value,
                engineering_units: c.unit.to_string(),
                nominal: c.nominal,
                lower_tolerance_limit: c.lower,
                upper_tolerance_limit: c.upper,
                result_evaluation: evaluation,
                is_valid: value_is_valid(r, c),
            }
        })
        .collect();
    CycleResultObject {
        result_meta_data: ResultMetaData {
            result_id: r.id.clone(),
            is_simulated: r.simulated,
            is_partial: false,
            result_state: if r.fault.is_some() { 4 } else { 1 },
            part_id: r.serial.clone(),
            product_id: r.part.clone(),
            internal_configuration_id: r.config_hash.clone(),
            creation_time: r.ended_utc.clone(),
            processing_times: ProcessingTimes { start_time: r.started_utc.clone(), end_time: r.ended_utc.clone() },
            result_evaluation: ResultEvaluation::from(r.verdict),
            result_evaluation_details: r.decided_by.clone(),
            station: r.station.clone(),
            software: r.software.clone(),
        },
        result_content: content,
    }
}

pub fn document(rows: &[CycleRow]) -> ResultsDocument {
    ResultsDocument {
        schema_version: SCHEMA_VERSION,
        software_version: ringcenter_runner::output::software_version().to_string(),
        results: rows.iter().map(result_object).collect(),
    }
}
