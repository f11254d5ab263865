//! The fuzz harness: property-based tests (proptest) that generate and mutate profile
//! files, vehicle files, synthetic-wind models, soundings (Wyoming and ARM netCDF-3),
//! `compare` cases and `stability` options, and assert that
//! * nothing panics;
//! * a rejected file gets one line naming the problem (and, through the binary, exit code
//!   2 with one line on stderr);
//! * an accepted file flies (a short flight) or fails cleanly with an error; an accepted
//!   synthetic-wind model writes profiles that lvwind reads back.
//!
//! The normal test run generates 2,960 inputs (1,200 profiles, 300 vehicles, 500 models,
//! 400 soundings (the shipped Wyoming text and ARM netCDF-3 bytes, mutated), 300 cases of
//! the `compare --case` syntax, 60 sets of `stability` options, 200 through the binary) from a fixed seed ([`CI_SEED`], printed), so that CI draws the
//! same inputs every time; `LVWIND_FUZZ_SEED=N` draws another set, and
//! `cargo test --release --test robustness fuzz_long_budget -- --ignored` runs the long budget
//! of 100,000 from a new seed each time (the seed, the count and the time are printed).

use crate::common;
use lvwind::flight::{fly, FlightOptions};
use lvwind::vehicle::Vehicle;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::sync::atomic::{AtomicUsize, Ordering};

static INPUTS: AtomicUsize = AtomicUsize::new(0);
static ACCEPTED: AtomicUsize = AtomicUsize::new(0);

/// One edit of a file's bytes.
#[derive(Debug, Clone)]
enum Mutation {
    /// Replace the `n`-th number of the text with `text`.
    Number(usize, String),
    /// Delete line `n` (mod the count).
    DeleteLine(usize),
    /// Duplicate line `n`.
    DuplicateLine(usize),
    /// Swap two lines.
    SwapLines(usize, usize),
    /// Insert bytes at a position (mod the length).
    Insert(usize, Vec<u8>),
    /// Replace the byte at a position.
    Replace(usize, u8),
    /// Cut the file at a position.
    Truncate(usize),
}

fn number_text() -> impl Strategy<Value = String> {
    prop_oneof![
        any::<f64>().prop_map(|x| format!("{x}")),
        (-1e6f64..1e6).prop_map(|x| format!("{x}")),
        (-10.0f64..10.0).prop_map(|x| format!("{x:.3}")),
        (0u32..100_000).prop_map(|x| x.to_string()),
        prop::sample::select(vec![
            "0", "-0", "-1", "1e308", "1e999", "-1e308", "nan", "NaN", "inf", "-inf", "", "abc",
            "1e-320", "0.0", "1_000", "+5", "0x10", "\"7\"", "true", "[]", "{}",
        ])
        .prop_map(String::from),
    ]
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), number_text()).prop_map(|(n, t)| Mutation::Number(n, t)),
        1 => any::<usize>().prop_map(Mutation::DeleteLine),
        1 => any::<usize>().prop_map(Mutation::DuplicateLine),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        1 => (
            any::<usize>(),
            prop_oneof![
                prop::collection::vec(any::<u8>(), 1..4),
                prop::sample::select(vec![
                    b"\xEF\xBB\xBF".to_vec(),
                    b"\xFF\xFE".to_vec(),
                    b"\0".to_vec(),
                    b"\r".to_vec(),
                    b"\n".to_vec(),
                    b",".to_vec(),
                    b"#".to_vec(),
                    b"=".to_vec(),
                    b"[".to_vec(),
                    "\u{200B}".as_bytes().to_vec(),
                ]),
            ]
        )
            .prop_map(|(p, b)| Mutation::Insert(p, b)),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(p, b)| Mutation::Replace(p, b)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
    ]
}

/// Applies `ms` to `base`.
fn mutate(base: &[u8], ms: &[Mutation]) -> Vec<u8> {
    let mut b = base.to_vec();
    for m in ms {
        match m {
            Mutation::Number(n, t) => {
                // the spans of the numbers (digits with sign, dot and exponent)
                let s = String::from_utf8_lossy(&b).into_owned();
                let bytes = s.as_bytes();
                let mut spans = Vec::new();
                let mut i = 0;
                while i < bytes.len() {
                    if bytes[i].is_ascii_digit() {
                        let mut j = i;
                        while j < bytes.len()
                            && (bytes[j].is_ascii_digit() || b".eE".contains(&bytes[j]))
                        {
                            j += 1;
                        }
                        let st = if i > 0 && bytes[i - 1] == b'-' {
                            i - 1
                        } else {
                            i
                        };
                        spans.push((st, j));
                        i = j;
                    } else {
                        i += 1;
                    }
                }
                if !spans.is_empty() {
                    let (a, z) = spans[n % spans.len()];
                    let mut out = bytes[..a].to_vec();
                    out.extend_from_slice(t.as_bytes());
                    out.extend_from_slice(&bytes[z..]);
                    b = out;
                }
            }
            Mutation::DeleteLine(n) | Mutation::DuplicateLine(n) => {
                let mut lines: Vec<Vec<u8>> =
                    b.split(|c| *c == b'\n').map(|l| l.to_vec()).collect();
                let k = n % lines.len();
                if matches!(m, Mutation::DeleteLine(_)) {
                    lines.remove(k);
                } else {
                    let l = lines[k].clone();
                    lines.insert(k, l);
                }
                b = lines.join(&b'\n');
            }
            Mutation::SwapLines(x, y) => {
                let mut lines: Vec<Vec<u8>> =
                    b.split(|c| *c == b'\n').map(|l| l.to_vec()).collect();
                let n = lines.len();
                lines.swap(x % n, y % n);
                b = lines.join(&b'\n');
            }
            Mutation::Insert(p, ins) => {
                let p = p % (b.len() + 1);
                b.splice(p..p, ins.iter().copied());
            }
            Mutation::Replace(p, c) => {
                if !b.is_empty() {
                    let p = p % b.len();
                    b[p] = *c;
                }
            }
            Mutation::Truncate(p) => {
                let p = p % (b.len() + 1);
                b.truncate(p);
            }
        }
    }
    b
}

/// A message is one line, not empty, and bounded once shortened as the binary does.
fn assert_one_line(msg: &str) {
    let shown = lvwind::io::shorten(&lvwind::io::one_line(msg));
    assert!(!shown.trim().is_empty());
    assert!(!shown.contains('\n'), "{shown}");
    assert!(shown.len() < 2000, "{} characters: {shown}", shown.len());
}

/// A short flight: a few seconds of the same physics.
fn short_options() -> FlightOptions {
    FlightOptions {
        time_limit_s: 3.0,
        sample_rate_hz: 10.0,
        ..FlightOptions::default()
    }
}

fn profile_base() -> impl Strategy<Value = Vec<u8>> {
    // a valid profile: a random number of rows, increasing altitudes, a random header
    (
        prop::sample::select(vec![
            "altitude_ft,speed_ft_s,direction_deg",
            "altitude_m,speed_m_s,direction_deg",
            "altitude_ft,speed_kt,direction_deg",
            "altitude_m,u_m_s,v_m_s",
            "altitude_ft,u_kt,v_kt",
        ]),
        prop::collection::vec((1.0f64..2000.0, 0.0f64..120.0, 0.0f64..360.0), 2..40),
        any::<bool>(),
    )
        .prop_map(|(header, rows, meta)| {
            let mut t = String::new();
            if meta {
                t.push_str("# name: fuzz\n# site: nowhere\n");
            }
            t.push_str(header);
            t.push('\n');
            let mut h = 0.0;
            for (dh, s, d) in rows {
                h += dh;
                t.push_str(&format!("{h:.1},{s:.2},{d:.1}\n"));
            }
            t.into_bytes()
        })
}

fn check_profile(bytes: &[u8], fly_it: bool) {
    INPUTS.fetch_add(1, Ordering::Relaxed);
    let text = match lvwind::io::decode_text(bytes) {
        Ok(t) => t,
        Err(e) => return assert_one_line(&e.to_string()),
    };
    match lvwind::wind::parse_profile(&text, "fuzz.csv", "fuzz") {
        Err(e) => assert_one_line(&e.to_string()),
        Ok(p) => {
            ACCEPTED.fetch_add(1, Ordering::Relaxed);
            if fly_it {
                static V: std::sync::OnceLock<Vehicle> = std::sync::OnceLock::new();
                let v = V.get_or_init(Vehicle::default_booster);
                if let Err(e) = fly(v, Some(&p), &short_options()) {
                    assert_one_line(&e.to_string());
                }
            }
        }
    }
}

fn check_vehicle(bytes: &[u8], fly_it: bool) {
    INPUTS.fetch_add(1, Ordering::Relaxed);
    let text = match lvwind::io::decode_text(bytes) {
        Ok(t) => t,
        Err(e) => return assert_one_line(&e.to_string()),
    };
    match Vehicle::from_toml(&text, "fuzz.toml") {
        Err(e) => assert_one_line(&e.to_string()),
        Ok(v) => {
            ACCEPTED.fetch_add(1, Ordering::Relaxed);
            if fly_it {
                let o = FlightOptions {
                    time_limit_s: 2.0,
                    ..short_options()
                };
                if let Err(e) = fly(&v, None, &o) {
                    assert_one_line(&e.to_string());
                }
            }
        }
    }
}

fn check_synth(bytes: &[u8], index: u64, dir: &std::path::Path) {
    INPUTS.fetch_add(1, Ordering::Relaxed);
    let text = match lvwind::io::decode_text(bytes) {
        Ok(t) => t,
        Err(e) => return assert_one_line(&e.to_string()),
    };
    match lvwind::wind::synth::SynthModel::from_toml(&text, "fuzz.toml") {
        Err(e) => assert_one_line(&e.to_string()),
        Ok(m) => {
            ACCEPTED.fetch_add(1, Ordering::Relaxed);
            let g = lvwind::wind::synth::generate(&m, 7, index);
            let path = dir.join(format!("p-{index}.csv"));
            for units in [lvwind::units::UnitSystem::Us, lvwind::units::UnitSystem::Si] {
                lvwind::wind::io::csv::write_profile(&g.profile, &path, units).unwrap();
                // every profile synth writes is one lvwind reads back
                if let Err(e) = lvwind::wind::load_profile(&path) {
                    panic!("model {text}\nwrote a profile lvwind rejects: {e}");
                }
            }
        }
    }
}

/// The seed of CI's share: fixed, so that a submission fails only on its own change; a
/// failure it finds is kept as a regression case. `LVWIND_FUZZ_SEED=N` draws another set
/// (the long budget draws a new one each run and prints it).
const CI_SEED: u64 = 20_261_223;

/// The seed of this run: `LVWIND_FUZZ_SEED`, else `default`.
fn seed(default: u64) -> u64 {
    match std::env::var("LVWIND_FUZZ_SEED") {
        Ok(s) => s
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("LVWIND_FUZZ_SEED={s}: not a whole number")),
        Err(_) => default,
    }
}

/// A runner of `cases` inputs drawn from `seed` (printed, so that a failure can be drawn again
/// with `LVWIND_FUZZ_SEED`); `what` names the harness.
fn runner_from(cases: u32, seed: u64, what: &str) -> TestRunner {
    eprintln!(
        "fuzz {what}: {cases} inputs from seed {seed} (LVWIND_FUZZ_SEED={seed} draws them again)"
    );
    let mut bytes = [0u8; 32];
    for (i, b) in bytes.iter_mut().enumerate() {
        *b = seed.to_le_bytes()[i % 8] ^ (i as u8);
    }
    TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &bytes),
    )
}

/// CI's runner: [`CI_SEED`] unless `LVWIND_FUZZ_SEED` says otherwise.
fn runner(cases: u32, what: &str) -> TestRunner {
    runner_from(cases, seed(CI_SEED), what)
}

fn run_profiles(cases: u32, fly_every: usize, seed: u64) {
    let n = AtomicUsize::new(0);
    runner_from(cases, seed, "profiles")
        .run(
            &(profile_base(), prop::collection::vec(mutation(), 0..5)),
            |(base, ms)| {
                let k = n.fetch_add(1, Ordering::Relaxed);
                check_profile(&mutate(&base, &ms), k % fly_every == 0);
                Ok(())
            },
        )
        .unwrap();
}

fn run_vehicles(cases: u32, fly_every: usize, seed: u64) {
    let base = lvwind::vehicle::DEFAULT_BOOSTER_TOML.as_bytes().to_vec();
    let n = AtomicUsize::new(0);
    runner_from(cases, seed, "vehicles")
        .run(&prop::collection::vec(mutation(), 1..4), |ms| {
            let k = n.fetch_add(1, Ordering::Relaxed);
            check_vehicle(&mutate(&base, &ms), k % fly_every == 0);
            Ok(())
        })
        .unwrap();
}

fn run_synth(cases: u32, seed: u64) {
    let base = lvwind::wind::synth::DEFAULT_MODEL_TOML.as_bytes().to_vec();
    let d = common::TempDir::new("fuzz-synth");
    runner_from(cases, seed, "synth models")
        .run(
            &(prop::collection::vec(mutation(), 1..4), 0u64..1000),
            |(ms, i)| {
                check_synth(&mutate(&base, &ms), i, d.path());
                Ok(())
            },
        )
        .unwrap();
}

/// The shipped soundings: the Wyoming TEXT:LIST file and the ARM netCDF-3 file.
fn shipped_sounding(name: &str) -> Vec<u8> {
    std::fs::read(common::shipped(&format!("real/{name}"))).expect("a shipped sounding")
}

/// A sounding's bytes: read as a file of either format is, and each accepted one
/// becomes a profile (or one line of error); every rejection is one line.
fn check_sounding(bytes: Vec<u8>, name: &str) {
    INPUTS.fetch_add(1, Ordering::Relaxed);
    let o = lvwind::wind::io::LoadOptions::default();
    match lvwind::wind::io::read_sounding(bytes, name, "fuzz", &o) {
        Err(e) => assert_one_line(&e.to_string()),
        Ok(_) => {
            ACCEPTED.fetch_add(1, Ordering::Relaxed);
        }
    }
}

fn run_soundings(cases: u32, seed: u64) {
    let wyoming = shipped_sounding("oun-20110522-12z-wyoming.txt");
    let arm = shipped_sounding("sgpsondewnpnC1.b1.20190101.053200.cdf");
    runner_from(cases, seed, "soundings (Wyoming text, ARM bytes)")
        .run(
            &(any::<bool>(), prop::collection::vec(mutation(), 1..4)),
            |(is_arm, ms)| {
                if is_arm {
                    // byte edits only: the line and number edits of text mean little in
                    // netCDF, where the header's counts and offsets are the hostile part
                    let bytes: Vec<Mutation> = ms
                        .into_iter()
                        .filter(|m| {
                            matches!(
                                m,
                                Mutation::Insert(..)
                                    | Mutation::Replace(..)
                                    | Mutation::Truncate(_)
                            )
                        })
                        .collect();
                    // most edits aimed at the header (the first 4 kB), where they matter
                    let aimed: Vec<Mutation> = bytes
                        .into_iter()
                        .map(|m| match m {
                            Mutation::Replace(p, b) => Mutation::Replace(p % 4096, b),
                            Mutation::Insert(p, b) => Mutation::Insert(p % 4096, b),
                            m => m,
                        })
                        .collect();
                    check_sounding(mutate(&arm, &aimed), "fuzz.cdf");
                } else {
                    check_sounding(mutate(&wyoming, &ms), "fuzz.txt");
                }
                Ok(())
            },
        )
        .unwrap();
}

/// The case syntax of `compare --case`: generated from its items and mutated; a case is
/// parsed, or refused in one line.
fn run_cases(cases: u32, seed: u64) {
    let item = prop::sample::select(vec![
        "profile=profiles/trail-c.csv",
        "calm",
        "rigid",
        "no-slosh",
        "no-bending",
        "wind-scale=0.5",
        "wind-scale=nan",
        "set.control.rate_gain_s=0.4",
        "set.control.rate_gain_s=[1,2]",
        "set.=1",
        "vehicle=",
        "=",
        "",
        ",",
        "label:",
        "set.structure.modes=99",
    ]);
    runner_from(cases, seed, "case syntax")
        .run(
            &(
                prop::collection::vec(item, 0..5),
                prop::collection::vec(mutation(), 0..3),
            ),
            |(items, ms)| {
                INPUTS.fetch_add(1, Ordering::Relaxed);
                let text = format!("c:{}", items.join(","));
                let text = String::from_utf8_lossy(&mutate(text.as_bytes(), &ms)).into_owned();
                match lvwind::study::parse_case(&text) {
                    Err(e) => assert_one_line(&e.to_string()),
                    Ok(_) => {
                        ACCEPTED.fetch_add(1, Ordering::Relaxed);
                    }
                }
                Ok(())
            },
        )
        .unwrap();
}

/// The failures the long budget found, kept as regression cases (each with its seed).
#[test]
fn fuzz_regressions() {
    // seed 1798031952908236021 (synth models): a model with its grid top at 300,000 ft wrote
    // a profile to 91.4 km that the new height bound (60 km then) refused
    let d = common::TempDir::new("fuzz-regressions");
    let p = d.write(
        "top.csv",
        "altitude_ft,speed_ft_s,direction_deg\n0,0,270\n150000,80,270\n300000,10,270\n",
    );
    if let Err(e) = lvwind::wind::load_profile(&p) {
        panic!("a profile to synth's grid top is refused: {e}");
    }
}

#[test]
fn fuzz_soundings() {
    run_soundings(400, seed(CI_SEED));
}

#[test]
fn fuzz_case_syntax() {
    run_cases(300, seed(CI_SEED));
}

#[test]
fn fuzz_profile_files() {
    run_profiles(1200, 10, seed(CI_SEED));
}

#[test]
fn fuzz_vehicle_files() {
    run_vehicles(300, 10, seed(CI_SEED));
}

#[test]
fn fuzz_synth_models() {
    run_synth(500, seed(CI_SEED));
}

/// Through the binary: exit code 0 or 2, and on 2 exactly one line on stderr.
#[test]
fn fuzz_through_the_binary() {
    let d = common::TempDir::new("fuzz-cli");
    let vehicle = lvwind::vehicle::DEFAULT_BOOSTER_TOML.as_bytes().to_vec();
    let k = AtomicUsize::new(0);
    runner(200, "through the binary")
        .run(
            &(
                profile_base(),
                prop::collection::vec(mutation(), 0..4),
                any::<bool>(),
            ),
            |(base, ms, as_vehicle)| {
                let i = k.fetch_add(1, Ordering::Relaxed);
                let (name, args) = if as_vehicle {
                    let name = format!("v{i}.toml");
                    d.write(&name, mutate(&vehicle, &ms[..ms.len().min(2)]));
                    (name.clone(), vec!["vehicle".to_string(), name])
                } else {
                    let name = format!("p{i}.csv");
                    d.write(&name, mutate(&base, &ms));
                    (name.clone(), vec!["profile".to_string(), name])
                };
                let r = common::lvwind_in(d.path(), &args);
                prop_assert!(
                    matches!(r.code, Some(0) | Some(2)),
                    "{args:?}: {:?} {}",
                    r.code,
                    r.stderr
                );
                if r.code == Some(2) {
                    prop_assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
                    prop_assert!(r.stderr.contains(&name), "{}", r.stderr);
                }
                Ok(())
            },
        )
        .unwrap();
}

/// The long budget: 100,000 generated inputs (60,000 profiles, 8,000 vehicles, 15,000
/// models, 12,000 soundings, 5,000 cases; a vehicle costs about 40 ms to prepare, a profile
/// 0.4 ms), on two threads.
#[test]
#[ignore]
fn fuzz_long_budget() {
    let start = std::time::Instant::now();
    // a new draw each run unless LVWIND_FUZZ_SEED repeats one (the seed is printed)
    let fresh = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(1, |d| d.as_nanos() as u64);
    let s = seed(fresh);
    let a = std::thread::spawn(move || {
        run_profiles(60_000, 50, s);
        run_synth(15_000, s ^ 1);
        run_cases(5_000, s ^ 3);
    });
    let b = std::thread::spawn(move || {
        run_vehicles(8_000, 50, s ^ 2);
        run_soundings(12_000, s ^ 4);
    });
    a.join().unwrap();
    b.join().unwrap();
    eprintln!(
        "fuzz long budget: {} inputs ({} accepted) in {:.1} s, no panic",
        INPUTS.load(Ordering::Relaxed),
        ACCEPTED.load(Ordering::Relaxed),
        start.elapsed().as_secs_f64()
    );
}

/// The options of `lvwind stability` through the library: analysis times (lists with
/// repeats, NaN, negative and huge values, or an interval), the steps of the linearization
/// and the flight's options; each analysis is done, or refused in one line (a short calm
/// flight, so that a case costs a few tens of milliseconds).
#[test]
fn fuzz_stability_options() {
    use lvwind::linear::{analyse, AnalysisOptions, Times};
    let time = prop_oneof![
        4 => 0.0f64..12.0,
        1 => prop::sample::select(vec![f64::NAN, -1.0, 1e300, f64::INFINITY, 0.0, 10.0]),
    ];
    let times = prop_oneof![
        3 => prop::collection::vec(time, 0..6).prop_map(Times::At),
        1 => prop::sample::select(vec![0.0, 0.05, 0.1, 2.5, 100.0, f64::NAN, -3.0]).prop_map(Times::Every),
    ];
    let step = prop::sample::select(vec![1e-5, 1e-4, 0.0, -1e-5, 0.2, f64::NAN, 1e-12]);
    let max_step = prop::sample::select(vec![0.05, 1e-12, 0.0, 10.0, f64::INFINITY]);
    let v = Vehicle::default_booster();
    runner(60, "stability options")
        .run(
            &(times, step.clone(), step, max_step),
            |(times, s1, s2, ms)| {
                INPUTS.fetch_add(1, Ordering::Relaxed);
                let flight = FlightOptions {
                    time_limit_s: 12.0,
                    max_step_s: ms,
                    ..FlightOptions::default()
                };
                let options = AnalysisOptions {
                    relative_step: s1,
                    second_relative_step: s2,
                    ..AnalysisOptions::default()
                };
                match analyse(&v, None, &flight, &times, &options) {
                    Ok(_) => {
                        ACCEPTED.fetch_add(1, Ordering::Relaxed);
                    }
                    Err(e) => assert_one_line(&e.to_string()),
                }
                Ok(())
            },
        )
        .unwrap();
}
