//! `lvwind verdict` as a user meets it: the refusals of bad input (one line naming the file,
//! the key or the option, exit 2), and the season's availability of a batch over the real
//! soundings, grouped by their own dates.

use crate::common::{self, error_line, TempDir};

/// The booster's file with its `[allowables]` section replaced by `section` (TOML text, or
/// nothing).
fn booster_with(section: &str) -> String {
    let text = lvwind::vehicle::DEFAULT_BOOSTER_TOML;
    let at = text
        .find("\n[allowables]")
        .expect("the booster has allowables");
    format!("{}\n{section}", &text[..at])
}

/// Runs `lvwind verdict trail-c` with the vehicle file `text`; asserts exit 2 and one error
/// line holding every word of `words`.
fn refused(dir: &TempDir, name: &str, text: &str, words: &[&str]) {
    let f = dir.write(name, text);
    let run = common::lvwind(["verdict", "trail-c", "--vehicle", f.to_str().unwrap()]);
    assert_eq!(run.code, Some(2), "{name}: {}{}", run.stdout, run.stderr);
    let line = error_line(&run, name);
    for w in words {
        assert!(line.contains(w), "{name}: '{w}' not in: {line}");
    }
}

#[test]
fn bad_allowables_and_a_vehicle_without_them_are_refused_by_name() {
    let dir = TempDir::new("verdict-bad");
    refused(
        &dir,
        "none.toml",
        &booster_with(""),
        &["representative booster", "no [allowables] section"],
    );
    let short = "[allowables]\nfactor_of_safety = 1.4\nsection_station_m = [0.0, 20.0, 30.0]\ncompression_line_load_n_m = [1e5, 1e5]\n";
    refused(
        &dir,
        "short.toml",
        &booster_with(short),
        &["short.toml", "allowables.section_station_m", "nose tip"],
    );
    let negative = "[allowables]\nfactor_of_safety = 1.4\nsection_station_m = [0.0, 20.0, 39.1]\ncompression_line_load_n_m = [1e5, -1.0]\n";
    refused(
        &dir,
        "negative.toml",
        &booster_with(negative),
        &[
            "negative.toml",
            "allowables.compression_line_load_n_m[1]",
            "positive",
        ],
    );
    let count = "[allowables]\nfactor_of_safety = 1.4\nsection_station_m = [0.0, 20.0, 39.1]\ntension_line_load_n_m = [1e5]\n";
    refused(
        &dir,
        "count.toml",
        &booster_with(count),
        &[
            "count.toml",
            "allowables.tension_line_load_n_m",
            "2 sections",
        ],
    );
    let fs = "[allowables]\nfactor_of_safety = 0.5\nsection_station_m = [0.0, 39.1]\nq_alpha_pa_rad = 5000\n";
    refused(
        &dir,
        "fs.toml",
        &booster_with(fs),
        &["fs.toml", "allowables.factor_of_safety", "1 to 3"],
    );
    let typo = "[allowables]\nfactor_of_safety = 1.4\nsection_station_m = [0.0, 39.1]\nq_alpha_limit = 5000\n";
    refused(
        &dir,
        "typo.toml",
        &booster_with(typo),
        &["typo.toml", "q_alpha_limit"],
    );
}

#[test]
fn the_verdicts_options_are_checked() {
    let real = "profiles/real/twpsondewnpnC3.b1.20060119";
    let (later, earlier) = (
        format!("{real}.112000.custom.cdf"),
        format!("{real}.050300.custom.cdf"),
    );
    // the pair the wrong way round
    let run = common::lvwind([
        "verdict",
        earlier.as_str(),
        "--earlier",
        later.as_str(),
        "--ramp-below",
        "100",
    ]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    let line = error_line(&run, "swapped pair");
    assert!(
        line.contains("6.3 h after") && line.contains("must come first"),
        "{line}"
    );
    let run = common::lvwind(["verdict", "trail-c", "--persistence-fraction", "2"]);
    assert_eq!(run.code, Some(2));
    assert!(error_line(&run, "fraction").contains("--persistence-fraction 2"));
    let run = common::lvwind(["verdict", "no-such-sounding.cdf"]);
    assert_eq!(run.code, Some(2));
    assert!(error_line(&run, "missing").contains("no-such-sounding.cdf"));
}

/// A batch over the four real soundings groups them by their own dates: three in January
/// (Lamont 2019, the Darwin pair 2006), one in May (Norman 2011), each month's availability
/// with its Clopper-Pearson interval (k = n: the lower end is 0.05^(1/n)).
#[test]
fn a_batch_over_the_real_soundings_gives_the_availability_by_month() {
    let dir = TempDir::new("verdict-season");
    let out = dir.path().join("b");
    let run = common::lvwind([
        "batch",
        "profiles/real",
        "--ramp-below",
        "100",
        "--stats",
        "--out",
        out.to_str().unwrap(),
    ]);
    common::ok(run, "batch over profiles/real");
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("stats.json")).unwrap()).unwrap();
    let months = stats["structural"]["by_month"].as_array().unwrap();
    let got: Vec<(u64, u64, u64)> = months
        .iter()
        .map(|m| {
            let a = &m["availability"];
            (
                m["month"].as_u64().unwrap(),
                a["count"].as_u64().unwrap(),
                a["flights"].as_u64().unwrap(),
            )
        })
        .collect();
    assert_eq!(got, vec![(1, 3, 3), (5, 1, 1)]);
    for m in months {
        let n = m["availability"]["flights"].as_f64().unwrap();
        let lower = m["availability"]["lower_90"].as_f64().unwrap();
        assert!((lower - 0.05f64.powf(1.0 / n)).abs() < 1e-12, "{lower}");
    }
    let text = std::fs::read_to_string(out.join("stats.txt")).unwrap();
    assert!(text.contains("availability by month"), "{text}");
    assert!(text.contains("Jan  1.0000"), "{text}");
    let csv = std::fs::read_to_string(out.join("batch.csv")).unwrap();
    assert!(csv.lines().next().unwrap().contains(",month,"));
}

/// The marker of a block quoted from the statistics of 1,000 synthetic profiles.
const STATS_MARKER: &str = "<!-- quoted from stats.txt of lvwind synth --count 1000 and lvwind batch --stats; tests/cli/verdict.rs checks it -->";

/// The lines of the fenced blocks after [`STATS_MARKER`] in `text`.
fn quoted_stats_lines(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut lines = text.lines();
    while let Some(l) = lines.next() {
        if l.trim() != STATS_MARKER {
            continue;
        }
        assert_eq!(lines.next().map(str::trim), Some("```text"));
        for q in lines.by_ref() {
            if q.trim() == "```" {
                break;
            }
            out.push(q.trim_end().to_string());
        }
    }
    out
}

/// The README and the verdict guide quote lines of stats.txt for 1,000 synthetic winter
/// profiles (seed 1, the default): each is a line of what `lvwind synth --count 1000` then
/// `lvwind batch --stats` write.
#[test]
fn the_quoted_availability_of_1000_synthetic_profiles_is_what_the_batch_prints() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut quoted = Vec::new();
    for page in ["README.md", "docs/guide/verdict.md"] {
        let lines = quoted_stats_lines(&std::fs::read_to_string(root.join(page)).unwrap());
        assert!(!lines.is_empty(), "{page} quotes no statistics");
        quoted.extend(lines.into_iter().map(|l| (page, l)));
    }
    let dir = TempDir::new("verdict-1000");
    let (profiles, out) = (dir.path().join("s"), dir.path().join("b"));
    let p = profiles.to_str().unwrap();
    common::ok(
        common::lvwind(["synth", "--count", "1000", "--out", p]),
        "synth",
    );
    common::ok(
        common::lvwind(["batch", p, "--stats", "--out", out.to_str().unwrap()]),
        "batch",
    );
    let text = std::fs::read_to_string(out.join("stats.txt")).unwrap();
    for (page, l) in quoted {
        assert!(
            text.lines().any(|t| t.trim_end() == l),
            "{page} quotes a line stats.txt does not have: {l}\n{text}"
        );
    }
}
