//! `ringcenter replay CYCLE_ID`: run a recorded simulated cycle again on the twin from its
//! record (presets, configuration, seed, placement, injections) and check that it reproduces
//! the recorded event stream and result byte for byte. Exit code 0 when it does, 1 when not.

use super::store_flags::{store_error, DbArg};
use crate::exit::{bad_input, Finished, Outcome};
use crate::out::outln;
use clap::Args;

/// Replay a recorded simulated cycle.
#[derive(Args)]
pub struct ReplayArgs {
    /// The cycle's id, as `ringcenter history` lists it.
    pub id: String,
    #[command(flatten)]
    pub db: DbArg,
}

pub fn run(a: ReplayArgs) -> Outcome {
    let store = a.db.open()?;
    let stored = store.load(&a.id).map_err(store_error)?;
    let r = ringcenter_store::replay::replay(&stored).map_err(bad_input)?;
    if r.recorded_by != r.replayed_by {
        outln!("note: recorded by {}, replayed by {}: a change of software may change the cycle", r.recorded_by, r.replayed_by)?;
    }
    if r.identical() {
        outln!(
            "cycle {} reproduced exactly: {} events and the result (verdict {}) identical to the record, byte for byte",
            stored.row.id,
            r.replayed_events,
            r.verdict
        )?;
        return Ok(Finished::Good);
    }
    outln!(
        "cycle {} did not reproduce: event stream {} ({} recorded, {} replayed), result {}",
        stored.row.id,
        if r.same_events { "identical" } else { "differs" },
        r.recorded_events,
        r.replayed_events,
        if r.same_result { "identical" } else { "differs" }
    )?;
    if let Some((i, was, now)) = &r.first_difference {
        outln!("first difference at event {i}:\n  recorded {was}\n  replayed {now}")?;
    }
    Ok(Finished::Negative)
}
