//! Benchmark of `lvwind stability` (`cargo bench --bench stability`): the shipped booster
//! through trail C analysed at 0, 30, 60, 76 and 90 s (the reference flight to 90 s, five
//! linearizations with their step checks, eigenvalues, margins and frequency responses),
//! without and with the outputs (stability.json, the CSV matrices and stability.rrd).

use criterion::{criterion_group, criterion_main, Criterion};
use lvwind::flight::FlightOptions;
use lvwind::linear::{self, AnalysisOptions, Times};
use lvwind::vehicle::Vehicle;
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

fn stability(c: &mut Criterion) {
    let vehicle = Vehicle::default_booster();
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/trail-c.csv");
    let profile = lvwind::wind::load_profile(&p).expect("the shipped trail C");
    let times = Times::At(vec![0.0, 30.0, 60.0, 76.0, 90.0]);
    let options = AnalysisOptions::default();
    let flight = FlightOptions::default();
    let mut g = c.benchmark_group("stability");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("booster, trail C, at 0,30,60,76,90 s", |b| {
        b.iter(|| {
            linear::analyse(
                black_box(&vehicle),
                Some(&profile),
                &flight,
                &times,
                &options,
            )
            .expect("analyses")
        })
    });
    let dir = std::env::temp_dir().join(format!("lvwind-bench-stability-{}", std::process::id()));
    g.bench_function(
        "the same with stability.json, matrices and stability.rrd",
        |b| {
            b.iter(|| {
                let r = linear::analyse(&vehicle, Some(&profile), &flight, &times, &options)
                    .expect("analyses");
                linear::write_outputs(&dir, &r).expect("writes");
                lvwind::record::save_stability_recording(&dir.join("stability.rrd"), &r)
                    .expect("records");
            })
        },
    );
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, stability);
criterion_main!(benches);
