//! Probe data files: the one reader that `fit` and `roundness` use and the writer of `run
//! --trace`, so that a cycle's trace is input to both. Columns are found by name in the header:
//! `angle_deg,radius_mm` (table angle, counter-clockwise, and the radius along the probe line
//! through the axis) or, for the circle fits, `x_mm,y_mm`; other columns (the trace's `t_s`,
//! `slide_mm`, `probe_mm`) are read past. Every error has one wording: the file, the line, the
//! column and the value.

use crate::exit::{bad_input, io};
use ringcenter_runner::RunOutcome;
use ringcenter_station::events::Event;
use std::path::Path;

/// The columns of `run --trace`: time, unwrapped table angle, radius along the probe line, and
/// the slide position and probe extension the radius is the sum of.
pub const TRACE_COLUMNS: [&str; 5] = ["t_s", "angle_deg", "radius_mm", "slide_mm", "probe_mm"];

/// Which pair of columns a file holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// `angle_deg`, `radius_mm`.
    Polar,
    /// `x_mm`, `y_mm`.
    Cartesian,
}

impl Layout {
    fn columns(self) -> [&'static str; 2] {
        match self {
            Layout::Polar => ["angle_deg", "radius_mm"],
            Layout::Cartesian => ["x_mm", "y_mm"],
        }
    }
}

/// One data row: its line in the file and its two values (angle deg, radius mm or x, y mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    pub line: u64,
    pub values: [f64; 2],
}

/// A file's rows in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeData {
    pub layout: Layout,
    pub rows: Vec<Row>,
}

/// Reads `path`, taking the layouts in `accept` (in order of preference).
pub fn read(path: &Path, accept: &[Layout]) -> anyhow::Result<ProbeData> {
    let name = path.display();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .flexible(true)
        .from_path(path)
        .map_err(|e| bad_input(format!("{name}: cannot read: {}", csv_reason(&e))))?;
    let header: Vec<String> = reader.headers().map_err(|e| bad_input(format!("{name} line 1: {}", csv_reason(&e))))?.iter().map(str::to_string).collect();
    let find = |col: &str| header.iter().position(|h| h == col);
    let Some((layout, index)) = accept.iter().find_map(|&l| {
        let [a, b] = l.columns();
        Some((l, [find(a)?, find(b)?]))
    }) else {
        let wanted: Vec<String> = accept.iter().map(|l| l.columns().join(" and ")).collect();
        return Err(bad_input(format!("{name} line 1: header `{}` lacks the columns {}; other columns are read past", header.join(","), wanted.join(", or "))));
    };
    let columns = layout.columns();
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| bad_input(format!("{name} line {}: {}", e.position().map_or(0, |p| p.line()), csv_reason(&e))))?;
        let line = record.position().map_or(0, |p| p.line());
        if record.len() != header.len() {
            return Err(bad_input(format!("{name} line {line}: {} fields, the header has {}", record.len(), header.len())));
        }
        let mut values = [0.0; 2];
        for (k, &i) in index.iter().enumerate() {
            let text = &record[i];
            let column = format!("column {} ({})", i + 1, columns[k]);
            let v: f64 = text.parse().map_err(|_| bad_input(format!("{name} line {line}, {column}: `{text}` is not a number")))?;
            if !v.is_finite() {
                return Err(bad_input(format!("{name} line {line}, {column}: `{text}` is not a finite number")));
            }
            values[k] = v;
        }
        rows.push(Row { line, values });
    }
    Ok(ProbeData { layout, rows })
}

/// The csv crate's reason without its own position (the caller states the line).
fn csv_reason(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::Io(io) => io.to_string(),
        csv::ErrorKind::Utf8 { err, .. } => format!("not UTF-8 text ({err})"),
        _ => e.to_string(),
    }
}

/// The rows of the final revolution of polar data whose angles are unwrapped (a cycle's
/// trace): walking back from the last row while the angle stays within one turn of it, as
/// the cycle's feed-forward record takes its final revolution.
pub fn last_revolution(rows: &[Row]) -> &[Row] {
    let Some(last) = rows.last() else { return rows };
    let mut start = rows.len();
    while start > 0 && (last.values[0] - rows[start - 1].values[0]).abs() < 360.0 - 1e-9 {
        start -= 1;
    }
    &rows[start..]
}

/// The angle the rows span, deg (largest minus smallest).
pub fn angle_span_deg(rows: &[Row]) -> f64 {
    let (lo, hi) = rows.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| (lo.min(r.values[0]), hi.max(r.values[0])));
    if rows.is_empty() {
        0.0
    } else {
        hi - lo
    }
}

/// Writes every acquired probe sample of a cycle, in acquisition order ([`TRACE_COLUMNS`]).
pub fn write_trace(path: &Path, out: &RunOutcome) -> anyhow::Result<()> {
    let failed = |e: &dyn std::fmt::Display| io("--trace", path, e);
    let mut w = csv::Writer::from_path(path).map_err(|e| failed(&e))?;
    w.write_record(TRACE_COLUMNS).map_err(|e| failed(&e))?;
    for e in out.log.iter() {
        if let Event::Sample(s) = &e.event {
            w.write_record([
                format!("{:.4}", e.t),
                format!("{:.4}", s.theta.to_degrees()),
                format!("{:.6}", s.r * 1e3),
                format!("{:.6}", s.slide * 1e3),
                format!("{:.6}", s.extension * 1e3),
            ])
            .map_err(|e| failed(&e))?;
        }
    }
    w.flush().map_err(|e| failed(&e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn file(name: &str, body: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("ringcenter-probe-csv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, body).unwrap();
        p
    }

    #[test]
    fn columns_are_found_by_name_and_others_read_past() {
        let p = file("trace.csv", "t_s,angle_deg,radius_mm,slide_mm,probe_mm\n0.01,10.5,61.9,40,21.9\n0.02,11.0,61.8,40,21.8\n");
        let d = read(&p, &[Layout::Polar]).unwrap();
        assert_eq!(d.layout, Layout::Polar);
        assert_eq!(d.rows, vec![Row { line: 2, values: [10.5, 61.9] }, Row { line: 3, values: [11.0, 61.8] }]);
        let p = file("xy.csv", "y_mm,x_mm\n1,2\n");
        assert_eq!(read(&p, &[Layout::Polar, Layout::Cartesian]).unwrap().rows[0].values, [2.0, 1.0]);
    }

    #[test]
    fn errors_name_file_line_column_and_value() {
        let p = file("bad.csv", "angle_deg,radius_mm\n0,50\n10,5O\n");
        let e = read(&p, &[Layout::Polar]).unwrap_err().to_string();
        assert!(e.ends_with("bad.csv line 3, column 2 (radius_mm): `5O` is not a number"), "{e}");
        let p = file("nan.csv", "angle_deg,radius_mm\nNaN,50\n");
        let e = read(&p, &[Layout::Polar]).unwrap_err().to_string();
        assert!(e.ends_with("nan.csv line 2, column 1 (angle_deg): `NaN` is not a finite number"), "{e}");
        let p = file("short.csv", "angle_deg,radius_mm\n0\n");
        assert!(read(&p, &[Layout::Polar]).unwrap_err().to_string().ends_with("short.csv line 2: 1 fields, the header has 2"));
        let p = file("head.csv", "theta,r\n0,50\n");
        let e = read(&p, &[Layout::Polar, Layout::Cartesian]).unwrap_err().to_string();
        assert!(e.contains("head.csv line 1: header `theta,r` lacks the columns angle_deg and radius_mm, or x_mm and y_mm"), "{e}");
        let e = read(Path::new("/nonexistent/p.csv"), &[Layout::Polar]).unwrap_err().to_string();
        assert!(e.starts_with("/nonexistent/p.csv: cannot read: "), "{e}");
    }

    #[test]
    fn the_last_revolution_is_the_final_turn_of_unwrapped_angles() {
        let rows: Vec<Row> = (0..100).map(|k| Row { line: k + 2, values: [10.0 * k as f64, 50.0] }).collect();
        let last = last_revolution(&rows);
        // 990 back to 640 deg: 36 rows, 350 deg, the next one back (630) a whole turn away.
        assert_eq!((last.len(), last[0].values[0]), (36, 640.0));
        assert_eq!(angle_span_deg(&rows), 990.0);
    }
}
