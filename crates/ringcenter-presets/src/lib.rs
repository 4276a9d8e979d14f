//! Station and part presets: one TOML file per station and per part, units in the key names
//! (mm, kg, um, rpm), every key documented in `presets/README.md`, unknown keys refused, and
//! every error naming the file, the line and the key. Built-in presets are compiled in, so
//! `--part thesis-part-1` works from any directory; a path to a TOML file works too.

mod axis;
mod error;
mod part;
mod station;

pub use axis::*;
pub use error::PresetError;
pub use part::{FormHarmonic, GainsPreset, PartPreset};
pub use station::*;

/// Built-in part presets: (name, TOML text).
pub const BUILTIN_PARTS: &[(&str, &str)] = &[
    ("thesis-part-1", include_str!("../../../presets/parts/thesis-part-1.toml")),
    ("thesis-part-2", include_str!("../../../presets/parts/thesis-part-2.toml")),
    ("thesis-part-3", include_str!("../../../presets/parts/thesis-part-3.toml")),
    ("thesis-part-4", include_str!("../../../presets/parts/thesis-part-4.toml")),
    ("validation-bar-167", include_str!("../../../presets/parts/validation-bar-167.toml")),
    ("ring-0.5kg", include_str!("../../../presets/parts/ring-0.5kg.toml")),
    ("ring-70kg", include_str!("../../../presets/parts/ring-70kg.toml")),
    ("rondcom-ring-123.88", include_str!("../../../presets/parts/rondcom-ring-123.88.toml")),
];

/// Built-in station presets: (name, TOML text).
pub const BUILTIN_STATIONS: &[(&str, &str)] = &[("thesis-prototype", include_str!("../../../presets/stations/thesis-prototype.toml"))];

/// Built-in axis presets for the pointing controllers: (name, TOML text).
pub const BUILTIN_AXES: &[(&str, &str)] = &[("ppr-ballscrew", include_str!("../../../presets/axes/ppr-ballscrew.toml"))];

/// Where a preset came from, for error messages.
fn resolve(spec: &str, builtins: &[(&str, &str)], kind: &str) -> Result<(String, String), PresetError> {
    let path = std::path::Path::new(spec);
    let looks_like_path = spec.ends_with(".toml") || spec.contains('/') || spec.contains('\\');
    if looks_like_path || (path.is_file() && !builtins.iter().any(|(n, _)| *n == spec)) {
        return match std::fs::read_to_string(path) {
            Ok(text) => Ok((spec.to_string(), text)),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Err(PresetError::missing_file(kind, spec, builtins)),
            Err(e) => Err(PresetError::io(spec, &e)),
        };
    }
    match builtins.iter().find(|(n, _)| *n == spec) {
        Some((name, text)) => Ok((format!("built-in {kind} preset '{name}'"), text.to_string())),
        None => {
            let names: Vec<&str> = builtins.iter().map(|(n, _)| *n).collect();
            Err(PresetError::unknown(kind, spec, &names))
        }
    }
}

/// Load a part by built-in name or TOML path.
pub fn load_part(spec: &str) -> Result<PartPreset, PresetError> {
    let (source, text) = resolve(spec, BUILTIN_PARTS, "part")?;
    let mut part = PartPreset::parse(&text, &source)?;
    if part.name.is_empty() {
        part.name = preset_name(spec);
    }
    Ok(part)
}

/// Load a station by built-in name or TOML path.
pub fn load_station(spec: &str) -> Result<StationPreset, PresetError> {
    let (source, text) = resolve(spec, BUILTIN_STATIONS, "station")?;
    let mut station = StationPreset::parse(&text, &source)?;
    if station.name.is_empty() {
        station.name = preset_name(spec);
    }
    Ok(station)
}

/// Load an axis by built-in name or TOML path.
pub fn load_axis(spec: &str) -> Result<AxisPreset, PresetError> {
    let (source, text) = resolve(spec, BUILTIN_AXES, "axis")?;
    let mut axis = AxisPreset::parse(&text, &source)?;
    if axis.name.is_empty() {
        axis.name = preset_name(spec);
    }
    Ok(axis)
}

/// A built-in keeps its name; a file is named by its stem.
fn preset_name(spec: &str) -> String {
    if !spec.ends_with(".toml") {
        return spec.to_string();
    }
    std::path::Path::new(spec).file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| spec.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_parses() {
        for (name, _) in BUILTIN_PARTS {
            let p = load_part(name).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(&p.name, name);
        }
        for (name, _) in BUILTIN_STATIONS {
            load_station(name).unwrap_or_else(|e| panic!("{e}"));
        }
        for (name, _) in BUILTIN_AXES {
            load_axis(name).unwrap_or_else(|e| panic!("{e}"));
        }
    }

    #[test]
    fn a_missing_file_named_like_a_preset_hints_at_the_name() {
        let e = load_part("thesis-part-1.toml").unwrap_err().to_string();
        assert!(e.contains("--part thesis-part-1.toml") && e.contains("no such file") && e.contains("--part thesis-part-1 "), "{e}");
        let e = load_station("presets/x/nowhere.toml").unwrap_err().to_string();
        assert!(e.contains("no such file") && e.contains("thesis-prototype"), "{e}");
    }

    #[test]
    fn unknown_name_lists_the_choices() {
        let e = load_part("thesis-part-9").unwrap_err().to_string();
        assert!(e.contains("thesis-part-9") && e.contains("thesis-part-1"), "{e}");
    }
}
