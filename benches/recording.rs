//! The cost of writing the default flight's recording (`cargo bench --bench recording`): the
//! booster through trail C at 100 Hz with its references and the layer inspection, as
//! `lvwind run` studies it, saved as flight.rrd (blueprint and all). The flight is flown
//! once, outside the measurement. Issue 26's target: written in at most half the time it
//! took before (geometry at every sample, one entity a line).

use criterion::{criterion_group, criterion_main, Criterion};
use lvwind::analysis::LayerOptions;
use lvwind::flight::FlightOptions;
use lvwind::record::{save_recording, RecordOptions};
use lvwind::study::{study, StudyOptions};
use lvwind::vehicle::Vehicle;
use std::path::Path;
use std::time::Duration;

fn recording(c: &mut Criterion) {
    let vehicle = Vehicle::default_booster();
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("profiles/trail-c.csv");
    let profile = lvwind::wind::load_profile(&p).expect("the shipped trail C");
    let mut o = StudyOptions::new(FlightOptions::default(), true);
    o.layers = Some(LayerOptions::default());
    let s = study(&vehicle, Some(&profile), &o).expect("flies");
    let dir = std::env::temp_dir().join(format!("lvwind-bench-recording-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let file = dir.join("flight.rrd");
    let options = RecordOptions::default();
    let mut g = c.benchmark_group("recording");
    g.sample_size(10).measurement_time(Duration::from_secs(15));
    g.bench_function("trail-c flight.rrd", |b| {
        b.iter(|| save_recording(&file, &vehicle, Some(&profile), &s, &options).expect("written"))
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, recording);
criterion_main!(benches);
