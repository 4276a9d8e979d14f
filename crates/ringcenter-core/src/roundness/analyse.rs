//! The whole roundness evaluation of one revolution (SEED-NOTES section 6; thesis ch. 6):
//! what `ringcenter roundness` prints and what the centering cycle records for the next
//! machine at the end of each cycle.
//!
//! Order, as a roundness instrument does it: remove the probe's roller-tip runout (a probe
//! signature, not part form); take the maximum material radius from that; filter; fit the four
//! reference circles to the filtered profile and measure RONt/p/v/q about each; analyse its
//! harmonics.

use super::circles::{least_squares, maximum_inscribed, minimum_circumscribed, minimum_zone, ReferenceCircle};
use super::error::RoundnessError;
use super::filter::Filter;
use super::parameters::RonParameters;
use super::profile::{Profile, Sampling};
use super::runout::{remove_runout, RollerTip, Runout};
use super::spectrum::{analysis_upr, spectrum, Harmonic};

/// How to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Options {
    /// Profile filter; `None` evaluates the raw profile.
    pub filter: Option<Filter>,
    /// Remove the roller-tip runout of this geometry first.
    pub roller: Option<RollerTip>,
    /// How many of the strongest form harmonics (2 UPR and up) to list.
    pub harmonics: usize,
}

impl Default for Options {
    /// The ISO 12181 default for roundness: a 50 UPR Gaussian; no runout removal; ten
    /// harmonics (as thesis Table 6.5 lists).
    fn default() -> Self {
        Options { filter: Some(Filter { kind: super::filter::FilterKind::Gaussian, cutoff_upr: 50.0, low_cutoff_upr: None }), roller: None, harmonics: 10 }
    }
}

/// A reference circle and the profile's deviations about it, m.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Evaluation {
    pub circle: ReferenceCircle,
    pub parameters: RonParameters,
}

/// Everything one revolution gives; lengths in m, angles in rad, table frame.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Analysis {
    pub points: usize,
    pub sampling: Sampling,
    /// Highest UPR the sampling resolves (n / 2 for n uniform samples).
    pub nyquist_upr: usize,
    /// Highest UPR in the harmonic analysis (the Nyquist limit, capped for non-uniform
    /// sampling).
    pub analysis_upr: usize,
    pub filter: Option<Filter>,
    pub runout: Option<Runout>,
    /// Maximum material radius: the largest radius about the axis of rotation after runout
    /// removal and before filtering (what a grinder on this axis would first meet).
    pub mmc_radius: f64,
    pub lsc: Evaluation,
    pub mzc: Evaluation,
    pub mcc: Evaluation,
    pub mic: Evaluation,
    /// The strongest form harmonics (2 UPR and up) of the evaluated profile, strongest first.
    pub harmonics: Vec<Harmonic>,
    /// Every harmonic 1..=analysis_upr of the evaluated profile, by UPR.
    pub spectrum: Vec<Harmonic>,
    /// The evaluated (corrected, filtered) profile: sorted angles and radii.
    pub angles: Vec<f64>,
    pub radii: Vec<f64>,
}

/// Evaluates one revolution given as angles (rad) and radii (m), in any order, the first
/// sample being the start of the acquisition.
pub fn analyse(angle: &[f64], radius: &[f64], options: &Options) -> Result<Analysis, RoundnessError> {
    analyse_profile(&Profile::new(angle, radius)?, options)
}

/// Evaluates a checked profile.
pub fn analyse_profile(profile: &Profile, options: &Options) -> Result<Analysis, RoundnessError> {
    let (runout, corrected) = match &options.roller {
        Some(tip) => {
            let (r, radii) = remove_runout(profile, tip)?;
            (Some(r), profile.with_radii(radii))
        }
        None => (None, profile.clone()),
    };
    let mmc_radius = corrected.radii().iter().fold(f64::NEG_INFINITY, |m, &r| m.max(r));
    let evaluated = match &options.filter {
        Some(f) => {
            let radii = f.apply(&corrected)?;
            if let Some((i, &r)) = radii.iter().enumerate().find(|(_, r)| !(r.is_finite() && **r > 0.0)) {
                return Err(RoundnessError::NonPositiveRadius { index: corrected.input_indices()[i], value: r });
            }
            corrected.with_radii(radii)
        }
        None => corrected,
    };
    let points = evaluated.points();
    let eval = |c: ReferenceCircle| Evaluation { parameters: RonParameters::of(&points, &c), circle: c };
    let lsc = least_squares(&points)?;
    let start = lsc.centre;
    let s = spectrum(&evaluated)?;
    Ok(Analysis {
        points: evaluated.len(),
        sampling: evaluated.sampling(),
        nyquist_upr: evaluated.nyquist_upr(),
        analysis_upr: analysis_upr(&evaluated),
        filter: options.filter,
        runout,
        mmc_radius,
        mzc: eval(minimum_zone(&points, start)?),
        mcc: eval(minimum_circumscribed(&points, start)?),
        mic: eval(maximum_inscribed(&points, start)?),
        lsc: eval(lsc),
        harmonics: s.strongest(2, options.harmonics),
        spectrum: (1..=s.max_upr()).map(|n| s.harmonic(n)).collect(),
        angles: evaluated.angles().to_vec(),
        radii: evaluated.radii().to_vec(),
    })
}
