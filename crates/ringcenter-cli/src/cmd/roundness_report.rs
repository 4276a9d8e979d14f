//! The roundness sheet of `ringcenter roundness --report`, laid out as a roundness machine's
//! sheet: a header (part, date, software, filter), the polar chart as deviation with its
//! magnification, the reference circles with their parameters, the spectrum with the cut-off
//! marked, and the strongest harmonics. The charts are `ringcenter_report::roundness`'s, the
//! same the run report's feed-forward record and the live page draw.

use ringcenter_core::roundness::Analysis;
use ringcenter_report::html::{Figure, Page};
use ringcenter_report::roundness::{filter_words, reference_table, spectrum_chart, RoundnessChart};
use std::path::Path;

/// The roundness sheet of the profile in `file`.
pub fn sheet(file: &Path, a: &Analysis) -> String {
    let part = file.file_stem().map_or_else(|| file.display().to_string(), |s| s.to_string_lossy().into_owned());
    let mut header = vec![
        ("part", part),
        ("source", file.display().to_string()),
        ("date", super::run_report::report_date()),
        ("software", format!("ringcenter {}", ringcenter_runner::output::software_version())),
        ("filter", filter_words(a.filter.as_ref())),
        ("points", format!("{} ({} UPR resolvable)", a.points, a.nyquist_upr)),
        ("MMC radius", format!("{:.6} mm", a.mmc_radius * 1e3)),
    ];
    if let Some(r) = &a.runout {
        header.push(("roller runout removed", format!("{:.3} µm at {:.3} UPR (spectrum peak {:.2} UPR)", r.amplitude * 1e6, r.expected_upr, r.peak_upr)));
    }
    let marks: Vec<(f64, String)> = a.runout.iter().map(|r| (r.expected_upr, format!("roller runout {:.1} UPR (removed)", r.expected_upr))).collect();
    let harmonics: Vec<Vec<String>> =
        a.harmonics.iter().map(|h| vec![h.upr.to_string(), format!("{:.4}", h.amplitude * 1e6), format!("{:.1}", h.phase.to_degrees())]).collect();
    let (headers, rows) = reference_table(a);
    Page::new("Roundness (ISO 12181)")
        .header(&header)
        .figures(vec![
            Figure::new(
                RoundnessChart::new("Roundness profile, deviation from the LSC", a).to_svg(),
                "The evaluated profile as deviation from its least-squares circle (LSC), magnified, with the minimum zone circles \
                 (MZC), the minimum circumscribed (MCC) and maximum inscribed (MIC) circles, each with the profile points that hold \
                 it, and each reference's RONt (peak-to-valley about it).",
            ),
            Figure::new(
                spectrum_chart(a, &marks),
                "Amplitude of each harmonic of the evaluated profile (after the filter; 2 UPR and up, since 0 and 1 UPR are size and \
                 centring).",
            ),
        ])
        .heading("Reference circles")
        .table(&headers, rows)
        .heading("Strongest harmonics")
        .table(&["UPR", "amplitude (µm)", "phase (°)"], harmonics)
        .render()
}
