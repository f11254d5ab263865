//! What a dispersed vehicle costs beside its flight (`cargo bench --bench dispersion`, issue
//! 28's speed target: 1,000 dispersed flights at most 1.5 times 1,000 flights of one
//! vehicle): preparing the booster with the three dispersed parameters of
//! [`lvwind::study::dispersion::EXAMPLE`] (its definition rewritten,
//! read, validated, its mass properties, modes and pitch program computed) against one
//! flexible flight through trail E as a batch flies it (no references).

use criterion::{criterion_group, criterion_main, Criterion};
use lvwind::flight::FlightOptions;
use lvwind::study::{study, Dispersions, StudyOptions};
use lvwind::vehicle::{Vehicle, DEFAULT_BOOSTER_TOML};
use std::path::Path;
use std::time::Duration;

fn dispersion(c: &mut Criterion) {
    let d = Dispersions::parse(
        lvwind::study::dispersion::EXAMPLE,
        "bench.toml",
        DEFAULT_BOOSTER_TOML,
        "booster.toml",
    )
    .expect("valid dispersions");
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/trail-e.csv");
    let profile = lvwind::wind::load_profile(&p).expect("the shipped trail E");
    let vehicle = Vehicle::default_booster();
    let o = StudyOptions::new(FlightOptions::default(), false);
    let mut g = c.benchmark_group("dispersion");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    let mut j = 0u64;
    g.bench_function("prepare a dispersed booster", |b| {
        b.iter(|| {
            j += 1;
            d.vehicle(&d.sample(1, j)).expect("a valid sample")
        })
    });
    g.bench_function("fly the booster through trail E", |b| {
        b.iter(|| study(&vehicle, Some(&profile), &o).expect("flies"))
    });
    g.finish();
}

criterion_group!(benches, dispersion);
criterion_main!(benches);
