//! The profiles shipped with lvwind, embedded in the program.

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
