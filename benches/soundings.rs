//! Benchmark of the sounding readers (`cargo bench --bench soundings`, criterion): reading
//! the shipped ARM sondewnpn netCDF-3 file (4,176 levels) into a profile with its measured
//! air, and the University of Wyoming table. The ARM read must take under 20 ms: before
//! the criterion measurement the bench times 21 reads and fails when their median is
//! over 20 ms. The figures are in `target/criterion/soundings/`.

use criterion::{criterion_group, criterion_main, Criterion};
use lvwind::wind::io::{load_sounding, LoadOptions};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

fn real(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("profiles/real")
        .join(name)
}

fn readers(c: &mut Criterion) {
    let arm = real("sgpsondewnpnC1.b1.20190101.053200.cdf");
    let wyoming = real("oun-20110522-12z-wyoming.txt");
    let o = LoadOptions::default();
    let mut times: Vec<f64> = (0..21)
        .map(|_| {
            let t = Instant::now();
            let s = load_sounding(&arm, &o).expect("the shipped ARM file");
            assert_eq!(s.report.levels_in_file, 4176);
            t.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    println!(
        "ARM sondewnpn read, median of 21: {:.2} ms (limit 20 ms)",
        median * 1e3
    );
    assert!(
        median < 0.020,
        "reading the ARM file takes {:.1} ms, over the 20 ms limit",
        median * 1e3
    );
    let mut g = c.benchmark_group("soundings");
    g.sample_size(30);
    g.bench_function("read the ARM sondewnpn file (4,176 levels)", |b| {
        b.iter(|| load_sounding(black_box(&arm), &o).expect("reads"))
    });
    g.bench_function("read the Wyoming TEXT:LIST file (71 rows)", |b| {
        b.iter(|| load_sounding(black_box(&wyoming), &o).expect("reads"))
    });
    g.finish();
}

criterion_group!(benches, readers);
criterion_main!(benches);
