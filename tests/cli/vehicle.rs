//! Integration tests of `lvwind vehicle` that drive the real binary: the default booster's
//! design figures (lift-off T/W about 1.25, first bending mode about 2.0 Hz at lift-off and
//! 2.5 Hz at 90 s) from the embedded copy and from `assets/booster.toml`, and the loader's
//! one-line error for broken vehicle files. Each broken file is derived from the text of
//! `assets/booster.toml` by replacing, removing or adding lines, so the cases follow the
//! real file as its numbers change.

use crate::common::{lvwind, ok, one_line_error, TempDir};
use serde_json::Value;
use std::ffi::OsStr;
use std::path::Path;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn num(v: &Value, what: &str) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("{what}: expected a number, got {v}"))
}

/// The text of the shipped default vehicle.
fn booster_text() -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/booster.toml");
    std::fs::read_to_string(p).expect("cannot read assets/booster.toml")
}

/// The shipped default vehicle, parsed, to read names and numbers from.
fn booster() -> toml::Table {
    booster_text()
        .parse()
        .expect("assets/booster.toml is valid TOML")
}

/// The number at `key` of the table `t`.
fn f(t: &toml::Value, key: &str) -> f64 {
    let v = &t[key];
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .unwrap_or_else(|| panic!("{key} is not a number: {v}"))
}

/// The numbers of the array at `key` of the table `t`.
fn floats(t: &toml::Value, key: &str) -> Vec<f64> {
    t[key]
        .as_array()
        .unwrap_or_else(|| panic!("{key} is not an array"))
        .iter()
        .map(|v| {
            v.as_float()
                .or_else(|| v.as_integer().map(|i| i as f64))
                .unwrap()
        })
        .collect()
}

/// A TOML array of `xs`, every entry written as a float.
fn array(xs: &[f64]) -> String {
    let items: Vec<String> = xs.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

/// The 0-based line range (header, end) of the `nth` section whose header line is
/// `header` (`[structure]`, `[[tank]]`); the section ends at the next header.
fn section(text: &str, header: &str, nth: usize) -> (usize, usize) {
    let lines: Vec<&str> = text.lines().collect();
    let start = lines
        .iter()
        .enumerate()
        .filter(|(_, l)| l.trim() == header)
        .map(|(i, _)| i)
        .nth(nth)
        .unwrap_or_else(|| panic!("assets/booster.toml has no {header} number {nth}"));
    let end = (start + 1..lines.len())
        .find(|&i| lines[i].trim_start().starts_with('['))
        .unwrap_or(lines.len());
    (start, end)
}

/// The 0-based line of `key = ...` in a section ("" for the top level, before any header).
fn key_line(text: &str, header: &str, nth: usize, key: &str) -> usize {
    let lines: Vec<&str> = text.lines().collect();
    let (start, end) = if header.is_empty() {
        (
            0,
            (0..lines.len())
                .find(|&i| lines[i].trim_start().starts_with('['))
                .unwrap_or(lines.len()),
        )
    } else {
        section(text, header, nth)
    };
    (start..end)
        .find(|&i| {
            let l = lines[i].trim_start();
            l.strip_prefix(key)
                .is_some_and(|r| r.trim_start().starts_with('='))
        })
        .unwrap_or_else(|| panic!("assets/booster.toml has no {key} in {header} number {nth}"))
}

/// Joins `lines` back into a file with a final newline.
fn join(lines: &[String]) -> String {
    let mut s = lines.join("\n");
    s.push('\n');
    s
}

fn lines_of(text: &str) -> Vec<String> {
    text.lines().map(str::to_string).collect()
}

/// `text` with the line `key = ...` of a section replaced by `line`; also the 1-based
/// number of that line.
fn replace_line(text: &str, header: &str, nth: usize, key: &str, line: &str) -> (String, usize) {
    let i = key_line(text, header, nth, key);
    let mut lines = lines_of(text);
    lines[i] = line.to_string();
    (join(&lines), i + 1)
}

/// `text` with `key = value` in a section.
fn set(text: &str, header: &str, nth: usize, key: &str, value: &str) -> String {
    replace_line(text, header, nth, key, &format!("{key} = {value}")).0
}

/// `text` without the line `key = ...` of a section.
fn remove(text: &str, header: &str, nth: usize, key: &str) -> String {
    let i = key_line(text, header, nth, key);
    let mut lines = lines_of(text);
    lines.remove(i);
    join(&lines)
}

/// `text` with `line` added right after the header of a section; also its 1-based number.
fn add_after_header(text: &str, header: &str, nth: usize, line: &str) -> (String, usize) {
    let (start, _) = section(text, header, nth);
    let mut lines = lines_of(text);
    lines.insert(start + 1, line.to_string());
    (join(&lines), start + 2)
}

/// The (header, nth) and name of tank `i` / point mass `i`.
fn tank_name(doc: &toml::Table, i: usize) -> String {
    doc["tank"][i]["name"].as_str().unwrap().to_string()
}

fn point_name(doc: &toml::Table, i: usize) -> String {
    doc["point_mass"][i]["name"].as_str().unwrap().to_string()
}

#[test]
fn vehicle_embedded_default_shows_the_design_figures() {
    let out = ok(lvwind(["vehicle"]), "lvwind vehicle");
    let tw_line = out
        .lines()
        .find(|l| l.contains("lift-off thrust-to-weight"))
        .unwrap_or_else(|| panic!("no thrust-to-weight line in:\n{out}"));
    let tw: f64 = tw_line
        .split("lift-off thrust-to-weight")
        .nth(1)
        .and_then(|r| r.trim().split(';').next())
        .and_then(|x| x.trim().parse().ok())
        .unwrap_or_else(|| panic!("cannot read T/W from {tw_line:?}"));
    println!("text: T/W {tw}");
    assert!(rel(tw, 1.25) < 0.02, "T/W {tw}");

    // The table: t, mass, cg, I, then f1 ... (the labels hold spaces, so check their order).
    let lines: Vec<&str> = out.lines().collect();
    let h = lines
        .iter()
        .position(|l| l.trim_start().starts_with("t, s"))
        .unwrap_or_else(|| panic!("no table header in:\n{out}"));
    let header = lines[h];
    let order = ["t, s", "mass, kg", "cg, m", "I, kg m^2", "f1, Hz"];
    let pos: Vec<usize> = order
        .iter()
        .map(|k| {
            header
                .find(k)
                .unwrap_or_else(|| panic!("no {k:?} in {header:?}"))
        })
        .collect();
    assert!(pos.windows(2).all(|w| w[0] < w[1]), "{header}");
    let rows: Vec<Vec<f64>> = lines[h + 1..]
        .iter()
        .take_while(|l| !l.trim().is_empty())
        .map(|l| {
            l.split_whitespace()
                .map(|x| {
                    x.replace(",", "")
                        .parse()
                        .unwrap_or_else(|_| panic!("{x:?} in {l:?}"))
                })
                .collect()
        })
        .collect();
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(times, [0.0, 30.0, 60.0, 90.0], "default --at times");
    for (t, target) in [(0.0, 2.0), (90.0, 2.5)] {
        let row = rows.iter().find(|r| r[0] == t).unwrap();
        let f1 = row[4];
        println!("text: t = {t} s, f1 {f1} Hz");
        assert!(rel(f1, target) < 0.05, "t = {t}: f1 = {f1} Hz");
    }
    // Proportions: diameter 8.5 % and cone 15 % of the length.
    assert!(
        out.contains("(8.5 % of L)") && out.contains("(15.0 % of L)"),
        "{out}"
    );
}

#[test]
fn vehicle_booster_file_as_json_at_0_and_90_s() {
    let what = "lvwind vehicle assets/booster.toml --at 0,90 --json";
    let out = ok(
        lvwind(["vehicle", "assets/booster.toml", "--at", "0,90", "--json"]),
        what,
    );
    let j: Value = serde_json::from_str(&out).unwrap_or_else(|e| panic!("{what}: {e}:\n{out}"));
    let tw = num(&j["liftoff_thrust_to_weight"], "liftoff_thrust_to_weight");
    println!("json: T/W {tw}");
    assert!(rel(tw, 1.25) < 0.02, "T/W {tw}");
    let rows = j["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 2);
    let burn = num(&j["burn_time_s"], "burn_time_s");
    assert!(burn > 90.0);
    for (row, (t, target)) in rows.iter().zip([(0.0, 2.0), (90.0, 2.5)]) {
        assert_eq!(num(&row["time_s"], "time_s"), t);
        let f = row["bending_frequency_hz"].as_array().expect("frequencies");
        let f1 = num(&f[0], "f1");
        println!("json: t = {t} s, f1 {f1} Hz, mass {} kg", row["mass_kg"]);
        assert!(rel(f1, target) < 0.05, "t = {t}: f1 = {f1} Hz");
    }
    // The lift-off mass against the file's own numbers: structure (trapezoid of the
    // piecewise-linear table), point masses and propellant.
    let doc = booster();
    let s = toml::Value::Table(doc["structure"].as_table().unwrap().clone());
    let (x, m) = (floats(&s, "station_m"), floats(&s, "mass_per_length_kg_m"));
    let structure: f64 = (1..x.len())
        .map(|i| 0.5 * (m[i] + m[i - 1]) * (x[i] - x[i - 1]))
        .sum();
    let points: f64 = doc["point_mass"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| f(p, "mass_kg"))
        .sum();
    let propellant: f64 = doc["tank"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| f(t, "propellant_mass_kg"))
        .sum();
    let m0 = structure + points + propellant;
    assert!(rel(num(&rows[0]["mass_kg"], "mass_kg"), m0) < 1e-9);
    let thrust = f(&doc["propulsion"], "sea_level_thrust_n");
    assert!(rel(tw, thrust / (m0 * 9.806_65)) < 1e-9);

    // The embedded default is this file.
    let text = ok(
        lvwind(["vehicle", "--at", "0,90"]),
        "lvwind vehicle --at 0,90",
    );
    assert!(text.contains(&format!("lift-off thrust-to-weight {tw:.3};")));
}

/// A broken vehicle file: its text, the key (or `line N`) the error must name, and words
/// its message must contain.
struct Bad {
    name: &'static str,
    text: String,
    key: String,
    words: Vec<String>,
}

fn bad(name: &'static str, text: String, key: impl Into<String>, words: &[&str]) -> Bad {
    Bad {
        name,
        text,
        key: key.into(),
        words: words.iter().map(|w| w.to_string()).collect(),
    }
}

/// The broken files, each from the text of assets/booster.toml.
fn broken_files() -> Vec<Bad> {
    let text = booster_text();
    let doc = booster();
    let g = &doc["geometry"];
    let (length, diameter) = (f(g, "length_m"), f(g, "diameter_m"));
    let st = &doc["structure"];
    let stations = floats(st, "station_m");
    let ei = floats(st, "bending_stiffness_n_m2");
    let damping = floats(st, "damping_ratio");
    let tank0 = &doc["tank"][0];
    let tank1 = &doc["tank"][1];
    let (t0, t1) = (tank_name(&doc, 0), tank_name(&doc, 1));
    let p1 = point_name(&doc, 1);
    let pr = &doc["propulsion"];
    let last = stations.len() - 1;
    let tk = |i: usize, name: &str, k: &str| format!("tank[{i}] ({name}).{k}");
    let mut cases = Vec::new();

    // Values out of range, named by their key.
    cases.push(bad(
        "negative point mass",
        set(
            &text,
            "[[point_mass]]",
            1,
            "mass_kg",
            &format!("{:?}", -f(&doc["point_mass"][1], "mass_kg")),
        ),
        format!("point_mass[1] ({p1}).mass_kg"),
        &["must be greater than 0"],
    ));
    cases.push(bad(
        "negative structural mass",
        set(
            &text,
            "[structure]",
            0,
            "mass_per_length_kg_m",
            &array(&{
                let mut m = floats(st, "mass_per_length_kg_m");
                m[4] = -m[4];
                m
            }),
        ),
        "structure.mass_per_length_kg_m[4]",
        &["must be greater than 0"],
    ));
    cases.push(bad(
        "negative propellant",
        set(&text, "[[tank]]", 0, "propellant_mass_kg", "-1000.0"),
        tk(0, &t0, "propellant_mass_kg"),
        &["capacity"],
    ));
    cases.push(bad(
        "tank top above the nose",
        set(
            &text,
            "[[tank]]",
            1,
            "top_station_m",
            &format!("{:?}", length + 1.0),
        ),
        tk(1, &t1, "top_station_m"),
        &["on the body"],
    ));
    cases.push(bad(
        "tank top below its bottom",
        set(
            &text,
            "[[tank]]",
            0,
            "top_station_m",
            &format!("{:?}", f(tank0, "bottom_station_m") - 0.5),
        ),
        tk(0, &t0, "top_station_m"),
        &["above the bottom"],
    ));
    cases.push(bad(
        "tank wider than the body",
        set(
            &text,
            "[[tank]]",
            0,
            "radius_m",
            &format!("{:?}", 0.6 * diameter),
        ),
        tk(0, &t0, "radius_m"),
        &["inside the body"],
    ));
    cases.push(bad(
        "tanks overlap",
        set(
            &text,
            "[[tank]]",
            1,
            "bottom_station_m",
            &format!("{:?}", f(tank0, "top_station_m") - 1.0),
        ),
        tk(1, &t1, "bottom_station_m"),
        &["overlaps", &format!("tank[0] ({t0})")],
    ));
    cases.push(bad(
        "more propellant than the tank holds",
        set(
            &text,
            "[[tank]]",
            1,
            "propellant_mass_kg",
            &format!(
                "{:?}",
                2.0 * f(tank1, "density_kg_m3")
                    * std::f64::consts::PI
                    * f(tank1, "radius_m").powi(2)
                    * (f(tank1, "top_station_m") - f(tank1, "bottom_station_m"))
            ),
        ),
        tk(1, &t1, "propellant_mass_kg"),
        &["capacity"],
    ));
    let mut s2 = stations.clone();
    s2[2] = s2[1];
    cases.push(bad(
        "station table not increasing",
        set(&text, "[structure]", 0, "station_m", &array(&s2)),
        "structure.station_m[2]",
        &["strictly increasing"],
    ));
    let mut s0 = stations.clone();
    s0[0] = 0.5 * s0[1];
    cases.push(bad(
        "station table not from 0",
        set(&text, "[structure]", 0, "station_m", &array(&s0)),
        "structure.station_m[0]",
        &["must be 0"],
    ));
    cases.push(bad(
        "station table short of the nose",
        set(
            &text,
            "[geometry]",
            0,
            "length_m",
            &format!("{:?}", length + 1.0),
        ),
        format!("structure.station_m[{last}]"),
        &["must equal geometry.length_m"],
    ));
    let mut e0 = ei.clone();
    e0[3] = 0.0;
    cases.push(bad(
        "zero EI",
        set(
            &text,
            "[structure]",
            0,
            "bending_stiffness_n_m2",
            &array(&e0),
        ),
        "structure.bending_stiffness_n_m2[3]",
        &["must be greater than 0"],
    ));
    let mut en = ei.clone();
    en[0] = -en[0];
    cases.push(bad(
        "negative EI",
        set(
            &text,
            "[structure]",
            0,
            "bending_stiffness_n_m2",
            &array(&en),
        ),
        "structure.bending_stiffness_n_m2[0]",
        &["must be greater than 0"],
    ));
    // A near-hinge: EI 1e-3 N m^2 over the longest interval of the table (several beam
    // elements), so the beam has a third (near-)zero eigenvalue.
    let widest = (0..last)
        .max_by(|&a, &b| {
            (stations[a + 1] - stations[a]).total_cmp(&(stations[b + 1] - stations[b]))
        })
        .unwrap();
    let mut eh = ei.clone();
    eh[widest] = 1e-3;
    eh[widest + 1] = 1e-3;
    cases.push(bad(
        "a hinge in the structure",
        set(
            &text,
            "[structure]",
            0,
            "bending_stiffness_n_m2",
            &array(&eh),
        ),
        "structure.bending_stiffness_n_m2",
        &["free-free modes", "cannot be computed", "too weak"],
    ));
    cases.push(bad(
        "mixture ratio against the loads",
        set(
            &text,
            "[propulsion]",
            0,
            "mixture_ratio",
            &format!("{:?}", 1.5 * f(pr, "mixture_ratio")),
        ),
        "propulsion.mixture_ratio",
        &["loaded oxidizer/fuel ratio"],
    ));
    cases.push(bad(
        "too many modes",
        set(
            &set(&text, "[structure]", 0, "modes", "6"),
            "[structure]",
            0,
            "damping_ratio",
            &array(&[0.01; 6]),
        ),
        "structure.modes",
        &["1 to 5"],
    ));
    cases.push(bad(
        "no modes",
        set(
            &set(&text, "[structure]", 0, "modes", "0"),
            "[structure]",
            0,
            "damping_ratio",
            "[]",
        ),
        "structure.modes",
        &["1 to 5"],
    ));
    cases.push(bad(
        "a damping ratio short",
        set(
            &text,
            "[structure]",
            0,
            "damping_ratio",
            &array(&damping[..damping.len() - 1]),
        ),
        "structure.damping_ratio",
        &["one per mode"],
    ));
    cases.push(bad(
        "too few elements",
        set(&text, "[structure]", 0, "elements", "10"),
        "structure.elements",
        &["40 to 300"],
    ));
    cases.push(bad(
        "thrust below the weight",
        set(
            &text,
            "[propulsion]",
            0,
            "sea_level_thrust_n",
            &format!("{:?}", 0.7 * f(pr, "sea_level_thrust_n")),
        ),
        "propulsion.sea_level_thrust_n",
        &["thrust-to-weight", "must exceed 1"],
    ));
    cases.push(bad(
        "NaN length",
        set(&text, "[geometry]", 0, "length_m", "nan"),
        "geometry.length_m",
        &["NaN"],
    ));
    cases.push(bad(
        "gyro off the body",
        set(
            &text,
            "[control]",
            0,
            "rate_sensor_station_m",
            &format!("{:?}", length + 5.0),
        ),
        "control.rate_sensor_station_m",
        &["on the body"],
    ));
    let ca = floats(&doc["aerodynamics"], "axial_force_coefficient");
    cases.push(bad(
        "an aerodynamic table short",
        set(
            &text,
            "[aerodynamics]",
            0,
            "axial_force_coefficient",
            &array(&ca[..ca.len() - 1]),
        ),
        "aerodynamics.axial_force_coefficient",
        &["entries"],
    ));
    // The pitch program: a table and a kick together, or neither.
    let (both, _) = add_after_header(
        &text,
        "[control.pitch_program]",
        0,
        "time_s = [0.0, 10.0, 20.0]",
    );
    let (both, _) = add_after_header(
        &both,
        "[control.pitch_program]",
        0,
        "attitude_deg = [90.0, 90.0, 85.0]",
    );
    cases.push(bad(
        "pitch program with a table and a kick",
        both,
        "control.pitch_program",
        &["not both"],
    ));
    let neither = remove(
        &remove(&text, "[control.pitch_program]", 0, "kick_deg"),
        "[control.pitch_program]",
        0,
        "kick_duration_s",
    );
    cases.push(bad(
        "pitch program without a table or a kick",
        neither,
        "control.pitch_program",
        &["either"],
    ));
    cases.push(bad(
        "vertical rise beyond the burn",
        set(
            &text,
            "[control.pitch_program]",
            0,
            "vertical_until_s",
            "10000.0",
        ),
        "control.pitch_program.vertical_until_s",
        &["burn time"],
    ));

    // Errors of the file's form, named by their line.
    let (typo, n) = replace_line(
        &text,
        "[geometry]",
        0,
        "length_m",
        &format!("lenght_m = {length:?}"),
    );
    cases.push(bad(
        "misspelt key",
        typo,
        format!("line {n}"),
        &["unknown field `lenght_m`", "`length_m`"],
    ));
    let (typo, n) = replace_line(
        &text,
        "[[tank]]",
        1,
        "radius_m",
        &format!("radius = {:?}", f(tank1, "radius_m")),
    );
    cases.push(bad(
        "misspelt key in a tank",
        typo,
        format!("line {n}"),
        &["unknown field `radius`"],
    ));
    let mut sect = lines_of(&text);
    sect.push("[propulsoin]".to_string());
    let n = sect.len();
    sect.push("sea_level_thrust_n = 1.0".to_string());
    cases.push(bad(
        "unknown section",
        join(&sect),
        format!("line {n}"),
        &["unknown field `propulsoin`"],
    ));
    // A missing key: serde names it, the toml crate points at the table that lacks it.
    let (tank1_start, _) = section(&text, "[[tank]]", 1);
    cases.push(bad(
        "missing key",
        remove(&text, "[[tank]]", 1, "density_kg_m3"),
        format!("line {}", tank1_start + 1),
        &["missing field `density_kg_m3`"],
    ));
    let (quoted, n) = replace_line(
        &text,
        "[geometry]",
        0,
        "length_m",
        &format!("length_m = \"{length}\""),
    );
    cases.push(bad(
        "a string for a number",
        quoted,
        format!("line {n}"),
        &["invalid type: string", "expected f64"],
    ));
    let (fraction, n) = replace_line(&text, "[structure]", 0, "modes", "modes = 2.5");
    cases.push(bad(
        "a fraction for a count",
        fraction,
        format!("line {n}"),
        &["invalid type: floating point", "usize"],
    ));
    let (role, n) = replace_line(&text, "[[tank]]", 0, "role", "role = \"kerosene\"");
    cases.push(bad(
        "an unknown propellant role",
        role,
        format!("line {n}"),
        &["unknown variant `kerosene`"],
    ));
    let (dup, n) = add_after_header(&text, "[geometry]", 0, "length_m = 1.0");
    let dup_line = key_line(&text, "[geometry]", 0, "length_m") + 2;
    assert!(dup_line > n);
    cases.push(bad(
        "a key given twice",
        dup,
        format!("line {dup_line}"),
        &["duplicate key `length_m`"],
    ));
    let (header, n) = {
        let (s, _) = section(&text, "[geometry]", 0);
        let mut lines = lines_of(&text);
        lines[s] = "[geometry".to_string();
        (join(&lines), s + 1)
    };
    cases.push(bad(
        "an unclosed table header",
        header,
        format!("line {n}"),
        &["invalid table header"],
    ));
    let (unit, n) = replace_line(
        &text,
        "[geometry]",
        0,
        "diameter_m",
        &format!("diameter_m = {diameter} m"),
    );
    cases.push(bad(
        "a unit after a number",
        unit,
        format!("line {n}"),
        &["expected"],
    ));
    cases.push(bad(
        "an empty file",
        String::new(),
        "line 1",
        &["missing field `name`"],
    ));
    cases
}

/// Runs `lvwind vehicle` on the broken `case` and checks the one-line error.
fn check_bad(dir: &TempDir, i: usize, case: &Bad) -> String {
    let path = dir.write(&format!("case{i:02}.toml"), &case.text);
    let shown = path.display().to_string();
    let run = lvwind([OsStr::new("vehicle"), path.as_os_str()]);
    let what = format!("{} ({shown})", case.name);
    assert_eq!(
        run.code,
        Some(2),
        "{what}: exit code {:?}\nstdout:\n{}\nstderr:\n{}",
        run.code,
        run.stdout,
        run.stderr
    );
    assert!(run.stdout.is_empty(), "{what}: stdout {:?}", run.stdout);
    let line = one_line_error(&run, &what);
    let prefix = format!("lvwind: error: {shown}: {}: ", case.key);
    assert!(
        line.starts_with(&prefix),
        "{what}: expected the file and the key, {prefix:?}..., got\n{line}"
    );
    for w in &case.words {
        assert!(line.contains(w.as_str()), "{what}: no {w:?} in\n{line}");
    }
    line
}

#[test]
fn broken_vehicle_files_exit_2_with_one_line_naming_file_and_key() {
    let dir = TempDir::new("broken");
    let cases = broken_files();
    assert!(cases.len() >= 10);
    let mut names: Vec<&str> = cases.iter().map(|c| c.name).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), cases.len(), "case names must be distinct");
    for (i, case) in cases.iter().enumerate() {
        let line = check_bad(&dir, i, case);
        println!("{:>40}: {line}", case.name);
    }
}

#[test]
fn a_broken_vehicle_stops_lvwind_run_before_the_flight() {
    // `run --vehicle` loads through the same loader: the same single line, exit code 2.
    let dir = TempDir::new("run");
    let cases = broken_files();
    for (i, case) in cases.iter().enumerate().step_by(4) {
        let expected = check_bad(&dir, i, case);
        let path = dir.path().join(format!("case{i:02}.toml"));
        let out = dir.path().join(format!("out{i:02}"));
        let run = lvwind([
            OsStr::new("run"),
            OsStr::new("--vehicle"),
            path.as_os_str(),
            OsStr::new("--calm"),
            OsStr::new("--no-compare"),
            OsStr::new("--out"),
            out.as_os_str(),
        ]);
        assert_eq!(run.code, Some(2), "{}: {}", case.name, run.stderr);
        assert_eq!(one_line_error(&run, case.name), expected);
        assert!(!out.exists(), "{}: run wrote {}", case.name, out.display());
    }
}

#[test]
fn a_missing_vehicle_file_is_named() {
    let dir = TempDir::new("missing");
    let path = dir.path().join("no-such-vehicle.toml");
    let shown = path.display().to_string();
    let run = lvwind([OsStr::new("vehicle"), path.as_os_str()]);
    assert_eq!(run.code, Some(2), "{}", run.stderr);
    let line = one_line_error(&run, "missing file");
    assert!(
        line.starts_with(&format!("lvwind: error: {shown}: file: cannot read")),
        "{line}"
    );
}

/// EI of 1e-12 N m^2 everywhere: a structure with no meaningful stiffness. The loader
/// accepts it today (f1 about 6e-11 Hz, `lvwind vehicle` exits 0 and prints 0.000 Hz) and
/// the flight then diverges with exit code 1; it should be rejected as bad input.
#[test]
fn a_vehicle_without_stiffness_is_rejected() {
    let text = booster_text();
    let n = floats(&booster()["structure"], "bending_stiffness_n_m2").len();
    let weak = set(
        &text,
        "[structure]",
        0,
        "bending_stiffness_n_m2",
        &array(&vec![1e-12; n]),
    );
    let dir = TempDir::new("weak");
    check_bad(
        &dir,
        0,
        &bad(
            "EI 1e-12 everywhere",
            weak,
            "structure.bending_stiffness_n_m2",
            &[],
        ),
    );
}

/// `vehicle --pitch-program` prints a table, a row per point (issue 26: it printed two
/// 300-value single-line arrays): its times and attitudes are the JSON output's, and its
/// rate column is their difference quotient.
#[test]
fn the_pitch_program_prints_as_a_table() {
    let text = crate::common::ok(
        crate::common::lvwind(["vehicle", "--pitch-program"]),
        "vehicle --pitch-program",
    );
    let json: serde_json::Value = serde_json::from_str(&crate::common::ok(
        crate::common::lvwind(["vehicle", "--pitch-program", "--json"]),
        "vehicle --pitch-program --json",
    ))
    .unwrap();
    let points = json.as_array().unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(2)
        .map(|l| l.split_whitespace().collect())
        .collect();
    assert_eq!(rows.len(), points.len());
    assert!(text.lines().all(|l| l.len() < 120), "a line too long");
    for (i, (r, p)) in rows.iter().zip(points).enumerate() {
        let (t, th) = (
            p["time_s"].as_f64().unwrap(),
            p["attitude_deg"].as_f64().unwrap(),
        );
        assert!((r[0].parse::<f64>().unwrap() - t).abs() <= 0.005, "row {i}");
        assert!(
            (r[1].parse::<f64>().unwrap() - th).abs() <= 0.00005,
            "row {i}"
        );
        if let Some(q) = points.get(i + 1) {
            let rate =
                (q["attitude_deg"].as_f64().unwrap() - th) / (q["time_s"].as_f64().unwrap() - t);
            assert!(
                (r[2].parse::<f64>().unwrap() - rate).abs() <= 0.00005,
                "row {i}"
            );
        } else {
            assert_eq!(r[2], "-");
        }
    }
}
