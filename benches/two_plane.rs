//! Benchmark of the flight in both planes (`cargo bench --bench two_plane`, criterion): the
//! flexible booster through the shipped ARM sounding (Lamont, 2019-01-01, 4,176 levels,
//! ramped to calm below 100 m), flown in the pitch plane with the azimuth component and in
//! both planes with the vector wind. A two-plane flight must cost at most 1.6 times the
//! pitch-plane flight: before the criterion measurement the bench flies each 7 times and
//! fails when the ratio of their medians is over 1.6. The figures are in
//! `target/criterion/two_plane/`.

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
    let median = |o: &FlightOptions| {
        let mut t: Vec<f64> = (0..7)
            .map(|_| {
                let start = Instant::now();
                fly(&v, Some(&profile), o).expect("flies");
                start.elapsed().as_secs_f64()
            })
            .collect();
        t.sort_by(f64::total_cmp);
        t[3]
    };
    let (one, two) = (median(&pitch), median(&both));
    println!(
        "ARM sounding, flexible: pitch plane {:.1} ms, both planes {:.1} ms, ratio {:.2} (limit 1.6)",
        one * 1e3,
        two * 1e3,
        two / one
    );
    assert!(
        two / one <= 1.6,
        "a two-plane flight costs {:.2} times a pitch-plane flight, over 1.6",
        two / one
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
