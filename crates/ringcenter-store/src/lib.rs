//! The results store (issue 16, "every cycle kept"): each finished centering cycle recorded in a
//! SQLite file with everything that traces it (presets, configuration, software, the pushes,
//! the feed-forward record, the phase timeline, the whole event stream compressed, and for a
//! simulated cycle its truth apart), read back as history, exported for quality systems (CSV,
//! JSON shaped as OPC UA's result and GMS characteristic objects, Q-DAS DFQ), replayed on the
//! twin, and watched for drift across cycles. docs/records.md has the schema and the formats.
//!
//! A station service opens [`Store::open_default`] at start, records each cycle with
//! [`Store::record`] (a [`NewCycle`] borrows what the cycle produced; [`NewCycle::of_run`] for a
//! cycle on the twin) and raises the drift alerts that cycle brought with
//! [`drift::alerts_raised_by`].

pub mod codec;
pub mod drift;
mod error;
pub mod export;
pub mod id;
pub mod record;
pub mod replay;
pub mod schema;
mod store;
pub mod utc;

pub use error::StoreError;
pub use id::CycleId;
pub use record::{NewCycle, Plausibility, Prepared, PushRow, Simulation};
pub use schema::VERSION as SCHEMA_VERSION;
pub use store::{default_path, CycleRow, Filter, Store, StoredCycle, StoredSimulation, DEFAULT_FILE};
