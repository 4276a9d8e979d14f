//! Cartesian and polar plots rendered to SVG. Builders take owned data so a report can be
//! assembled in one expression; rendering is pure and deterministic.

use crate::svg::{decades, escape, header, legend, n, tick_label, ticks, PALETTE};
use std::fmt::Write;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Style {
    Line,
    Markers,
    Stems,
}

#[derive(Debug, Clone)]
struct Series {
    name: String,
    points: Vec<(f64, f64)>,
    style: Style,
}

fn finite(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    points.iter().copied().filter(|(x, y)| x.is_finite() && y.is_finite()).collect()
}

/// An x-y plot with lines, markers or stems, optional log y axis and equal aspect.
#[derive(Debug, Clone)]
pub struct Plot {
    title: String,
    x_label: String,
    y_label: String,
    series: Vec<Series>,
    log_y: bool,
    equal_aspect: bool,
    width: f64,
    height: f64,
}

impl Plot {
    pub fn new(title: &str, x_label: &str, y_label: &str) -> Self {
        Plot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            log_y: false,
            equal_aspect: false,
            width: 720.0,
            height: 400.0,
        }
    }
    fn add(mut self, name: &str, points: &[(f64, f64)], style: Style) -> Self {
        self.series.push(Series { name: name.into(), points: finite(points), style });
        self
    }
    /// A polyline through the points.
    pub fn line(self, name: &str, points: &[(f64, f64)]) -> Self {
        self.add(name, points, Style::Line)
    }
    /// A marker at each point.
    pub fn markers(self, name: &str, points: &[(f64, f64)]) -> Self {
        self.add(name, points, Style::Markers)
    }
    /// A vertical stem from zero (or the axis floor) to each point, as in a spectrum.
    pub fn stems(self, name: &str, points: &[(f64, f64)]) -> Self {
        self.add(name, points, Style::Stems)
    }
    /// Logarithmic y axis; non-positive values are left out.
    pub fn log_y(mut self) -> Self {
        self.log_y = true;
        self
    }
    /// Same scale on both axes (for outlines and trajectories).
    pub fn equal_aspect(mut self) -> Self {
        self.equal_aspect = true;
        self.height = self.width * 0.8;
        self
    }
    pub fn size(mut self, width: f64, height: f64) -> Self {
        self.width = width;
        self.height = height;
        self
    }

    pub fn to_svg(&self) -> String {
        let (w, h) = (self.width, self.height);
        let (ml, mr, mt, mb) = (70.0, 150.0, 30.0, 45.0);
        let (pw, ph) = (w - ml - mr, h - mt - mb);
        let ty = |y: f64| if self.log_y { y.log10() } else { y };
        let pts: Vec<(f64, f64)> = self.series.iter().flat_map(|s| s.points.iter().copied()).filter(|(_, y)| !self.log_y || *y > 0.0).collect();
        let mut out = String::new();
        header(&mut out, w, h, &self.title);
        if pts.is_empty() {
            let _ = write!(out, "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">no data</text></svg>", n(w / 2.0), n(h / 2.0));
            return out;
        }
        let (mut x0, mut x1) = pts.iter().fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
        let (mut y0, mut y1) = pts.iter().fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(ty(p.1)), b.max(ty(p.1))));
        if self.series.iter().any(|s| s.style == Style::Stems) && !self.log_y {
            y0 = y0.min(0.0);
        }
        if x1 - x0 < 1e-300 {
            x0 -= 0.5;
            x1 += 0.5;
        }
        if y1 - y0 < 1e-300 {
            y0 -= 0.5;
            y1 += 0.5;
        }
        if self.log_y {
            y0 = y0.floor();
            y1 = y1.ceil().max(y0 + 1.0);
        } else {
            let pad = 0.05 * (y1 - y0);
            y0 -= pad;
            y1 += pad;
        }
        if self.equal_aspect {
            // Widen whichever range is short so one unit spans the same pixels both ways.
            let sx = (x1 - x0) / pw;
            let sy = (y1 - y0) / ph;
            let s = sx.max(sy);
            let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
            x0 = cx - s * pw / 2.0;
            x1 = cx + s * pw / 2.0;
            y0 = cy - s * ph / 2.0;
            y1 = cy + s * ph / 2.0;
        }
        let px = |x: f64| ml + (x - x0) / (x1 - x0) * pw;
        let py = |y: f64| mt + ph - (y - y0) / (y1 - y0) * ph;
        // Grid and ticks.
        for t in ticks(x0, x1, 8) {
            let _ = write!(out, "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"#e0e0e0\"/>", n(px(t)), n(mt), n(mt + ph));
            let _ = write!(out, "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>", n(px(t)), n(mt + ph + 15.0), tick_label(t));
        }
        let yt: Vec<(f64, f64)> = if self.log_y {
            decades(10f64.powf(y0), 10f64.powf(y1)).into_iter().map(|v| (v.log10(), v)).collect()
        } else {
            ticks(y0, y1, 6).into_iter().map(|v| (v, v)).collect()
        };
        for (t, label) in yt {
            let _ = write!(out, "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"#e0e0e0\"/>", n(ml), n(py(t)), n(ml + pw));
            let _ = write!(out, "<text x=\"{}\" y=\"{}\" text-anchor=\"end\">{}</text>", n(ml - 5.0), n(py(t) + 4.0), tick_label(label));
        }
        let _ = write!(out, "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>", n(ml), n(mt), n(pw), n(ph));
        let _ = write!(out, "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>", n(ml + pw / 2.0), n(h - 8.0), escape(&self.x_label));
        let _ = write!(out, "<text transform=\"translate(16,{}) rotate(-90)\" text-anchor=\"middle\">{}</text>", n(mt + ph / 2.0), escape(&self.y_label));
        let _ = write!(
            out,
            "<svg x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" viewBox=\"{} {} {} {}\" overflow=\"hidden\">",
            n(ml),
            n(mt),
            n(pw),
            n(ph),
            n(ml),
            n(mt),
            n(pw),
            n(ph)
        );
        for (i, s) in self.series.iter().enumerate() {
            let c = PALETTE[i % PALETTE.len()];
            let vis: Vec<(f64, f64)> = s.points.iter().copied().filter(|(_, y)| !self.log_y || *y > 0.0).collect();
            match s.style {
                Style::Line => {
                    let mut d = String::new();
                    for (k, (x, y)) in vis.iter().enumerate() {
                        let _ = write!(d, "{}{},{}", if k == 0 { "M" } else { " L" }, n(px(*x)), n(py(ty(*y))));
                    }
                    let _ = write!(out, "<path d=\"{d}\" fill=\"none\" stroke=\"{c}\" stroke-width=\"1.5\"/>");
                }
                Style::Markers => {
                    for (x, y) in &vis {
                        let _ = write!(out, "<circle cx=\"{}\" cy=\"{}\" r=\"3\" fill=\"{c}\"/>", n(px(*x)), n(py(ty(*y))));
                    }
                }
                Style::Stems => {
                    let base = if self.log_y { y0 } else { 0.0f64.max(y0) };
                    for (x, y) in &vis {
                        let _ = write!(
                            out,
                            "<line x1=\"{0}\" y1=\"{1}\" x2=\"{0}\" y2=\"{2}\" stroke=\"{c}\" stroke-width=\"2\"/>",
                            n(px(*x)),
                            n(py(base)),
                            n(py(ty(*y)))
                        );
                    }
                }
            }
        }
        out.push_str("</svg>");
        let names: Vec<&str> = self.series.iter().map(|s| s.name.as_str()).collect();
        legend(&mut out, ml + pw + 12.0, mt + 10.0, &names);
        out.push_str("</svg>");
        out
    }
}

/// A polar plot: angle counter-clockwise from the right, radius linear or logarithmic.
#[derive(Debug, Clone)]
pub struct Polar {
    title: String,
    series: Vec<Series>,
    log_radius: Option<(f64, f64)>,
    size: f64,
}

impl Polar {
    pub fn new(title: &str) -> Self {
        Polar { title: title.into(), series: Vec::new(), log_radius: None, size: 480.0 }
    }
    /// A closed or open curve of (angle rad, radius) points.
    pub fn line(mut self, name: &str, points: &[(f64, f64)]) -> Self {
        self.series.push(Series { name: name.into(), points: finite(points), style: Style::Line });
        self
    }
    pub fn markers(mut self, name: &str, points: &[(f64, f64)]) -> Self {
        self.series.push(Series { name: name.into(), points: finite(points), style: Style::Markers });
        self
    }
    /// Logarithmic radius from `r_min` (the centre) to `r_max` (the rim), as thesis Fig 5.22.
    pub fn log_radius(mut self, r_min: f64, r_max: f64) -> Self {
        if r_min > 0.0 && r_max > r_min {
            self.log_radius = Some((r_min, r_max));
        }
        self
    }

    pub fn to_svg(&self) -> String {
        let s = self.size;
        let (w, h) = (s + 170.0, s + 20.0);
        let (cx, cy, rr) = (s / 2.0 + 10.0, s / 2.0 + 25.0, s / 2.0 - 30.0);
        let r_max_lin = self.series.iter().flat_map(|s| s.points.iter().map(|p| p.1.abs())).fold(0.0f64, f64::max).max(1e-300);
        let scale = |r: f64| -> f64 {
            match self.log_radius {
                Some((lo, hi)) => {
                    let r = r.clamp(lo, hi);
                    (r / lo).log10() / (hi / lo).log10() * rr
                }
                None => r / r_max_lin * rr,
            }
        };
        let mut out = String::new();
        header(&mut out, w, h, &self.title);
        let rings: Vec<(f64, String)> = match self.log_radius {
            Some((lo, hi)) => decades(lo, hi).into_iter().map(|v| (scale(v), tick_label(v))).collect(),
            None => ticks(0.0, r_max_lin, 4).into_iter().filter(|v| *v > 0.0).map(|v| (scale(v), tick_label(v))).collect(),
        };
        for (r, label) in &rings {
            let _ = write!(out, "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" fill=\"none\" stroke=\"#ddd\"/>", n(cx), n(cy), n(*r));
            let _ = write!(out, "<text x=\"{}\" y=\"{}\" fill=\"#888\" font-size=\"10\">{}</text>", n(cx + 3.0), n(cy - r - 2.0), label);
        }
        for k in 0..12 {
            let a = k as f64 * std::f64::consts::PI / 6.0;
            let _ = write!(out, "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#eee\"/>", n(cx), n(cy), n(cx + rr * a.cos()), n(cy - rr * a.sin()));
            let _ = write!(
                out,
                "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" fill=\"#888\" font-size=\"10\">{}</text>",
                n(cx + (rr + 14.0) * a.cos()),
                n(cy - (rr + 14.0) * a.sin() + 4.0),
                k * 30
            );
        }
        for (i, ser) in self.series.iter().enumerate() {
            let c = PALETTE[i % PALETTE.len()];
            let xy: Vec<(f64, f64)> = ser
                .points
                .iter()
                .map(|(a, r)| {
                    let q = scale(*r);
                    (cx + q * a.cos(), cy - q * a.sin())
                })
                .collect();
            match ser.style {
                Style::Markers => {
                    for (x, y) in &xy {
                        let _ = write!(out, "<circle cx=\"{}\" cy=\"{}\" r=\"3\" fill=\"{c}\"/>", n(*x), n(*y));
                    }
                }
                _ => {
                    let mut d = String::new();
                    for (k, (x, y)) in xy.iter().enumerate() {
                        let _ = write!(d, "{}{},{}", if k == 0 { "M" } else { " L" }, n(*x), n(*y));
                    }
                    let _ = write!(out, "<path d=\"{d}\" fill=\"none\" stroke=\"{c}\" stroke-width=\"1.5\"/>");
                }
            }
        }
        let names: Vec<&str> = self.series.iter().map(|s| s.name.as_str()).collect();
        legend(&mut out, s + 20.0, 50.0, &names);
        out.push_str("</svg>");
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_data_same_bytes_and_no_nan_in_output() {
        let pts: Vec<(f64, f64)> = (0..50).map(|i| (i as f64, (i as f64 * 0.3).sin())).collect();
        let a = Plot::new("t", "x", "y").line("sin", &pts).markers("m", &[(1.0, f64::NAN)]).to_svg();
        let b = Plot::new("t", "x", "y").line("sin", &pts).markers("m", &[(1.0, f64::NAN)]).to_svg();
        assert_eq!(a, b);
        assert!(!a.contains("NaN") && a.starts_with("<svg") && a.ends_with("</svg>"));
    }

    #[test]
    fn log_axes_drop_non_positive_values() {
        let s = Plot::new("t", "x", "y").log_y().line("a", &[(0.0, 1.0), (1.0, 0.0), (2.0, 1000.0)]).to_svg();
        assert!(s.contains(">1000<") && !s.contains("NaN"));
        let p = Polar::new("p").log_radius(1.0, 10000.0).markers("m", &[(0.5, 20.0), (1.0, 3000.0)]).to_svg();
        assert!(p.contains(">100<") && !p.contains("NaN"));
    }

    #[test]
    fn empty_plot_says_so() {
        assert!(Plot::new("t", "x", "y").to_svg().contains("no data"));
    }
}
