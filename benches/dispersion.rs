//! What a dispersed vehicle costs beside its flight (`cargo bench --bench dispersion`, issue
//! 28's speed target: 1,000 dispersed flights at most 1.5 times 1,000 flights of one
//! vehicle).
//!
//! * "prepare a dispersed booster": the booster with the three dispersed parameters of
//!   [`lvwind::study::dispersion::EXAMPLE`] (its definition rewritten, read, validated, its
//!   mass properties, modes and pitch program computed);
//! * "fly the booster through trail E": one flexible flight as a batch flies it; "..., gust
//!   penetration off": the same with every segment at the CG's wind (their ratio is the
//!   cost of the per-segment wind look-ups of gust penetration);
//! * "batch of 20 flights, one vehicle" against "batch of 20 dispersed flights": the batch
//!   functions themselves on one thread, trail E twenty times, the second with a vehicle of
//!   its own for every flight drawn from the shipped `assets/dispersions.toml` (twelve
//!   parameters; the worst case: `one-to-one`, or `cross` through one profile). Their
//!   ratio is the target's.

use criterion::{criterion_group, criterion_main, Criterion};
use lvwind::flight::FlightOptions;
use lvwind::study::ensemble::{self, BatchSettings, DispersedBatch, Pairing};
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
    let mut off = FlightOptions::default();
    off.model.gust_penetration = false;
    let o_off = StudyOptions::new(off, false);
    g.bench_function(
        "fly the booster through trail E, gust penetration off",
        |b| b.iter(|| study(&vehicle, Some(&profile), &o_off).expect("flies")),
    );
    let settings = BatchSettings {
        flight: FlightOptions::default(),
        rigid_compare: false,
        description: Default::default(),
        load: Default::default(),
    };
    const N: u64 = 20;
    let paths = vec![p.clone(); N as usize];
    g.bench_function("batch of 20 flights, one vehicle", |b| {
        b.iter(|| {
            let rows = ensemble::fly_all(&vehicle, &paths, &settings, 1, &|| {}).expect("flies");
            assert!(rows.iter().all(|r| r.ok()));
        })
    });
    let shipped = Dispersions::parse(
        include_str!("../assets/dispersions.toml"),
        "assets/dispersions.toml",
        DEFAULT_BOOSTER_TOML,
        "booster.toml",
    )
    .expect("the shipped dispersions");
    let mut seed = 0;
    g.bench_function("batch of 20 dispersed flights", |b| {
        b.iter(|| {
            seed += 1;
            let batch = DispersedBatch {
                dispersions: shipped.clone(),
                seed,
                samples: N,
                pairing: Pairing::Cross,
                loop_margins: false,
            };
            let flights = batch.flights(std::slice::from_ref(&p)).expect("cross");
            let rows =
                ensemble::fly_dispersed(&batch, &flights, &settings, 1, &|| {}).expect("flies");
            assert!(rows.iter().all(|r| r.ok()));
        })
    });
    g.finish();
}

criterion_group!(benches, dispersion);
criterion_main!(benches);
