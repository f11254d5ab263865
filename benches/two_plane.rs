//! Benchmark of the flight in both planes (`cargo bench --bench two_plane`, criterion): the
//! flexible booster through the shipped ARM sounding (Lamont, 2019-01-01, 4,176 levels,
//! ramped to calm below 100 m), flown in the pitch plane with the azimuth component and in
//! both planes with the vector wind. A two-plane flight must cost at most 1.6 times the
//! pitch-plane flight: before the criterion measurement the bench flies 11 pairs (one of
//! each after the other) and fails when the median of the pairs' ratios is over 1.6. The
//! figures are in `target/criterion/two_plane/`.

use criterion::{criterion_group, criterion_main, Criterion};
use lvwind::flight::{fly, FlightOptions};
use lvwind::vehicle::Vehicle;
use lvwind::wind::io::{load_sounding, LoadOptions};
use lvwind::wind::WindMode;
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

fn options(mode: WindMode) -> FlightOptions {
    let mut o = FlightOptions::default();
    o.model.wind_mode = mode;
    o
}

fn flights(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("profiles/real/sgpsondewnpnC1.b1.20190101.053200.cdf");
    let o = LoadOptions {
        ramp_below_m: Some(100.0),
        ..LoadOptions::default()
    };
    let profile = load_sounding(&path, &o)
        .expect("the shipped ARM file")
        .profile;
    let v = Vehicle::default_booster();
    let pitch = options(WindMode::Azimuth { azimuth_deg: 90.0 });
    let both = options(WindMode::Vector { azimuth_deg: 90.0 });
    // the flights in pairs, one of each after the other, so that a machine whose speed
    // drifts (a shared virtual machine's does, by tens of percent from one second to the
    // next) slows both of a pair alike: the median of the pairs' ratios, and each kind's
    // median time
    let time = |o: &FlightOptions| {
        let start = Instant::now();
        fly(&v, Some(&profile), o).expect("flies");
        start.elapsed().as_secs_f64()
    };
    let median = |mut x: Vec<f64>| {
        x.sort_by(f64::total_cmp);
        x[x.len() / 2]
    };
    let pairs: Vec<(f64, f64)> = (0..11).map(|_| (time(&pitch), time(&both))).collect();
    let ratio = median(pairs.iter().map(|(a, b)| b / a).collect());
    let (one, two) = (
        median(pairs.iter().map(|p| p.0).collect()),
        median(pairs.iter().map(|p| p.1).collect()),
    );
    println!(
        "ARM sounding, flexible: pitch plane {:.1} ms, both planes {:.1} ms (medians of 11); median ratio of the 11 pairs {ratio:.2} (limit 1.6)",
        one * 1e3,
        two * 1e3,
    );
    assert!(
        ratio <= 1.6,
        "a two-plane flight costs {ratio:.2} times a pitch-plane flight, over 1.6"
    );
    let mut g = c.benchmark_group("two_plane");
    g.sample_size(10);
    g.bench_function("ARM sounding, pitch plane (azimuth)", |b| {
        b.iter(|| fly(&v, Some(black_box(&profile)), &pitch).expect("flies"))
    });
    g.bench_function("ARM sounding, both planes (vector)", |b| {
        b.iter(|| fly(&v, Some(black_box(&profile)), &both).expect("flies"))
    });
    g.finish();
}

criterion_group!(benches, flights);
criterion_main!(benches);
