//! The centering cycle (issue 4; thesis ch. 3, 5 and 6): periodic tasks in the thesis's
//! priority order on an executor, the cycle's state machine, and its event stream. The cycle
//! sees only the `Station` hardware interface and the clock its executor hands it.

pub mod config;
pub mod cycle;
pub mod events;
pub mod executor;
pub mod executor_rt;
pub mod feedforward;
pub mod form;
pub mod policy;
pub mod rt;
pub mod safety;

pub use config::{CycleConfig, Gains, QuantumPush};
pub use cycle::{Cycle, CycleResult};
pub use events::{Event, EventLog, Fault, Phase, Timed};
pub use safety::StopCategory;
