//! What reading a sounding did, as `lvwind run`, `profile` and `convert` print it.

use crate::wind::io::SoundingReport;
use std::fmt::Write as _;

/// The report in words: format, levels used and dropped (how many, where), the altitude
/// reference, the warnings.
pub fn format_sounding_report(r: &SoundingReport) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "profile {}: {}, {} of {} levels used",
        r.file,
        r.format.describe(),
        r.levels_used,
        r.levels_in_file
    );
    for d in &r.dropped {
        let shown: Vec<&str> = d.locations.iter().take(8).map(String::as_str).collect();
        let more = if d.locations.len() > 8 {
            format!(" and {} more", d.locations.len() - 8)
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "  dropped {} level(s), {}: {}{more}",
            d.count,
            d.reason,
            shown.join(", ")
        );
    }
    let a = &r.altitude_reference;
    let _ = writeln!(
        s,
        "  altitudes: {} {}, pad at {:.1} m above mean sea level ({})",
        a.heights_in_file.describe(),
        if a.geopotential_converted {
            "converted to geometric"
        } else {
            "as given"
        },
        a.site_elevation_m,
        a.source
    );
    if r.thermodynamic_levels > 0 {
        let _ = writeln!(
            s,
            "  thermodynamics: pressure and temperature at {} levels, dew point at {}",
            r.thermodynamic_levels, r.humidity_levels
        );
    }
    for n in &r.notes {
        let _ = writeln!(s, "  note: {n}");
    }
    for w in &r.warnings {
        let _ = writeln!(s, "  warning ({}, {}): {}", w.check, w.location, w.message);
    }
    if let Some(a) = &r.atmosphere {
        let _ = writeln!(s, "  atmosphere: {a}");
    }
    s
}
