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
    pub blueprint_chunks: Vec<Chunk>,
}

pub fn decode(path: &Path) -> Decoded {
    let file = std::fs::File::open(path).unwrap();
    let mut chunks = Vec::new();
    let mut blueprint_entities = BTreeSet::new();
    let mut blueprint_chunks = Vec::new();
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        if let LogMsg::ArrowMsg(store, arrow) = msg.expect("a valid message") {
            let chunk = Chunk::from_arrow_msg(&arrow).expect("a valid chunk");
            if store.is_blueprint() {
                blueprint_entities.insert(chunk.entity_path().to_string());
                blueprint_chunks.push(chunk);
            } else {
                chunks.push(chunk);
            }
        }
    }
    Decoded {
        chunks,
        blueprint_entities,
        blueprint_chunks,
    }
}

/// What the blueprint of a recording says about time: the time panel's selection, the
/// time-series views' time-axis ranges, and the views pinned at one instant (title,
/// instant), all in nanoseconds.
#[derive(Debug, Default)]
pub struct BlueprintTimes {
    pub selection: Option<(i64, i64)>,
    pub plot_ranges: Vec<(Option<i64>, Option<i64>)>,
    pub pinned: Vec<(String, i64, i64)>,
}

impl Decoded {
    /// The time properties of the blueprint ([`BlueprintTimes`]).
    pub fn blueprint_times(&self) -> BlueprintTimes {
        use rerun::datatypes::TimeRangeBoundary;
        use rerun::external::re_sdk_types::blueprint::archetypes::{
            TimeAxis, TimePanelBlueprint, ViewBlueprint, VisibleTimeRanges,
        };
        use rerun::external::re_sdk_types::blueprint::components::{
            AbsoluteTimeRange, TimeRange, VisibleTimeRange,
        };
        let bound = |b: &TimeRangeBoundary| match b {
            TimeRangeBoundary::Absolute(t) => Some(t.0),
            _ => None,
        };
        let mut out = BlueprintTimes::default();
        let mut titles = BTreeMap::new();
        let title = ViewBlueprint::descriptor_display_name().component;
        for c in &self.blueprint_chunks {
            let path = c.entity_path().to_string();
            for t in c.iter_slices::<String>(title) {
                if let Some(t) = t.first() {
                    titles.insert(path.clone(), t.to_string());
                }
            }
        }
        for c in &self.blueprint_chunks {
            let path = c.entity_path().to_string();
            for r in c.iter_component::<AbsoluteTimeRange>(
                TimePanelBlueprint::descriptor_time_selection().component,
            ) {
                if let Some(r) = r.first() {
                    out.selection = Some((r.0.min.0, r.0.max.0));
                }
            }
            for r in c.iter_component::<TimeRange>(TimeAxis::descriptor_view_range().component) {
                if let Some(r) = r.first() {
                    out.plot_ranges.push((bound(&r.0.start), bound(&r.0.end)));
                }
            }
            for r in c.iter_component::<VisibleTimeRange>(
                VisibleTimeRanges::descriptor_ranges().component,
            ) {
                for r in r.iter() {
                    let view = path.trim_end_matches("/VisibleTimeRanges");
                    let name = titles.get(view).cloned().unwrap_or_default();
                    if let (Some(a), Some(b)) = (bound(&r.0.range.start), bound(&r.0.range.end)) {
                        out.pinned.push((name, a, b));
                    }
                }
            }
        }
        out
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

    /// The times (ns) of the rows of `entity`, in order.
    pub fn times(&self, entity: &str) -> Vec<i64> {
        let mut t: Vec<i64> = self
            .temporal(entity)
            .iter()
            .flat_map(|c| {
                c.timelines()
                    .get(&rerun::TimelineName::from(TIMELINE))
                    .expect("the flight_time timeline")
                    .times_raw()
                    .to_vec()
            })
            .collect();
        t.sort_unstable();
        t
    }

    pub fn rows(&self, entity: &str) -> usize {
        self.temporal(entity).iter().map(|c| c.num_rows()).sum()
    }

    /// The rows of scalars of `entity`: flight time (ns) and the row's batch.
    fn scalar_rows(&self, entity: &str) -> Vec<(i64, Vec<f64>)> {
        let component = rerun::Scalars::descriptor_scalars().component;
        let mut out = Vec::new();
        for c in self.temporal(entity) {
            let times = c
                .timelines()
                .get(&rerun::TimelineName::from(TIMELINE))
                .expect("the flight_time timeline")
                .times_raw()
                .to_vec();
            let values: Vec<&[f64]> = c.iter_slices::<f64>(component).collect();
            assert_eq!(times.len(), values.len());
            out.extend(
                times
                    .into_iter()
                    .zip(values.into_iter().map(<[f64]>::to_vec)),
            );
        }
        out
    }

    /// Line `line` of an entity that holds several a row (instance `line.instance`):
    /// flight time (ns) to value.
    pub fn line(&self, line: lvwind::record::paths::Line) -> BTreeMap<i64, f64> {
        self.scalar_rows(line.entity)
            .into_iter()
            .map(|(t, v)| (t, v[line.instance]))
            .collect()
    }

    /// The scalar series of `entity` (one scalar a row): flight time (ns) to value.
    pub fn scalars(&self, entity: &str) -> BTreeMap<i64, f64> {
        self.scalar_rows(entity)
            .into_iter()
            .map(|(t, v)| {
                assert_eq!(v.len(), 1, "{entity}: one scalar a row");
                (t, v[0])
            })
            .collect()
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
