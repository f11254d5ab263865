//! The cost of the static-aeroelastic reference flight (`cargo bench --bench decomposition`):
//! the flexible flight and its rigid comparison (the pair every `lvwind run` flew before the
//! reference existed), the reference alone, and the three with the decomposition, on trail C.
//! The criterion of issue 11: the reference costs at most 1.5 times the pair.

use criterion::{criterion_group, criterion_main, Criterion};
use lvwind::flight::{fly, FlightOptions};
use lvwind::study::{fly_decomposed, rigid_options, static_elastic_options};
use lvwind::vehicle::Vehicle;
use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

fn trail_c() -> lvwind::wind::WindProfile {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/trail-c.csv");
    lvwind::wind::load_profile(&p).expect("the shipped trail C")
}

fn reference(c: &mut Criterion) {
    let vehicle = Vehicle::default_booster();
    let profile = trail_c();
    let flexible = FlightOptions::default();
    let rigid = rigid_options(&flexible);
    let stat = static_elastic_options(&flexible);
    let mut g = c.benchmark_group("reference");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("trail-c flexible + rigid (the pair)", |b| {
        b.iter(|| {
            (
                fly(black_box(&vehicle), Some(&profile), &flexible).expect("flies"),
                fly(black_box(&vehicle), Some(&profile), &rigid).expect("flies"),
            )
        })
    });
    g.bench_function("trail-c static-aeroelastic reference", |b| {
        b.iter(|| fly(black_box(&vehicle), Some(&profile), &stat).expect("flies"))
    });
    g.bench_function("trail-c all three and the decomposition", |b| {
        b.iter(|| fly_decomposed(black_box(&vehicle), Some(&profile), &flexible).expect("flies"))
    });
    g.finish();
}

criterion_group!(benches, reference);
criterion_main!(benches);
