//! The profiles shipped with lvwind, embedded in the program.

use crate::wind::{load_profile, parse_profile, ProfileError, WindProfile};

/// The profiles shipped in `profiles/`, embedded in the program so that it runs from any
/// directory: (file name, text).
pub const SHIPPED_PROFILES: [(&str, &str); 8] = [
    ("trail-a.csv", include_str!("../../profiles/trail-a.csv")),
    ("trail-b.csv", include_str!("../../profiles/trail-b.csv")),
    ("trail-c.csv", include_str!("../../profiles/trail-c.csv")),
    ("trail-d.csv", include_str!("../../profiles/trail-d.csv")),
    ("trail-e.csv", include_str!("../../profiles/trail-e.csv")),
    ("trail-f.csv", include_str!("../../profiles/trail-f.csv")),
    ("trail-g.csv", include_str!("../../profiles/trail-g.csv")),
    (
        "design-1pct.csv",
        include_str!("../../profiles/design-1pct.csv"),
    ),
];

/// The default profile of a flight: trail C, the seed paper's.
pub const DEFAULT_PROFILE: &str = "trail-c.csv";

/// The embedded copy of the shipped profile `file_name` (for example `trail-c.csv`), named
/// `profiles/<file_name>` in messages; `None` for a name that is not shipped.
pub fn shipped_profile(file_name: &str) -> Option<Result<WindProfile, ProfileError>> {
    SHIPPED_PROFILES
        .iter()
        .find(|(n, _)| *n == file_name)
        .map(|(n, text)| {
            let stem = n.trim_end_matches(".csv");
            parse_profile(text, &format!("profiles/{n}"), stem)
        })
}

/// The profile file at `path`, or without one the embedded default profile
/// ([`DEFAULT_PROFILE`], trail C, named `profiles/trail-c.csv` in messages).
pub fn load_profile_or_default(
    path: Option<&std::path::Path>,
) -> Result<WindProfile, ProfileError> {
    match path {
        Some(p) => load_profile(p),
        None => shipped_profile(DEFAULT_PROFILE).expect("the default profile is shipped"),
    }
}
