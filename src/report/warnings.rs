//! The flight's warnings, as `lvwind run` prints them.

use crate::analysis::FlightWarning;

/// The warnings as text lines (empty when there are none).
pub fn format_warnings(w: &[FlightWarning]) -> String {
    let mut o = String::new();
    for x in w {
        o.push_str(&format!(
            "  WARNING ({}): {}\n",
            if x.untrusted { "untrusted" } else { "warning" },
            x.message
        ));
    }
    o
}
