//! Self-contained HTML reports with inline SVG charts (DESIGN.md seam 4: reports are views of
//! a cycle's record). No JavaScript, no external assets, numbers printed with fixed precision
//! and no wall clock, so the same data give the same bytes. The charts are reusable pieces
//! with one set of conventions (docs/reports.md): [`polar::OffsetHistory`] (the centering
//! history, thesis Fig 5.22), [`roundness::RoundnessChart`] and [`roundness::spectrum_chart`]
//! (the roundness sheet), [`plot::Plot`] (x-y charts and histograms).

pub mod html;
pub mod plot;
pub mod polar;
pub mod roundness;
pub mod svg;

// What made a report (its header's "software") is `ringcenter_runner::output::software_version()`:
// the version and the git commit, the same string every JSON document carries.
