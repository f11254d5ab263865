//! Real soundings: the ARM sondewnpn netCDF-3 file and the University of Wyoming TEXT:LIST
//! file shipped in profiles/real/, read directly and through `lvwind convert`, checked
//! against independent decodings and hand computations; the sounding's atmosphere against
//! the file's own pressure and temperature; malformed variants of both formats.

use crate::common::{lvwind, ok, one_line_error, TempDir};
use lvwind::environment::AtmosphereModel;
use lvwind::flight::{fly, FlightOptions};
use lvwind::vehicle::Vehicle;
use lvwind::wind::io::{load_sounding, LoadOptions, SoundingFormat};
use serde_json::Value;
use std::ffi::OsStr;
use std::path::{Path, PathBuf};

const ARM: &str = "sgpsondewnpnC1.b1.20190101.053200.cdf";
const WYOMING: &str = "oun-20110522-12z-wyoming.txt";

/// `lvwind profile FILE` refuses the file at `p`: exit 2 and one line on stderr that names
/// `name` and holds every one of `words`.
fn profile_refuses(p: &Path, name: &str, words: &[&str]) {
    let r = lvwind([OsStr::new("profile"), p.as_os_str()]);
    assert_eq!(r.code, Some(2), "{name}: {}", r.stderr);
    let line = one_line_error(&r, name);
    assert!(line.contains(name), "{line}");
    for w in words {
        assert!(line.contains(w), "{name}: '{w}' not in {line}");
    }
}

fn real(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("profiles/real")
        .join(name)
}

fn read(name: &str) -> lvwind::wind::io::Sounding {
    load_sounding(&real(name), &LoadOptions::default()).expect("the shipped file reads")
}

/// The ARM file as flown: its 10.3 m/s wind at the pad would put the vehicle beyond 30 deg
/// of angle of attack at lift-off, so the levels below 100 m are dropped and the wind is
/// ramped from zero at the pad (`--ramp-below 100`); the Wyoming file as read.
fn read_for_flight(name: &str) -> lvwind::wind::io::Sounding {
    let o = LoadOptions {
        ramp_below_m: (name == ARM).then_some(100.0),
        ..Default::default()
    };
    load_sounding(&real(name), &o).expect("the shipped file reads")
}

/// The command-line options of [`read_for_flight`].
fn flight_args(name: &str) -> Vec<&'static OsStr> {
    if name == ARM {
        vec![OsStr::new("--ramp-below"), OsStr::new("100")]
    } else {
        vec![]
    }
}

/// The ARM launch level, alt at record 0, as stored (a float).
const ARM_ELEVATION: f32 = 314.8;

#[test]
fn arm_winds_equal_an_independent_decoding_at_the_first_middle_and_last_levels() {
    // Typed from scipy.io.netcdf_file (scipy's own netCDF-3 reader) on the same file:
    //   f = netcdf_file(path, mmap=False); v = f.variables
    //   [np.float32(v[k][i]) for k in ('alt', 'u_wind', 'v_wind')] for i in (0, 2088, 4175)
    let expected: [(usize, f32, f32, f32); 3] = [
        (0, 314.8, 4.02453, -9.4812),
        (2088, 13267.3, 43.892197, 34.292347),
        (4175, 24569.5, 8.718303, -4.2521987),
    ];
    let s = read(ARM);
    assert_eq!(s.report.format, SoundingFormat::Arm);
    assert_eq!(s.report.levels_in_file, 4176);
    // no level is flagged bad or blank in this file (scipy: every qc_ flag of alt, u_wind,
    // v_wind, pres, tdry, dp is zero and no value equals -9999)
    assert_eq!(s.report.levels_used, 4176, "{:?}", s.report.dropped);
    let p = &s.profile;
    for (i, alt, u, v) in expected {
        let h = f64::from(alt) - f64::from(ARM_ELEVATION);
        assert_eq!(p.altitudes_m()[i], h, "altitude at record {i}");
        assert_eq!(p.east_m_s()[i], f64::from(u), "u_wind at record {i}");
        assert_eq!(p.north_m_s()[i], f64::from(v), "v_wind at record {i}");
    }
    let r = &s.report.altitude_reference;
    assert_eq!(r.site_elevation_m, f64::from(ARM_ELEVATION));
    assert!(r.source.contains("launch level"), "{}", r.source);
    let m = &p.metadata;
    assert_eq!(m.date.as_deref(), Some("2019-01-01 05:32:00 UTC"));
    let site = m.site.as_deref().unwrap_or("");
    assert!(
        site.contains("Lamont, Oklahoma") && site.contains("36.61 N") && site.contains("97.49 W"),
        "{site}"
    );
    let source = m.source.as_deref().unwrap_or("");
    assert!(
        source.contains("sgpsondewnpnC1.b1")
            && source.contains("P3120796")
            && source.contains("RS41-SGP"),
        "{source}"
    );
    assert_eq!(s.report.thermodynamic_levels, 4176);
    assert_eq!(s.report.humidity_levels, 4176);
    // a fine sounding: no gap, no spike, the first level on the pad, but a 10.3 m/s wind there
    let checks: Vec<&str> = s.report.warnings.iter().map(|w| w.check.as_str()).collect();
    assert_eq!(checks, vec!["surface-wind"], "{:?}", s.report.warnings);
    assert_eq!(s.report.warnings[0].location, "record 0");
}

#[test]
fn arm_winds_equal_scipy_at_every_level() {
    let Some(py) = crate::common::python_with("scipy.io, numpy", "arm winds") else {
        return;
    };
    let script = "import sys, numpy as np\nfrom scipy.io import netcdf_file\nf = netcdf_file(sys.argv[1], 'r', mmap=False)\nv = f.variables\nfor a, u, w in zip(v['alt'][:], v['u_wind'][:], v['v_wind'][:]):\n    print(repr(float(a)), repr(float(u)), repr(float(w)))\n";
    let out = std::process::Command::new(&py)
        .args(["-c", script])
        .arg(real(ARM))
        .output()
        .expect("python runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<[f64; 3]> = text
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    let s = read(ARM);
    let p = &s.profile;
    assert_eq!(rows.len(), p.len());
    for (i, [alt, u, v]) in rows.iter().enumerate() {
        assert_eq!(p.altitudes_m()[i], alt - rows[0][0], "alt at record {i}");
        assert_eq!(p.east_m_s()[i], *u, "u_wind at record {i}");
        assert_eq!(p.north_m_s()[i], *v, "v_wind at record {i}");
    }
}

#[test]
fn wyoming_knots_and_geopotential_metres_arrive_in_m_s_and_geometric_metres() {
    // By hand: z = r0 H / (r0 - H), r0 = 6,356,766 m; the pad is the station's first level,
    // H = 345 m' -> z = 6356766 * 345 / 6356421 = 345.01873 m; 1 knot = 1852/3600 m/s;
    // a wind of speed W from direction d blows toward (u, v) = (-W sin d, -W cos d).
    //   line 8:  345 m', 180 deg, 7 kt  -> h = 0,            W = 3.601111, (u, v) = (0, 3.601111)
    //   line 18: 1454 m', 210 deg, 37 kt -> z = 1454.33265, h = 1109.31393, W = 19.034444,
    //            (u, v) = (19.034444 * 0.5, 19.034444 * 0.8660254) = (9.517222, 16.484312)
    //   line 77: 16410 m', 200 deg, 20 kt -> z = 16452.47208, h = 16107.45335, W = 10.288889,
    //            (u, v) = (10.288889 * 0.3420201, 10.288889 * 0.9396926) = (3.519007, 9.668393)
    let expected = [
        (0usize, 0.0, 0.0, 3.601111),
        (10, 1109.31393, 9.517222, 16.484312),
        (69, 16107.45335, 3.519007, 9.668393),
    ];
    let s = read(WYOMING);
    assert_eq!(s.report.format, SoundingFormat::Wyoming);
    // 71 rows: line 7 (1000 hPa, 36 m, below the station) has no wind
    assert_eq!(s.report.levels_in_file, 71);
    assert_eq!(s.report.levels_used, 70);
    let dropped: Vec<(usize, Vec<String>)> = s
        .report
        .dropped
        .iter()
        .map(|d| (d.count, d.locations.clone()))
        .collect();
    assert_eq!(dropped, vec![(1, vec!["line 7".to_string()])]);
    let p = &s.profile;
    for (i, h, u, v) in expected {
        assert!(
            (p.altitudes_m()[i] - h).abs() < 1e-5,
            "h[{i}] = {}",
            p.altitudes_m()[i]
        );
        assert!(
            (p.east_m_s()[i] - u).abs() < 1e-6,
            "u[{i}] = {}",
            p.east_m_s()[i]
        );
        assert!(
            (p.north_m_s()[i] - v).abs() < 1e-6,
            "v[{i}] = {}",
            p.north_m_s()[i]
        );
    }
    let r = &s.report.altitude_reference;
    assert!(r.geopotential_converted);
    assert!((r.site_elevation_m - 345.01873).abs() < 1e-5);
    assert!(r.source.contains("line 8"), "{}", r.source);
    assert_eq!(p.metadata.site.as_deref(), Some("72357 OUN Norman"));
    assert_eq!(p.metadata.date.as_deref(), Some("2011-05-22 12:00 UTC"));
    // mandatory and significant levels: wide gaps are warned about (7620 -> 8839 m' is the widest)
    let gaps: Vec<_> = s
        .report
        .warnings
        .iter()
        .filter(|w| w.check == "gap")
        .collect();
    assert!(!gaps.is_empty());
    assert!(gaps.iter().any(|w| w.location == "line 46"), "{gaps:?}");
    // with --site-elevation the pad moves, and levels below it are dropped
    let s2 = load_sounding(
        &real(WYOMING),
        &LoadOptions {
            site_elevation_m: Some(500.0),
            ..Default::default()
        },
    )
    .unwrap();
    assert!((s2.profile.altitudes_m()[0] - (610.05853 - 500.0)).abs() < 1e-4);
    assert_eq!(s2.report.altitude_reference.source, "--site-elevation");
    // a repeated row (a balloon that did not rise) is dropped and reported, the next row kept
    let text = std::fs::read_to_string(real(WYOMING)).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut repeated = lines[..20].join("\n");
    repeated.push('\n');
    repeated.push_str(&lines[19..].join("\n"));
    let d = TempDir::new("repeated-row");
    let p = d.write("repeated.txt", repeated);
    let s3 = load_sounding(&p, &LoadOptions::default()).unwrap();
    assert_eq!(s3.report.levels_used, 70);
    let last = s3.report.dropped.last().unwrap();
    assert_eq!(last.locations, vec!["line 21".to_string()]);
    assert!(
        last.reason.contains("not above the highest level"),
        "{}",
        last.reason
    );
}

fn flight_options(atmosphere: AtmosphereModel) -> FlightOptions {
    let mut o = FlightOptions::default();
    o.model.atmosphere = atmosphere;
    o
}

#[test]
fn a_flight_through_each_file_equals_the_flight_through_its_converted_csv() {
    let v = Vehicle::default_booster();
    let d = TempDir::new("convert");
    for name in [ARM, WYOMING] {
        let out = d.path().join(format!("{name}.csv"));
        let real_path = real(name);
        let mut argv = vec![
            OsStr::new("convert"),
            real_path.as_os_str(),
            OsStr::new("--out"),
            out.as_os_str(),
        ];
        argv.extend(flight_args(name));
        let text = ok(lvwind(&argv), "convert");
        assert!(text.contains("wrote"), "{text}");
        let csv = std::fs::read_to_string(&out).unwrap();
        assert!(
            csv.contains("# method: converted by lvwind convert from"),
            "{csv}"
        );
        assert!(csv.contains("altitude_m,u_m_s,v_m_s,pressure_pa,temperature_k,dewpoint_k"));
        let direct = read_for_flight(name);
        let converted = load_sounding(&out, &LoadOptions::default()).unwrap();
        assert_eq!(converted.report.format, SoundingFormat::Csv);
        assert_eq!(
            direct.profile.altitudes_m(),
            converted.profile.altitudes_m()
        );
        for atmosphere in [AtmosphereModel::Sounding, AtmosphereModel::Standard] {
            let o = flight_options(atmosphere);
            let a = fly(&v, Some(&direct.profile), &o).unwrap();
            let b = fly(&v, Some(&converted.profile), &o).unwrap();
            assert_eq!(a.samples.len(), b.samples.len(), "{name}");
            assert!(
                a.samples == b.samples,
                "{name} {atmosphere:?}: the flights differ"
            );
        }
    }
    // and through the command line: the same peaks in summary.json
    let peaks = |profile: &Path, extra: Vec<&OsStr>, tag: &str| -> Value {
        let o = d.path().join(tag);
        let mut argv = vec![
            OsStr::new("run"),
            OsStr::new("--profile"),
            profile.as_os_str(),
            OsStr::new("--atmosphere"),
            OsStr::new("sounding"),
            OsStr::new("--no-record"),
            OsStr::new("--no-compare"),
            OsStr::new("--out"),
            o.as_os_str(),
        ];
        argv.extend(extra);
        ok(lvwind(&argv), "run");
        let s: Value =
            serde_json::from_str(&std::fs::read_to_string(o.join("summary.json")).unwrap())
                .unwrap();
        s
    };
    let a = peaks(&real(ARM), flight_args(ARM), "direct");
    let b = peaks(&d.path().join(format!("{ARM}.csv")), vec![], "converted");
    assert_eq!(a["peak_bending_moment_n_m"], b["peak_bending_moment_n_m"]);
    assert_eq!(a["peak_dynamic_pressure_pa"], b["peak_dynamic_pressure_pa"]);
    let r = &a["sounding"]["altitude_reference"];
    assert_eq!(
        r["site_elevation_m"].as_f64(),
        Some(f64::from(ARM_ELEVATION))
    );
    assert!(a["sounding"]["atmosphere"]
        .as_str()
        .unwrap()
        .starts_with("sounding"));
}

/// Saturation vapour pressure (Pa) at `t_c` (C), Bolton (1980).
fn bolton(t_c: f64) -> f64 {
    611.2 * (17.67 * t_c / (t_c + 243.5)).exp()
}

#[test]
fn with_the_sounding_atmosphere_q_and_mach_come_from_the_files_pressure_and_temperature() {
    // Typed from scipy.io.netcdf_file on the ARM file: records (alt m, pres hPa, tdry C, dp C)
    // bracketing 2, 7 and 12 km above the pad.
    let pairs: [[(f32, f32, f32, f32); 2]; 3] = [
        [
            (2308.5, 765.96, 0.86, -13.18),
            (2315.3, 765.4, 0.83, -13.29),
        ],
        [
            (7313.2, 395.86, -30.05, -53.54),
            (7320.2, 395.47, -30.12, -53.53),
        ],
        [
            (12313.6, 185.49, -55.37, -81.94),
            (12320.7, 185.31, -55.3, -81.95),
        ],
    ];
    let s = read_for_flight(ARM);
    let v = Vehicle::default_booster();
    let t = fly(
        &v,
        Some(&s.profile),
        &flight_options(AtmosphereModel::Sounding),
    )
    .unwrap();
    let r_air = 8314.32 / 28.9644; // J/(kg K)
    let elevation = f64::from(ARM_ELEVATION);
    for [lo, hi] in pairs {
        let h0 = f64::from(lo.0) - elevation;
        let h1 = f64::from(hi.0) - elevation;
        let x = t
            .samples
            .iter()
            .find(|x| x.altitude_m >= h0 && x.altitude_m <= h1)
            .unwrap_or_else(|| panic!("no sample between {h0} and {h1} m"));
        // by hand: T linear, ln p linear, e linear between the two levels;
        // rho = p / (R T_v), T_v = T / (1 - (e/p)(1 - 0.622)), a = sqrt(1.4 R T)
        let f = (x.altitude_m - h0) / (h1 - h0);
        let lerp = |a: f64, b: f64| a + f * (b - a);
        let temp = lerp(f64::from(lo.2), f64::from(hi.2)) + 273.15;
        let p = lerp(
            (f64::from(lo.1) * 100.0).ln(),
            (f64::from(hi.1) * 100.0).ln(),
        )
        .exp();
        let e = lerp(bolton(f64::from(lo.3)), bolton(f64::from(hi.3)));
        let tv = temp / (1.0 - e / p * (1.0 - 0.62198));
        let rho = p / (r_air * tv);
        let a = (1.4 * r_air * temp).sqrt();
        let q = 0.5 * rho * x.airspeed_m_s * x.airspeed_m_s;
        let mach = x.airspeed_m_s / a;
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        println!(
            "h {:.1} m: q flight {:.2} Pa, hand {q:.2} Pa ({:+.2e}); Mach flight {:.5}, hand {mach:.5} ({:+.2e})",
            x.altitude_m,
            x.dynamic_pressure_pa,
            x.dynamic_pressure_pa / q - 1.0,
            x.mach,
            x.mach / mach - 1.0
        );
        assert!(
            rel(x.dynamic_pressure_pa, q) < 0.005,
            "q at {:.0} m: flight {} Pa, by hand {q} Pa",
            x.altitude_m,
            x.dynamic_pressure_pa
        );
        assert!(
            rel(x.mach, mach) < 0.005,
            "Mach at {:.0} m: flight {}, by hand {mach}",
            x.altitude_m,
            x.mach
        );
        // and the standard atmosphere would not pass: its q differs by more than 1 % here
        let std = lvwind::environment::atmosphere::state(x.altitude_m).unwrap();
        let q_std = 0.5 * std.density_kg_m3 * x.airspeed_m_s * x.airspeed_m_s;
        println!(
            "   US76 would give q {q_std:.2} Pa ({:+.2} %)",
            100.0 * (q_std / q - 1.0)
        );
        assert!(rel(q_std, q) > 0.01, "US76 q {q_std} vs measured {q}");
    }
}

/// A small ARM-like netCDF-3 file written with the netcdf3 crate: `vars` are (name, data,
/// units) on the unlimited dimension `time`; `globals` are text attributes.
enum Data {
    F32(Vec<f32>),
    I32(Vec<i32>),
}

fn write_nc(path: &Path, n: usize, vars: &[(&str, Data, &str)], globals: &[(&str, &str)]) {
    use netcdf3::{DataSet, FileWriter, Version};
    let mut ds = DataSet::new();
    ds.set_unlimited_dim("time", n).unwrap();
    for (k, v) in globals {
        ds.add_global_attr_string(k, v).unwrap();
    }
    for (name, data, units) in vars {
        match data {
            Data::F32(_) => ds.add_var_f32(name, &["time"]).unwrap(),
            Data::I32(_) => ds.add_var_i32(name, &["time"]).unwrap(),
        }
        ds.add_var_attr_string(name, "units", units).unwrap();
    }
    let mut w = FileWriter::create_new(path).unwrap();
    w.set_def(&ds, Version::Classic, 0).unwrap();
    for (name, data, _) in vars {
        match data {
            Data::F32(v) => w.write_var_f32(name, v).unwrap(),
            Data::I32(v) => w.write_var_i32(name, v).unwrap(),
        }
    }
    w.close().unwrap();
}

fn good_arm_vars() -> Vec<(&'static str, Data, &'static str)> {
    vec![
        ("alt", Data::F32(vec![300.0, 400.0, 500.0, 600.0]), "m"),
        ("u_wind", Data::F32(vec![1.0, 2.0, 3.0, 4.0]), "m/s"),
        ("v_wind", Data::F32(vec![0.0, 1.0, 2.0, 3.0]), "m/s"),
        ("pres", Data::F32(vec![980.0, 968.0, 957.0, 946.0]), "hPa"),
        ("tdry", Data::F32(vec![10.0, 9.3, 8.7, 8.0]), "C"),
    ]
}

fn with(
    mut vars: Vec<(&'static str, Data, &'static str)>,
    name: &'static str,
    data: Data,
    units: &'static str,
) -> Vec<(&'static str, Data, &'static str)> {
    vars.retain(|v| v.0 != name);
    vars.push((name, data, units));
    vars
}

#[test]
fn malformed_soundings_give_one_line_errors_naming_the_file_and_the_level_or_variable() {
    let d = TempDir::new("malformed-soundings");
    let arm = std::fs::read(real(ARM)).unwrap();
    let wy = std::fs::read_to_string(real(WYOMING)).unwrap();
    let wy_lines: Vec<&str> = wy.lines().collect();
    let edit_line = |n: usize, f: &dyn Fn(&str) -> String| -> String {
        let mut out = String::new();
        for (i, l) in wy_lines.iter().enumerate() {
            out.push_str(&if i + 1 == n { f(l) } else { l.to_string() });
            out.push('\n');
        }
        out
    };
    // a good synthetic file reads (so the variants below fail for their one fault)
    let good = d.path().join("good.cdf");
    write_nc(&good, 4, &good_arm_vars(), &[]);
    ok(
        lvwind([OsStr::new("profile"), good.as_os_str()]),
        "the good synthetic ARM file",
    );

    let mut cases: Vec<(PathBuf, Vec<&str>, Vec<&str>)> = Vec::new();
    let mut case = |name: &str, bytes: Vec<u8>, args: &[&'static str], words: &[&'static str]| {
        let p = d.write(name, bytes);
        cases.push((p, args.to_vec(), words.to_vec()));
    };
    // netCDF
    case(
        "truncated-data.cdf",
        arm[..arm.len() * 3 / 5].to_vec(),
        &[],
        &["variable '", "truncated"],
    );
    case(
        "truncated-header.cdf",
        arm[..3000].to_vec(),
        &[],
        &["header", "truncated"],
    );
    case(
        "hdf5.cdf",
        b"\x89HDF\r\n\x1a\n\0\0\0\0".to_vec(),
        &[],
        &["netCDF-4"],
    );
    let mut garbage = b"CDF\x01".to_vec();
    garbage.extend_from_slice(b"altitude_m,u_m_s,v_m_s\n0,1,2\n100,2,3\n");
    case("mixed-netcdf-csv.cdf", garbage, &[], &["header"]);
    let mut write_variant = |name: &str,
                             vars: Vec<(&'static str, Data, &'static str)>,
                             n: usize,
                             words: &[&'static str]| {
        let p = d.path().join(name);
        write_nc(&p, n, &vars, &[("qc_bit_1_assessment", "Bad")]);
        cases.push((p, vec![], words.to_vec()));
    };
    write_variant(
        "u-wind-int.cdf",
        with(
            good_arm_vars(),
            "u_wind",
            Data::I32(vec![1, 2, 3, 4]),
            "m/s",
        ),
        4,
        &["'u_wind'", "type int"],
    );
    let mut no_alt = good_arm_vars();
    no_alt.retain(|v| v.0 != "alt");
    write_variant("no-alt.cdf", no_alt, 4, &["'alt'", "missing"]);
    write_variant(
        "alt-km.cdf",
        with(
            good_arm_vars(),
            "alt",
            Data::F32(vec![0.3, 0.4, 0.5, 0.6]),
            "km",
        ),
        4,
        &["'alt'", "'km'"],
    );
    write_variant(
        "qc-all-bad.cdf",
        with(
            good_arm_vars(),
            "qc_u_wind",
            Data::I32(vec![1, 1, 1, 1]),
            "unitless",
        ),
        4,
        &["qc_u_wind", "at least two"],
    );
    write_variant(
        "sinks.cdf",
        with(
            good_arm_vars(),
            "alt",
            Data::F32(vec![300.0, 1400.0, 800.0, 1500.0]),
            "m",
        ),
        4,
        &["record 2", "sank"],
    );
    write_variant(
        "wind-500.cdf",
        with(
            good_arm_vars(),
            "u_wind",
            Data::F32(vec![1.0, 2.0, 500.0, 4.0]),
            "m/s",
        ),
        4,
        &["record 2", "u_wind"],
    );
    write_variant(
        "pres-negative.cdf",
        with(
            good_arm_vars(),
            "pres",
            Data::F32(vec![980.0, -5.0, 957.0, 946.0]),
            "hPa",
        ),
        4,
        &["record 1", "pres"],
    );
    // Wyoming
    let mut case = |name: &str, text: String, args: &[&'static str], words: &[&'static str]| {
        let p = d.write(name, text);
        cases.push((p, args.to_vec(), words.to_vec()));
    };
    // SKNT of line 18 moved two characters to the left, across the column boundary
    case(
        "shifted.txt",
        edit_line(18, &|l| l.replacen("    210     37", "    210   37  ", 1)),
        &[],
        &[":18:", "shifted"],
    );
    case(
        "non-numeric.txt",
        edit_line(18, &|l| l.replacen("     37", "    abc", 1)),
        &[],
        &[":18:", "SKNT", "not a number"],
    );
    case(
        "empty.txt",
        wy_lines[..6].join("\n") + "\n",
        &[],
        &[":7:", "no data rows"],
    );
    case(
        "no-sknt.txt",
        edit_line(4, &|l| l.replacen("SKNT", "SPED", 1)),
        &[],
        &[":4:", "SKNT"],
    );
    case(
        "wrong-unit.txt",
        edit_line(5, &|l| l.replacen("knot", " m/s", 1)),
        &[],
        &[":5:", "SKNT", "m/s"],
    );
    case(
        "direction-400.txt",
        edit_line(18, &|l| l.replacen("    210 ", "    400 ", 1)),
        &[],
        &[":18:", "DRCT"],
    );
    case(
        "sinks.txt",
        edit_line(29, &|l| l.replacen("  4267 ", "  3267 ", 1)),
        &[],
        &[":29:", "sank"],
    );
    // a Wyoming table whose rows were turned into CSV
    let csv_rows: String = wy_lines[..6].join("\n")
        + "\n"
        + &wy_lines[7..]
            .iter()
            .map(|l| l.split_whitespace().collect::<Vec<_>>().join(","))
            .collect::<Vec<_>>()
            .join("\n");
    case("mixed-wyoming-csv.txt", csv_rows, &[], &[":7:", "column"]);
    // an lvwind CSV header over Wyoming rows
    case(
        "mixed-csv-wyoming.csv",
        format!("altitude_m,u_m_s,v_m_s\n{}\n", wy_lines[7..].join("\n")),
        &[],
        &[":2:", "fields"],
    );
    case(
        "csv-bad-pressure.csv",
        "altitude_m,u_m_s,v_m_s,pressure_hpa,temperature_c\n0,1,2,980,10\n100,2,3,hPa,9\n".into(),
        &[],
        &[":3:", "pressure_hpa", "not a number"],
    );
    // forced formats that do not fit
    case(
        "forced-arm.txt",
        wy.clone(),
        &["--format", "arm"],
        &["not a netCDF-3 file"],
    );
    case(
        "forced-wyoming.csv",
        "altitude_m,u_m_s,v_m_s\n0,1,2\n100,2,3\n".into(),
        &["--format", "wyoming"],
        &["no University of Wyoming table header"],
    );
    assert!(cases.len() >= 15, "{}", cases.len());
    for (path, args, words) in &cases {
        let mut argv: Vec<&OsStr> = vec![OsStr::new("profile"), path.as_os_str()];
        argv.extend(args.iter().map(OsStr::new));
        let run = lvwind(&argv);
        let what = path.file_name().unwrap().to_string_lossy().into_owned();
        assert_eq!(
            run.code,
            Some(2),
            "{what}: exit {:?}\n{}{}",
            run.code,
            run.stdout,
            run.stderr
        );
        let line = one_line_error(&run, &what);
        assert!(line.contains(&path.display().to_string()), "{what}: {line}");
        for w in words {
            assert!(line.contains(w), "{what}: '{w}' not in: {line}");
        }
    }
}

#[test]
fn soundings_fly_through_run_profile_batch_and_gust() {
    let d = TempDir::new("sounding-commands");
    let arm = real(ARM);
    let wy = real(WYOMING);
    // profile: the report says what was read and dropped
    let out = ok(lvwind([OsStr::new("profile"), wy.as_os_str()]), "profile");
    assert!(out.contains("70 of 71 levels used"), "{out}");
    assert!(
        out.contains("dropped 1 level(s), no wind (blank DRCT or SKNT): line 7"),
        "{out}"
    );
    assert!(out.contains("converted to geometric"), "{out}");
    // gust on a sounding
    let g = d.path().join("gusted.csv");
    ok(
        lvwind([
            OsStr::new("gust"),
            arm.as_os_str(),
            OsStr::new("--amplitude"),
            OsStr::new("10"),
            OsStr::new("--thickness"),
            OsStr::new("500"),
            OsStr::new("--centre"),
            OsStr::new("8000"),
            OsStr::new("--out"),
            g.as_os_str(),
        ]),
        "gust",
    );
    assert!(g.exists());
    // batch over the Wyoming file read directly and the ARM file converted with its ramp,
    // with the measured air
    let c = d.path().join("arm.csv");
    ok(
        lvwind([
            OsStr::new("convert"),
            arm.as_os_str(),
            OsStr::new("--ramp-below"),
            OsStr::new("100"),
            OsStr::new("--out"),
            c.as_os_str(),
        ]),
        "convert",
    );
    let b = d.path().join("batch");
    let out = ok(
        lvwind([
            OsStr::new("batch"),
            c.as_os_str(),
            wy.as_os_str(),
            OsStr::new("--atmosphere"),
            OsStr::new("sounding"),
            OsStr::new("--out"),
            b.as_os_str(),
        ]),
        "batch",
    );
    assert!(
        out.contains("flew 2 profiles") && out.contains("0 failed"),
        "{out}"
    );
    // and the ARM file read directly, without the ramp, lifts off into its surface wind:
    // the batch row fails (exit 1) and says why
    let run = lvwind([
        OsStr::new("batch"),
        arm.as_os_str(),
        OsStr::new("--out"),
        d.path().join("b2").as_os_str(),
    ]);
    assert_eq!(run.code, Some(1), "{}{}", run.stdout, run.stderr);
    // --atmosphere sounding with a profile that has no measured air is refused
    let run = lvwind([
        OsStr::new("run"),
        OsStr::new("--profile"),
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("profiles/trail-c.csv")
            .as_os_str(),
        OsStr::new("--atmosphere"),
        OsStr::new("sounding"),
        OsStr::new("--no-record"),
        OsStr::new("--out"),
        d.path().join("x").as_os_str(),
    ]);
    assert_eq!(run.code, Some(2));
    let line = one_line_error(&run, "no measured air");
    assert!(
        line.contains("trail-c.csv") && line.contains("no pressure and temperature"),
        "{line}"
    );
    // run prints the reading and the atmosphere
    let o = d.path().join("run");
    let out = ok(
        lvwind([
            OsStr::new("run"),
            OsStr::new("--profile"),
            wy.as_os_str(),
            OsStr::new("--atmosphere"),
            OsStr::new("sounding"),
            OsStr::new("--site-elevation"),
            OsStr::new("357"),
            OsStr::new("--no-record"),
            OsStr::new("--no-compare"),
            OsStr::new("--out"),
            o.as_os_str(),
        ]),
        "run",
    );
    assert!(
        out.contains("pad at 357.0 m above mean sea level (--site-elevation)"),
        "{out}"
    );
    assert!(
        out.contains("atmosphere: sounding: measured pressure and temperature"),
        "{out}"
    );
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(o.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        s["sounding"]["altitude_reference"]["site_elevation_m"].as_f64(),
        Some(357.0)
    );
    assert_eq!(
        s["sounding"]["altitude_reference"]["geopotential_converted"],
        Value::Bool(true)
    );
}

#[test]
fn arm_levels_flagged_bad_or_blank_are_dropped_and_reported_indeterminate_ones_kept() {
    let d = TempDir::new("arm-qc");
    let p = d.path().join("qc.cdf");
    let vars = vec![
        (
            "alt",
            Data::F32(vec![300.0, 310.0, 320.0, 330.0, 340.0, 350.0]),
            "m",
        ),
        (
            "u_wind",
            Data::F32(vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]),
            "m/s",
        ),
        (
            "v_wind",
            Data::F32(vec![0.0, 1.0, 2.0, -9999.0, 3.0, 4.0]),
            "m/s",
        ),
        // bit 4 (8) is assessed Indeterminate, bit 1 (1) Bad
        ("qc_u_wind", Data::I32(vec![0, 8, 1, 0, 9, 0]), "unitless"),
    ];
    write_nc(
        &p,
        6,
        &vars,
        &[
            ("qc_bit_1_assessment", "Bad"),
            ("qc_bit_4_assessment", "Indeterminate"),
        ],
    );
    let s = load_sounding(&p, &LoadOptions::default()).unwrap();
    assert_eq!(s.report.levels_in_file, 6);
    assert_eq!(s.report.levels_used, 3);
    let dropped: Vec<(String, Vec<String>)> = s
        .report
        .dropped
        .iter()
        .map(|d| (d.reason.clone(), d.locations.clone()))
        .collect();
    assert_eq!(
        dropped,
        vec![
            (
                "flagged bad by qc_u_wind".to_string(),
                vec!["record 2".to_string(), "record 4".to_string()]
            ),
            (
                "blank u_wind/v_wind (missing value)".to_string(),
                vec!["record 3".to_string()]
            ),
        ]
    );
    assert_eq!(s.profile.altitudes_m(), &[0.0, 10.0, 50.0]);
    assert!(
        s.report
            .notes
            .iter()
            .any(|n| n.contains("qc_u_wind: 1 level(s) flagged Indeterminate only, kept")),
        "{:?}",
        s.report.notes
    );
    // no pressure or temperature: --atmosphere sounding is refused
    let run = lvwind([
        OsStr::new("run"),
        OsStr::new("--profile"),
        p.as_os_str(),
        OsStr::new("--atmosphere"),
        OsStr::new("sounding"),
        OsStr::new("--no-record"),
        OsStr::new("--out"),
        d.path().join("o").as_os_str(),
    ]);
    assert_eq!(run.code, Some(2));
    let line = one_line_error(&run, "no air");
    assert!(
        line.contains("qc.cdf") && line.contains("no pressure and temperature"),
        "{line}"
    );
}

#[test]
fn the_wyoming_web_page_with_its_html_and_station_block_reads_too() {
    // the TEXT:LIST page as the website serves it: the table inside <PRE>, the title in
    // <H2>, and the station information block (with the station elevation) after it
    let text = std::fs::read_to_string(real(WYOMING)).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let page = format!(
        "<HTML>\n<TITLE>University of Wyoming - Radiosonde Data</TITLE>\n<BODY BGCOLOR=\"white\">\n<H2>{}</H2>\n<PRE>\n{}\n</PRE><H3>Station information and sounding indices</H3><PRE>\n                         Station identifier: OUN\n                             Station number: 72357\n                          Station elevation: 357.0\n</PRE>\n</BODY></HTML>\n",
        lines[0],
        lines[2..].join("\n")
    );
    let d = TempDir::new("wyoming-html");
    let p = d.write("page.html", page);
    let s = load_sounding(&p, &LoadOptions::default()).unwrap();
    assert_eq!(s.report.format, SoundingFormat::Wyoming);
    assert_eq!(s.report.levels_in_file, 71);
    assert_eq!(s.profile.metadata.site.as_deref(), Some("72357 OUN Norman"));
    let r = &s.report.altitude_reference;
    // the station elevation, geopotential 357 m', converted like the heights
    assert!(
        (r.site_elevation_m - 357.020).abs() < 1e-3,
        "{}",
        r.site_elevation_m
    );
    assert!(r.source.contains("Station elevation"), "{}", r.source);
    // the 345 m' surface row (line 11 of the page) lies below a 357 m' pad: dropped
    assert!(
        s.report.dropped.iter().any(|d| d.reason
            == "below the pad (357 m, from the file's Station elevation, line 84)"
            && d.locations == vec!["line 11".to_string()]),
        "{:?}",
        s.report.dropped
    );
}

#[test]
fn batch_reads_soundings_with_the_same_options_as_run() {
    // both real files in one batch: formats detected, the ARM file's surface wind ramped
    // below 100 m as `run --ramp-below 100` does, and the peak the same as run's
    let dir = TempDir::new("batch-soundings");
    let out = dir.path().join("b");
    let arm = real("sgpsondewnpnC1.b1.20190101.053200.cdf");
    let wyo = real("oun-20110522-12z-wyoming.txt");
    ok(
        lvwind([
            OsStr::new("batch"),
            arm.as_os_str(),
            wyo.as_os_str(),
            OsStr::new("--ramp-below"),
            OsStr::new("100"),
            OsStr::new("--out"),
            out.as_os_str(),
        ]),
        "batch of soundings",
    );
    let csv = std::fs::read_to_string(out.join("batch.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "peak_bending_moment_n_m")
        .expect("a peak column");
    let row = csv.lines().find(|l| l.contains(".cdf")).unwrap();
    assert!(row.contains(",ok,"), "{row}");
    let batch_peak: f64 = row.split(',').nth(col).unwrap().parse().unwrap();
    let one = dir.path().join("one");
    ok(
        lvwind([
            OsStr::new("run"),
            OsStr::new("--profile"),
            arm.as_os_str(),
            OsStr::new("--ramp-below"),
            OsStr::new("100"),
            OsStr::new("--no-record"),
            OsStr::new("--out"),
            one.as_os_str(),
        ]),
        "run of the ARM file",
    );
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(one.join("summary.json")).unwrap()).unwrap();
    let run_peak = s["peak_bending_moment_n_m"]["value"].as_f64().unwrap();
    assert!(
        (batch_peak - run_peak).abs() <= 1e-9 * run_peak.abs(),
        "{batch_peak} {run_peak}"
    );
    // a forced format that does not fit is a bad profile in its row, named
    let out2 = dir.path().join("c");
    let r = lvwind([
        OsStr::new("batch"),
        wyo.as_os_str(),
        OsStr::new("--format"),
        OsStr::new("arm"),
        OsStr::new("--out"),
        out2.as_os_str(),
    ]);
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    let csv = std::fs::read_to_string(out2.join("batch.csv")).unwrap();
    assert!(
        csv.contains("failed") && csv.contains("bad profile"),
        "{csv}"
    );
}

/// The three formats of a sounding whose balloon burst below max q (about 11 km for the
/// booster): the shipped Wyoming table cut after its level at 3,096 m, a CSV profile to 3 km
/// and an ARM-like netCDF file to 8 km.
fn short_soundings(d: &TempDir) -> Vec<(&'static str, PathBuf)> {
    let wy = std::fs::read_to_string(real(WYOMING)).unwrap();
    let cut: Vec<&str> = wy
        .lines()
        .take_while(|l| !l.starts_with("  653.3"))
        .collect();
    let wyoming = d.write("short-wyoming.txt", cut.join("\n") + "\n");
    let csv = d.write(
        "short.csv",
        "altitude_m,speed_m_s,direction_deg\n0,0,270\n1000,10,270\n3000,20,270\n",
    );
    let arm = d.path().join("short-arm.cdf");
    let n = 81;
    let alt: Vec<f32> = (0..n).map(|i| 315.0 + 100.0 * i as f32).collect();
    let z = |i: usize| (alt[i] - alt[0]) as f64;
    let pres: Vec<f32> = (0..n)
        .map(|i| (1013.25 * (1.0 - 2.25577e-5 * (alt[i] as f64)).powf(5.25588)) as f32)
        .collect();
    let tdry: Vec<f32> = (0..n)
        .map(|i| (15.0 - 0.0065 * alt[i] as f64) as f32)
        .collect();
    let u: Vec<f32> = (0..n).map(|i| (30.0 * z(i) / 8000.0) as f32).collect();
    write_nc(
        &arm,
        n,
        &[
            ("alt", Data::F32(alt.clone()), "m"),
            ("u_wind", Data::F32(u), "m/s"),
            ("v_wind", Data::F32(vec![0.0; n]), "m/s"),
            ("pres", Data::F32(pres), "hPa"),
            ("tdry", Data::F32(tdry), "C"),
        ],
        &[],
    );
    vec![("wyoming", wyoming), ("csv", csv), ("arm", arm)]
}

#[test]
fn a_sounding_that_stops_below_max_q_is_flagged_and_left_out_of_the_statistics() {
    // flown to the top of the data (the default), each flight stops with its dynamic
    // pressure still rising: not a load case; with the last wind held above the top, max q
    // meets a wind nobody measured: not a load case either. run exits 0 with the warning,
    // batch marks the rows and leaves them out of its statistics.
    let d = TempDir::new("short-soundings");
    let files = short_soundings(&d);
    for (format, path) in &files {
        for hold in [false, true] {
            let mut args: Vec<&OsStr> = vec![
                OsStr::new("run"),
                OsStr::new("--profile"),
                path.as_os_str(),
                OsStr::new("--no-compare"),
                OsStr::new("--no-record"),
                OsStr::new("--json"),
                OsStr::new("--out"),
            ];
            let out = d.path().join(format!("o-{format}-{hold}"));
            args.push(out.as_os_str());
            if hold {
                args.extend([OsStr::new("--above-top"), OsStr::new("hold")]);
            }
            let s: Value = serde_json::from_str(&ok(lvwind(&args), format)).unwrap();
            let w = s["warnings"].as_array().unwrap();
            let short: Vec<&Value> = w
                .iter()
                .filter(|w| w["kind"] == "not-a-load-case")
                .collect();
            assert_eq!(short.len(), 1, "{format} hold={hold}: {w:?}");
            let m = short[0]["message"].as_str().unwrap();
            assert!(m.contains("the profile ends at"), "{format}: {m}");
            let q = s["peak_dynamic_pressure_pa"]["value"].as_f64().unwrap();
            assert!(
                q > 10_000.0,
                "{format}: {q} Pa is above the earlier check's floor"
            );
            if hold {
                assert!(m.contains("below max q"), "{m}");
            } else {
                assert_eq!(s["stop"], "profile-top");
                assert!(m.contains("still rising"), "{m}");
                // the peak q is the last sample's: the flight never passed max q
                assert_eq!(
                    s["peak_dynamic_pressure_pa"]["time_s"], s["final_time_s"],
                    "{format}"
                );
            }
        }
    }
    // a batch of the three and a full profile: three rows marked, the statistics of one
    let b = d.path().join("b");
    let mut args: Vec<&OsStr> = vec![OsStr::new("batch")];
    for (_, p) in &files {
        args.push(p.as_os_str());
    }
    let trail = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/trail-c.csv");
    args.extend([
        trail.as_os_str(),
        OsStr::new("--stats"),
        OsStr::new("--out"),
        b.as_os_str(),
    ]);
    let r = lvwind(&args);
    let csv =
        std::fs::read_to_string(b.join("batch.csv")).unwrap_or_else(|_| panic!("{}", r.stderr));
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 4, "{csv}");
    for r in &rows {
        let expected = if r.contains("trail-c") {
            ",ok,"
        } else {
            ",warning,"
        };
        assert!(r.contains(expected), "{r}");
    }
    let stats: Value =
        serde_json::from_str(&std::fs::read_to_string(b.join("stats.json")).unwrap()).unwrap();
    assert_eq!(stats["not_load_cases"], 3, "{stats}");
    for q in stats["quantities"].as_array().unwrap() {
        assert_eq!(q["flights"], 1, "{q}");
    }
}

#[test]
fn readers_name_what_a_file_is_and_refuse_a_cut_table_or_a_header_claiming_too_much() {
    let d = TempDir::new("reader-messages");
    let wy = std::fs::read_to_string(real(WYOMING)).unwrap();
    let lines: Vec<&str> = wy.lines().collect();
    // after the level at 5,770 m: the cut was at 5.8 km
    let k = 1 + lines
        .iter()
        .position(|l| l.split_whitespace().nth(1) == Some("5770"))
        .unwrap();
    let with_line = |extra: &str| {
        let mut v: Vec<&str> = lines.clone();
        v.insert(k, extra);
        v.join("\n") + "\n"
    };
    let header = format!("{}\n{}", lines[3], lines[4]);
    let two_stations = wy.clone() + "\n" + &wy;
    let cases: Vec<(&str, Vec<u8>, Vec<&str>)> = vec![
        (
            "blank.txt",
            with_line("").into_bytes(),
            vec!["line", "read whole"],
        ),
        (
            "comment.txt",
            with_line("Note: a comment").into_bytes(),
            vec!["read whole"],
        ),
        (
            "header.txt",
            with_line(&header).into_bytes(),
            vec!["PRES", "read whole"],
        ),
        (
            "two.txt",
            two_stations.into_bytes(),
            vec!["two soundings in one file"],
        ),
        (
            "page.txt",
            b"<!DOCTYPE html>\n<html><body>Sorry, the server is busy.</body></html>\n".to_vec(),
            vec!["HTML page"],
        ),
        (
            "magic.cdf",
            b"CDX\x01\0\0\0\0\0\0\0\0".to_vec(),
            vec!["binary file", "43 44 58 01"],
        ),
        (
            "v9.cdf",
            b"CDF\x09\0\0\0\0".to_vec(),
            vec!["unknown version", "0x09"],
        ),
        (
            // the dimension list claims 2^31 dimensions in a file of 16 bytes
            "dims.cdf",
            b"CDF\x01\0\0\0\0\0\0\0\x0a\x80\0\0\0".to_vec(),
            vec!["corrupt netCDF-3 header", "2147483648 dimensions"],
        ),
    ];
    for (name, bytes, words) in cases {
        profile_refuses(&d.write(name, bytes), name, &words);
    }
    // the shipped file, and the web page around it, still read whole
    ok(
        lvwind([OsStr::new("profile"), real(WYOMING).as_os_str()]),
        "shipped",
    );
}

#[test]
fn physical_bounds_and_unit_slips_are_refused_in_every_format() {
    let d = TempDir::new("bounds");
    let csv = |rows: &str| format!("altitude_m,speed_m_s,direction_deg{rows}");
    let wy = std::fs::read_to_string(real(WYOMING)).unwrap();
    let files: Vec<(&str, String)> = vec![
        (
            "hot.csv",
            (csv(",temperature_k\n") + "0,1,270,5000\n1000,10,270,280\n"),
        ),
        (
            "hpa.csv",
            (csv(",pressure_pa\n") + "0,1,270,1013\n1000,10,270,900\n"),
        ),
        (
            "km.csv",
            (csv("\n") + "0,1,270\n4,10,270\n8,10,270\n12,10,270\n16,10,270\n"),
        ),
        ("jet.csv", (csv("\n") + "0,1,270\n1000,1200,270\n")),
        ("station.txt", (wy + "Station elevation: -3450.0\n")),
    ];
    // an ARM file with its heights in km under a units attribute of m, and one with its
    // pressures in Pa under hPa
    let n = 20;
    let km: Vec<f32> = (0..n).map(|i| 0.315 + 0.4 * i as f32).collect();
    let m: Vec<f32> = km.iter().map(|k| 1000.0 * k).collect();
    let pres_hpa: Vec<f32> = m
        .iter()
        .map(|&h| (1013.25 * (1.0 - 2.25577e-5 * h as f64).powf(5.25588)) as f32)
        .collect();
    let pres_pa: Vec<f32> = pres_hpa.iter().map(|p| 100.0 * p).collect();
    let vars = |alt: Vec<f32>, pres: Vec<f32>| {
        vec![
            ("alt", Data::F32(alt), "m"),
            ("u_wind", Data::F32(vec![1.0; n]), "m/s"),
            ("v_wind", Data::F32(vec![0.0; n]), "m/s"),
            ("pres", Data::F32(pres), "hPa"),
            ("tdry", Data::F32(vec![5.0; n]), "C"),
        ]
    };
    write_nc(
        &d.path().join("km.cdf"),
        n,
        &vars(km, pres_hpa.clone()),
        &[],
    );
    write_nc(&d.path().join("pa.cdf"), n, &vars(m, pres_pa), &[]);
    for (name, text) in files {
        d.write(name, text);
    }
    let all = [
        ("hot.csv", vec![":2:", "5000 K", "Celsius read as kelvin"]),
        (
            "hpa.csv",
            vec![":2:", "1013 Pa", "101325 Pa", "hPa read as Pa"],
        ),
        ("km.csv", vec!["span only 16.0 m", "km read as metres"]),
        ("jet.csv", vec![":3:", "1200 m/s", "beyond any wind"]),
        (
            "station.txt",
            vec!["-3448 m", "Station elevation", "not an elevation on Earth"],
        ),
        ("km.cdf", vec!["span only 7.6 m", "km read as metres"]),
        (
            "pa.cdf",
            vec!["record 0", "97597.640625 hPa is outside 0 to 1,100 hPa"],
        ),
    ];
    for (name, words) in all {
        profile_refuses(&d.path().join(name), name, &words);
    }
}
