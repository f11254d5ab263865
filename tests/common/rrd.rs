//! Reading recordings back in tests: Rerun's own decoder, and the official `rerun` CLI of
//! the pinned Python package (`.ci/run` installs it into `.venv`).

use rerun::external::re_log_encoding::DecoderApp;
use rerun::log::{Chunk, LogMsg};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The timeline of lvwind's recordings.
const TIMELINE: &str = lvwind::record::TIMELINE;

/// A decoded recording: the chunks of the recording store, and the entity paths of the
/// blueprint store.
pub struct Decoded {
    pub chunks: Vec<Chunk>,
    pub blueprint_entities: BTreeSet<String>,
}

pub fn decode(path: &Path) -> Decoded {
    let file = std::fs::File::open(path).unwrap();
    let mut chunks = Vec::new();
    let mut blueprint_entities = BTreeSet::new();
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        if let LogMsg::ArrowMsg(store, arrow) = msg.expect("a valid message") {
            let chunk = Chunk::from_arrow_msg(&arrow).expect("a valid chunk");
            if store.is_blueprint() {
                blueprint_entities.insert(chunk.entity_path().to_string());
            } else {
                chunks.push(chunk);
            }
        }
    }
    Decoded {
        chunks,
        blueprint_entities,
    }
}

impl Decoded {
    pub fn entities(&self) -> BTreeSet<String> {
        self.chunks
            .iter()
            .map(|c| c.entity_path().to_string())
            .collect()
    }

    /// The temporal chunks of `entity`.
    pub fn temporal(&self, entity: &str) -> Vec<&Chunk> {
        let want = format!("/{entity}");
        self.chunks
            .iter()
            .filter(|c| c.entity_path().to_string() == want && !c.is_static())
            .collect()
    }

    pub fn rows(&self, entity: &str) -> usize {
        self.temporal(entity).iter().map(|c| c.num_rows()).sum()
    }

    /// The scalar series of `entity`: flight time (ns) to value.
    pub fn scalars(&self, entity: &str) -> BTreeMap<i64, f64> {
        let component = rerun::Scalars::descriptor_scalars().component;
        let mut out = BTreeMap::new();
        for c in self.temporal(entity) {
            let times = c
                .timelines()
                .get(&rerun::TimelineName::from(TIMELINE))
                .expect("the flight_time timeline")
                .times_raw()
                .to_vec();
            let values: Vec<&[f64]> = c.iter_slices::<f64>(component).collect();
            assert_eq!(times.len(), values.len());
            for (t, v) in times.into_iter().zip(values) {
                assert_eq!(v.len(), 1, "{entity}: one scalar a row");
                out.insert(t, v[0]);
            }
        }
        out
    }
}

/// The CSV written beside the recording: column name to values.
pub fn csv(path: &Path) -> BTreeMap<String, Vec<Option<f64>>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let names: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut cols: BTreeMap<String, Vec<Option<f64>>> =
        names.iter().map(|n| (n.clone(), Vec::new())).collect();
    for line in lines {
        for (n, v) in names.iter().zip(line.split(',')) {
            cols.get_mut(n).unwrap().push(v.parse().ok());
        }
    }
    cols
}

/// The nanoseconds of a time in seconds, as `rerun::TimeColumn::new_duration_secs` does.
pub fn nanos(t: f64) -> i64 {
    (1e9 * t).round() as i64
}

pub fn rerun_cli() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("LVWIND_RERUN_CLI") {
        return Some(PathBuf::from(p));
    }
    let venv = Path::new(env!("CARGO_MANIFEST_DIR")).join(".venv/bin/rerun");
    if venv.exists() {
        return Some(venv);
    }
    let on_path = Command::new("rerun").arg("--version").output();
    on_path
        .ok()
        .filter(|o| o.status.success())
        .map(|_| PathBuf::from("rerun"))
}

pub fn cli_or_skip(test: &str) -> Option<PathBuf> {
    match rerun_cli() {
        Some(p) => {
            let v = Command::new(&p)
                .arg("--version")
                .output()
                .expect("run rerun");
            let version = String::from_utf8_lossy(&v.stdout);
            assert!(
                version.contains("0.36.3"),
                "{}: the rerun CLI must be 0.36.3, it says {version}",
                p.display()
            );
            Some(p)
        }
        None if std::env::var("CI").as_deref() == Ok("true") => {
            panic!(
                "{test}: CI=true but no rerun CLI (.ci/run installs rerun-sdk==0.36.3 into .venv)"
            )
        }
        None => {
            eprintln!(
                "note: {test} skipped: no rerun CLI (pip install rerun-sdk==0.36.3, or set LVWIND_RERUN_CLI)"
            );
            None
        }
    }
}
