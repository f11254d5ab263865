//! Benchmarks (`cargo bench`, criterion): one flight without a recording, one flight with
//! its Rerun recording, the batch throughput on synthetic profiles, and the two fixed costs
//! around them (preparing the vehicle, generating a synthetic profile).
//!
//! `cargo bench --bench ensemble -- flight` runs one group; the figures are in
//! `target/criterion/`.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use lvwind::flight::{fly, FlightOptions};
use lvwind::study::ensemble::{self, BatchSettings};
use lvwind::vehicle::Vehicle;
use lvwind::wind::synth::{self, SynthModel};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Duration;

fn trail_c() -> lvwind::wind::WindProfile {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/trail-c.csv");
    lvwind::wind::load_profile(&p).expect("the shipped trail C")
}

fn scratch_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lvwind-bench-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("a temporary directory");
    d
}

fn flights(c: &mut Criterion) {
    let vehicle = Vehicle::default_booster();
    let profile = trail_c();
    let options = FlightOptions::default();
    let mut g = c.benchmark_group("flight");
    g.sample_size(20).measurement_time(Duration::from_secs(8));
    g.bench_function("trail-c flexible, no recording", |b| {
        b.iter(|| fly(black_box(&vehicle), Some(&profile), &options).expect("flies"))
    });
    let dir = scratch_dir("record");
    let rrd = dir.join("flight.rrd");
    let record_options = lvwind::record::RecordOptions::default();
    g.bench_function("trail-c flexible, with recording to a file", |b| {
        b.iter(|| {
            let study_options = lvwind::study::StudyOptions::new(options.clone(), false);
            let s = lvwind::study::study(black_box(&vehicle), Some(&profile), &study_options)
                .expect("flies");
            lvwind::record::save_recording(&rrd, &vehicle, Some(&profile), &s, &record_options)
                .expect("records")
        })
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

fn batch(c: &mut Criterion) {
    const N: u64 = 20;
    let vehicle = Vehicle::default_booster();
    let model = SynthModel::default_winter();
    let dir = scratch_dir("batch");
    let paths: Vec<PathBuf> = (0..N)
        .map(|i| {
            let p = dir.join(synth::file_name(i, N));
            let g = synth::generate(&model, 1, i);
            lvwind::wind::io::csv::write_profile(&g.profile, &p, lvwind::units::UnitSystem::Us)
                .expect("writes");
            p
        })
        .collect();
    let settings = BatchSettings {
        flight: FlightOptions::default(),
        rigid_compare: false,
        description: Default::default(),
        load: Default::default(),
    };
    let mut g = c.benchmark_group("batch");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(15))
        .throughput(Throughput::Elements(N));
    g.bench_function("20 synthetic profiles, all cores", |b| {
        b.iter(|| {
            let rows = ensemble::fly_all(&vehicle, &paths, &settings, 0, &|| {}).expect("runs");
            assert!(rows.iter().all(|r| r.ok()));
            rows
        })
    });
    g.bench_function("20 synthetic profiles, one thread", |b| {
        b.iter(|| ensemble::fly_all(&vehicle, &paths, &settings, 1, &|| {}).expect("runs"))
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

fn fixed_costs(c: &mut Criterion) {
    let mut g = c.benchmark_group("fixed");
    g.sample_size(20);
    g.bench_function("prepare the default vehicle (once per batch)", |b| {
        b.iter(Vehicle::default_booster)
    });
    let model = SynthModel::default_winter();
    let spectrum = model.spectrum();
    let mut i = 0;
    g.bench_function("generate one synthetic profile", |b| {
        b.iter(|| {
            i += 1;
            synth::generate_with(&model, &spectrum, 1, i)
        })
    });
    g.finish();
}

criterion_group!(benches, flights, batch, fixed_costs);
criterion_main!(benches);
