//! The cost of `lvwind run` against its sample rate (`cargo bench --bench sample_rate`): the
//! whole study `run` makes (the flight, its rigid and static-aeroelastic references, the
//! decomposition, the shear-layer inspection, the trust checks and the control margins) and
//! the outputs it writes (timeseries.csv, summary.json), 100 s through the default profile
//! at 1 and 4 kHz. The criterion of issue 27: linear cost in the sample count, 4 kHz at most
//! 4 times 1 kHz.

use criterion::{criterion_group, criterion_main, Criterion};
use lvwind::flight::FlightOptions;
use lvwind::study::{study, StudyOptions};
use lvwind::vehicle::Vehicle;
use std::hint::black_box;
use std::time::Duration;

fn run_like(c: &mut Criterion) {
    let vehicle = Vehicle::default_booster();
    let profile = lvwind::wind::load_profile_or_default(None).expect("the embedded default");
    let out = std::env::temp_dir().join(format!("lvwind-bench-rate-{}", std::process::id()));
    let mut g = c.benchmark_group("run 100 s");
    g.sample_size(10).measurement_time(Duration::from_secs(60));
    for rate in [1000.0, 4000.0] {
        let options = StudyOptions {
            layers: Some(lvwind::analysis::LayerOptions::default()),
            control_margins: Some(lvwind::linear::MarginCriteria::default()),
            ..StudyOptions::new(
                FlightOptions {
                    sample_rate_hz: rate,
                    time_limit_s: 100.0,
                    ..FlightOptions::default()
                },
                true,
            )
        };
        g.bench_function(format!("{rate} Hz"), |b| {
            b.iter(|| {
                let s = study(black_box(&vehicle), Some(&profile), &options).expect("flies");
                lvwind::analysis::write_outputs(&out, &s.flight, s.rigid(), &s.summary)
                    .expect("writes");
                s
            })
        });
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&out);
}

criterion_group!(benches, run_like);
criterion_main!(benches);
