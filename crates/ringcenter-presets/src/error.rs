//! Preset errors: always the source (file or built-in name), and where known the line and key.

use std::fmt;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct PresetError {
    pub source_name: String,
    pub line: Option<usize>,
    pub key: Option<String>,
    pub message: String,
}

impl fmt::Display for PresetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.source_name)?;
        if let Some(line) = self.line {
            write!(f, ", line {line}")?;
        }
        if let Some(key) = &self.key {
            write!(f, ", key `{key}`")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl PresetError {
    pub(crate) fn io(path: &str, e: &std::io::Error) -> Self {
        PresetError { source_name: path.into(), line: None, key: None, message: format!("cannot read: {e}") }
    }
    /// A path that is not a file; if its stem is a built-in's name, the hint says to drop `.toml`.
    pub(crate) fn missing_file(kind: &str, path: &str, builtins: &[(&str, &str)]) -> Self {
        let names: Vec<&str> = builtins.iter().map(|(n, _)| *n).collect();
        let stem = std::path::Path::new(path).file_stem().and_then(|s| s.to_str()).unwrap_or("");
        let hint = match names.iter().find(|n| **n == stem) {
            Some(name) => format!("for the built-in preset, write --{kind} {name} (without .toml); built-in {kind}s: {}", names.join(", ")),
            None => format!("give the path to a {kind} TOML file, or a built-in {kind}: {}", names.join(", ")),
        };
        PresetError { source_name: format!("--{kind} {path}"), line: None, key: None, message: format!("no such file; {hint}") }
    }
    pub(crate) fn unknown(kind: &str, name: &str, choices: &[&str]) -> Self {
        PresetError {
            source_name: format!("--{kind} {name}"),
            line: None,
            key: None,
            message: format!("no such {kind} preset and no such file; built-in {kind}s: {}", choices.join(", ")),
        }
    }
    /// A TOML syntax or type error, with the line from its span.
    pub(crate) fn toml(text: &str, source: &str, e: &toml::de::Error) -> Self {
        let line = e.span().map(|s| line_of(text, s.start));
        PresetError { source_name: source.into(), line, key: None, message: e.message().trim().to_string() }
    }
    /// A value that parsed but is not valid; the line is found from the key path.
    pub(crate) fn invalid(text: &str, source: &str, key: &str, message: String) -> Self {
        PresetError { source_name: source.into(), line: line_of_key(text, key), key: Some(key.into()), message }
    }
}

/// 1-based line of a byte offset.
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].bytes().filter(|&b| b == b'\n').count() + 1
}

/// Line of a dotted key path such as `slide.max_velocity_mm_per_s` or `form[2].order`.
pub(crate) fn line_of_key(text: &str, key: &str) -> Option<usize> {
    let doc = toml_edit::ImDocument::parse(text).ok()?;
    let mut item: &toml_edit::Item = doc.as_item();
    for part in key.split('.') {
        let (name, index) = match part.find('[') {
            Some(i) => (&part[..i], part[i + 1..part.len() - 1].parse::<usize>().ok()),
            None => (part, None),
        };
        item = item.get(name)?;
        if let Some(i) = index {
            item = item.get(i)?;
        }
    }
    let span = item.span()?;
    Some(line_of(text, span.start))
}

/// A value as a person reads it: 1e308 and 1e-12 in exponent form, not 309 digits or
/// twelve zeros.
pub(crate) fn num(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e15).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Collects the first validation failure of a preset, with its key path.
pub(crate) struct Checker<'a> {
    pub text: &'a str,
    pub source: &'a str,
}

impl Checker<'_> {
    pub fn fail(&self, key: &str, message: String) -> PresetError {
        PresetError::invalid(self.text, self.source, key, message)
    }
    /// Finite and > 0.
    pub fn positive(&self, key: &str, v: f64) -> Result<(), PresetError> {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(self.fail(key, format!("must be a finite number above 0, got {}", num(v))))
        }
    }
    /// Finite and >= 0.
    pub fn non_negative(&self, key: &str, v: f64) -> Result<(), PresetError> {
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(self.fail(key, format!("must be a finite number of 0 or more, got {}", num(v))))
        }
    }
    /// Finite, > 0 and at most `hi` (the physical upper bound, so nothing downstream allocates or
    /// integrates without end on an absurd value).
    pub fn positive_at_most(&self, key: &str, v: f64, hi: f64) -> Result<(), PresetError> {
        if v.is_finite() && v > 0.0 && v <= hi {
            Ok(())
        } else {
            Err(self.fail(key, format!("must be a number above 0 and at most {}, got {}", num(hi), num(v))))
        }
    }
    /// A whole number within [lo, hi].
    pub fn count(&self, key: &str, v: u64, lo: u64, hi: u64) -> Result<(), PresetError> {
        if (lo..=hi).contains(&v) {
            Ok(())
        } else {
            Err(self.fail(key, format!("must be between {lo} and {hi}, got {v}")))
        }
    }
    /// Within [lo, hi].
    pub fn range(&self, key: &str, v: f64, lo: f64, hi: f64) -> Result<(), PresetError> {
        if v.is_finite() && v >= lo && v <= hi {
            Ok(())
        } else {
            Err(self.fail(key, format!("must lie between {} and {}, got {}", num(lo), num(hi), num(v))))
        }
    }
}
