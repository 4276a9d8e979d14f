//! Roundness per ISO 12181 and the probe's own signatures (SEED-NOTES section 6; thesis ch. 6,
//! "Feedforward Process Information"): reference circles (LSC, MZC, MCC, MIC) and their
//! RONt / RONp / RONv / RONq, the ISO 16610-21 Gaussian and 2CR closed-profile filters,
//! harmonic analysis in undulations per revolution (UPR), roller-tip runout removal, and
//! [`analyse`], which does all of it for one revolution.

mod analyse;
mod circles;
mod error;
mod filter;
mod lp;
mod parameters;
mod profile;
mod runout;
mod spectrum;

pub use analyse::{analyse, analyse_profile, Analysis, Evaluation, Options};
pub use circles::{least_squares, maximum_inscribed, minimum_circumscribed, minimum_zone, radius_range, Contact, ReferenceCircle, Side};
pub use error::RoundnessError;
pub use filter::{Filter, FilterKind};
pub use parameters::RonParameters;
pub use profile::{Profile, Sampling, MAX_GAP, MIN_POINTS};
pub use runout::{remove_runout, RollerTip, Runout};
pub use spectrum::{analysis_upr, spectrum, Harmonic, Spectrum, NON_UNIFORM_MAX_UPR};
