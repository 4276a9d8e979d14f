//! Replay a simulated cycle from its record: the same presets, configuration, seed, placement
//! and injections on the twin, and a comparison of what came out with what was kept, byte for
//! byte. The record keeps the `CycleConfig` itself (CBOR, every f64 exact), not the flags that
//! built it: the flags mean what the software of the day made of them, so a replay by flags on
//! a later version could run another cycle while looking like the same one; the kept
//! configuration runs exactly what ran, and a record whose configuration a later version can no
//! longer read is refused by name instead of replayed differently.

use crate::codec;
use crate::store::StoredCycle;
use ringcenter_runner::run_cycle;

/// What a replay found.
#[derive(Debug, Clone, PartialEq)]
pub struct Replay {
    /// Events recorded and replayed.
    pub recorded_events: usize,
    pub replayed_events: usize,
    /// The replayed event stream's encoding equals the recorded one, byte for byte.
    pub same_events: bool,
    /// The replayed result (verdict, rule, offsets, times, pushes) equals the recorded one, byte
    /// for byte in the same encoding.
    pub same_result: bool,
    /// The first event that differs: its index and the two events in words.
    pub first_difference: Option<(usize, String, String)>,
    /// The software that recorded the cycle, and this one.
    pub recorded_by: String,
    pub replayed_by: String,
    pub verdict: String,
}

impl Replay {
    pub fn identical(&self) -> bool {
        self.same_events && self.same_result
    }
}

/// Run `stored` again on the twin and compare.
pub fn replay(stored: &StoredCycle) -> Result<Replay, String> {
    let (spec, _) = stored.run().ok_or_else(|| format!("cycle {} was recorded on a real station: only simulated cycles can be replayed", stored.row.id))?;
    let out = run_cycle(&spec).map_err(|e| format!("the replay of cycle {} could not start: {e}", stored.row.id))?;
    let events = codec::to_cbor(&out.log)?;
    let same_events = events == stored.events_cbor;
    let same_result = codec::to_cbor(&out.result)? == codec::to_cbor(&stored.result)?;
    let first_difference = if same_events {
        None
    } else {
        let (a, b) = (&stored.log.events, &out.log.events);
        (0..a.len().max(b.len())).find(|&i| a.get(i) != b.get(i)).map(|i| {
            let words = |e: Option<&ringcenter_station::Timed>| e.map_or("(none)".to_string(), |e| format!("{e:?}"));
            (i, words(a.get(i)), words(b.get(i)))
        })
    };
    Ok(Replay {
        recorded_events: stored.log.events.len(),
        replayed_events: out.log.events.len(),
        same_events,
        same_result,
        first_difference,
        recorded_by: stored.row.software.clone(),
        replayed_by: ringcenter_runner::output::software_version().to_string(),
        verdict: out.result.verdict.name().to_string(),
    })
}
