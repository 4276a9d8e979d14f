//! The Q-DAS ASCII transfer format (AQDEF), in one DFQ file: the description part (K1xxx part
//! fields, K2xxx characteristic fields) and the values (K0xxx) with their K-keys, as the bearing
//! plants' SPC systems (qs-STAT, procella, and what reads AQDEF) import them. Each line is a
//! K-key, a `/n` index where the field belongs to part or characteristic n, a space and the
//! value; lines end in CR LF; text is ASCII. The fields written, as the format defines them:
//!
//! | key | meaning | here |
//! | --- | --- | --- |
//! | K0100 | total number of characteristics in the file | 5 per part block |
//! | K1001 | part number | the part preset's name |
//! | K1002 | part description | the preset's description (else its name) |
//! | K1082 | machine description | the station preset's name |
//! | K2001 | characteristic number | `final_eccentricity`, `ront_lsc`, `mmc_radius`, `cycle_time`, `push_count` |
//! | K2002 | characteristic description | what it is, in words |
//! | K2004 | characteristic type | 0, variable |
//! | K2022 | decimal places | 5, 5, 4, 2, 0 |
//! | K2101 | nominal value | where there is one |
//! | K2110 / K2111 | lower / upper specification limit | where there is one |
//! | K2120 | type of the lower limit | 3, natural boundary (a value cannot be below it) |
//! | K2142 | unit, as text | mm, s (none for the push count) |
//! | K0001 | value | one per cycle and characteristic |
//! | K0002 | attribute | 0 valid; 129 invalid, shown but left out of statistics (a faulted cycle's figure); 255 placeholder (no value: no final revolution, say) |
//! | K0004 | date and time | the cycle's end, DD.MM.YYYY/HH:MM:SS, in UTC |
//! | K0009 | text | the cycle's id, to trace a value back to its record |
//! | K0014 | part identification | the part's serial, when given |
//!
//! Cycles are grouped into part blocks by station, part and the limits (tolerance, timeout,
//! push limit): a part whose limits changed between cycles is a second block, as a second test
//! plan would be. Characteristic indices run on through the file.

use super::{characteristics, value_is_valid, CHARACTERISTICS};
use crate::store::CycleRow;
use crate::utc;
use std::collections::HashMap;

const EOL: &str = "\r\n";

/// Text fit for one field: ASCII only (anything else as `?`), no line breaks, at most `max`
/// characters (the format's field lengths).
fn text(s: &str, max: usize) -> String {
    s.chars().map(|c| if c.is_ascii() && !c.is_ascii_control() { c } else { '?' }).take(max).collect()
}

fn number(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    // "-0.00000" reads as a negative zero to some importers.
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// The DFQ text of `rows` (oldest first); `descriptions` maps a part preset's hash to its
/// description ([`crate::Store::part_descriptions`]).
pub fn dfq(rows: &[CycleRow], descriptions: &HashMap<String, String>) -> String {
    // Part blocks in the order their first cycle appears.
    let key = |r: &CycleRow| (r.station.clone(), r.part.clone(), r.tolerance.to_bits(), r.timeout.to_bits(), r.max_pushes);
    let mut blocks: Vec<(_, Vec<&CycleRow>)> = Vec::new();
    for r in rows {
        match blocks.iter_mut().find(|(k, _)| *k == key(r)) {
            Some((_, members)) => members.push(r),
            None => blocks.push((key(r), vec![r])),
        }
    }
    let mut out = String::new();
    let mut line = |s: String| {
        out.push_str(&s);
        out.push_str(EOL);
    };
    line(format!("K0100 {}", CHARACTERISTICS * blocks.len()));
    let mut first_char = 1;
    for (p, (_, members)) in blocks.iter().enumerate() {
        let part = p + 1;
        let head = members[0];
        line(format!("K1001/{part} {}", text(&head.part, 30)));
        let description = descriptions.get(&head.part_preset).filter(|d| !d.trim().is_empty()).unwrap_or(&head.part);
        line(format!("K1002/{part} {}", text(description, 80)));
        line(format!("K1082/{part} {}", text(&head.station, 40)));
        for (j, c) in characteristics(head).iter().enumerate() {
            let n = first_char + j;
            line(format!("K2001/{n} {}", text(c.id, 20)));
            line(format!("K2002/{n} {}", text(c.description, 80)));
            line(format!("K2004/{n} 0"));
            line(format!("K2022/{n} {}", c.decimals));
            if let Some(v) = c.nominal {
                line(format!("K2101/{n} {}", number(v, c.decimals)));
            }
            if let Some(v) = c.lower {
                line(format!("K2110/{n} {}", number(v, c.decimals)));
                if c.lower_is_natural {
                    line(format!("K2120/{n} 3"));
                }
            }
            if let Some(v) = c.upper {
                line(format!("K2111/{n} {}", number(v, c.decimals)));
            }
            if !c.unit.is_empty() {
                line(format!("K2142/{n} {}", c.unit));
            }
        }
        for r in members {
            let when = utc::parse(&r.ended_utc, "the cycle's end").map(utc::format_qdas).unwrap_or_default();
            for (j, c) in characteristics(r).iter().enumerate() {
                let n = first_char + j;
                let (value, attribute) = match c.value {
                    None => ("0".to_string(), 255),
                    Some(v) => (number(v, c.decimals), if value_is_valid(r, c) { 0 } else { 129 }),
                };
                line(format!("K0001/{n} {value}"));
                line(format!("K0002/{n} {attribute}"));
                line(format!("K0004/{n} {when}"));
                line(format!("K0009/{n} {}", text(&r.id, 255)));
                if let Some(s) = &r.serial {
                    line(format!("K0014/{n} {}", text(s, 40)));
                }
            }
        }
        first_char += CHARACTERISTICS;
    }
    out
}
