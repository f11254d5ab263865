//! `lvwind compare`: several flights in one recording (and the outputs `lvwind demo`
//! shares).

use super::options::{FlightArgs, RecordingArgs};
use clap::Args;
use lvwind::io::OutputSet;
use lvwind::record::compare::{write_comparison, CaseRecord, Lesson};
use lvwind::record::Destinations;
use lvwind::report::format_case_rows;
use lvwind::study::{build_cases, case_rows, fly_cases, parse_case, CaseResult, CaseWindMode};
use lvwind::units::UnitSystem;
use lvwind::{Error, Result};
use std::path::{Path, PathBuf};

/// Where a comparison's recording goes, and how it is drawn.
#[derive(Debug, Clone, Args)]
pub struct ComparisonOutput {
    /// Output directory (the recording and the JSON summary).
    /// (default: $LVWIND_OUT, else the user's data directory, $XDG_DATA_HOME/lvwind or
    /// ~/.local/share/lvwind; never the current directory).
    #[arg(long, default_value_os_t = super::default_out(""))]
    pub out: PathBuf,
    /// The recording: --save, --no-record, --spawn, --connect, --deflection-scale.
    #[command(flatten)]
    pub recording: RecordingArgs,
    /// Unit system of the printed table.
    #[arg(long, value_parser = super::values::units(), default_value = "si")]
    pub units: UnitSystem,
    /// Print the summary as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Give up streaming to the viewer of --connect or --spawn after this many seconds
    /// (the file recording is written first and is not affected); at most 3,600.
    #[arg(long, value_name = "SECONDS", default_value_t = lvwind::io::DEFAULT_VIEWER_TIMEOUT_S)]
    pub viewer_timeout: f64,
}

/// Options of `lvwind compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// A case, `LABEL[:ITEM,...]`, repeated (2 to 8 make a comparison). Items:
    /// `profile=FILE`, `calm`, `vehicle=FILE`, `set.KEY=VALUE` (override a key of the
    /// vehicle file, e.g. `set.control.attitude_sensor_station_m=16.0`), `rigid`,
    /// `static-aeroelastic`, `no-slosh`, `no-bending`, `wind-scale=X`,
    /// `wind-mode=magnitude|azimuth|vector` (the case's own wind mode, at --azimuth), and
    /// `azimuth=DEG` (the case's own flight azimuth). Without `profile=` or `calm` a case
    /// flies the default profile (trail C); a case flown with the vector wind shows its yaw
    /// plane's and the resultant's peaks under the table.
    #[arg(long = "case", value_name = "CASE", required = true)]
    pub cases: Vec<String>,
    /// How every case is flown (each case's items on top).
    #[command(flatten)]
    pub flight: FlightArgs,
    /// Outputs.
    #[command(flatten)]
    pub output: ComparisonOutput,
}

/// Flies the cases of `a` and writes them into one recording.
pub fn compare(a: CompareArgs) -> Result<()> {
    check_output(&a.output)?;
    // the options checked as run checks them, before anything is flown
    a.flight.check()?;
    let mut specs = a
        .cases
        .iter()
        .map(|c| parse_case(c))
        .collect::<Result<Vec<_>>>()?;
    // a case's own wind mode along an azimuth is flown at --azimuth unless it gives its own
    for s in specs
        .iter_mut()
        .filter(|s| s.wind_mode.is_some_and(|m| m != CaseWindMode::Magnitude))
    {
        s.azimuth_deg.get_or_insert(a.flight.azimuth);
    }
    let results = fly_cases(build_cases(&specs, &a.flight.options(true))?)?;
    let labels: Vec<&str> = results.iter().map(|r| r.case.label.as_str()).collect();
    let lesson = Lesson {
        title: format!("lvwind compare: {}", labels.join(", ")),
        markdown: format!(
            "# Comparison\n\n{}\n\nEach case is the subtree `cases/<label>`; its series are \
             overlaid in the plots in the case's colour, its vehicle has a view of its own.",
            results
                .iter()
                .zip(&a.cases)
                .map(|(r, given)| {
                    // what makes the case differ: its items as given (`--case LABEL:ITEMS`)
                    let items = given.split_once(':').map_or("", |(_, i)| i);
                    format!(
                        "- **{}**: {} through {}{}",
                        r.case.label,
                        r.trajectory.vehicle,
                        r.trajectory.profile.as_deref().unwrap_or("calm air"),
                        if items.is_empty() {
                            String::new()
                        } else {
                            format!(" (`{items}`)")
                        }
                    )
                })
                .collect::<Vec<_>>()
                .join("\n")
        ),
        focus_s: None,
    };
    finish(&a.output, "compare", &results, &lesson, None)?;
    // exits as `run` exits on each case's flight: 1 when the model cannot trust one
    untrusted(&results)
}

/// The exit of a comparison whose cases were flown: an error (exit 1) naming the first case
/// the model cannot trust, as `run` fails on that flight (the outputs are written).
pub fn untrusted(results: &[CaseResult]) -> Result<()> {
    for r in results {
        lvwind::analysis::exit_status(&r.summary.warnings)
            .map_err(|e| Error::Run(format!("case {}: {e}", r.case.label)))?;
    }
    Ok(())
}

/// Checks the outputs' options before anything is flown.
pub fn check_output(o: &ComparisonOutput) -> Result<()> {
    o.recording.check()?;
    lvwind::io::check_viewer_timeout(o.viewer_timeout).map(|_| ())
}

/// Prints the table (or JSON), writes OUT/<stem>.json and the recording.
pub fn finish(
    o: &ComparisonOutput,
    stem: &str,
    results: &[CaseResult],
    lesson: &Lesson,
    figures: Option<serde_json::Value>,
) -> Result<()> {
    let rows = case_rows(results);
    let mut json = serde_json::json!({ "title": lesson.title, "cases": rows });
    if let Some(f) = figures {
        json["figures"] = f;
    }
    let text = serde_json::to_string_pretty(&json).map_err(|e| Error::Run(e.to_string()))?;
    if o.json {
        println!("{text}");
    } else {
        print!("{}", format_case_rows(&rows, o.units));
        // warnings on stderr, as run's
        eprint!("{}", lvwind::report::format_case_warnings(&rows));
    }
    // one output set, as run's: staged, locked, swapped into place whole (a stale recording
    // does not survive --no-record; a signal leaves the old set or the new one)
    let json_name = format!("{stem}.json");
    let rrd_name = format!("{stem}.rrd");
    let set = OutputSet::begin(&o.out, &[json_name.as_str(), rrd_name.as_str()])?;
    let save = o.recording.staged_paths(
        &set,
        &o.out,
        &rrd_name,
        &[json_name.as_str()],
        "the comparison's",
    )?;
    let json_path = set.dir().join(&json_name);
    lvwind::io::write_atomic(&json_path, text.as_bytes()).map_err(|e| {
        Error::Run(format!(
            "{}: cannot write: {e}",
            o.out.join(&json_name).display()
        ))
    })?;
    let records: Vec<CaseRecord<'_>> = results
        .iter()
        .map(|r| CaseRecord {
            label: &r.case.label,
            vehicle: &r.case.vehicle,
            profile: r.case.profile.as_ref(),
            flight: &r.trajectory,
        })
        .collect();
    let start = std::time::Instant::now();
    if let Some((staged, _)) = &save {
        let dest = Destinations {
            save: Some(staged.clone()),
            ..Destinations::default()
        };
        write_comparison(&dest, &records, lesson, o.recording.deflection_scale)
            .map_err(|e| Error::Run(set.shown(&e.to_string())))?;
    }
    let took = start.elapsed().as_secs_f64();
    let size_of_staged = save.as_ref().map(|(staged, _)| size(staged));
    set.commit()?;
    if !o.json {
        if let (Some((_, shown)), Some(mb)) = (&save, size_of_staged) {
            println!("wrote {} ({mb}, recorded in {took:.2} s)", shown.display());
        }
    }
    if o.recording.spawn || o.recording.connect.is_some() {
        let dest = Destinations {
            spawn: o.recording.spawn,
            connect: o.recording.connect.clone(),
            viewer_timeout: Some(lvwind::io::check_viewer_timeout(o.viewer_timeout)?),
            ..Destinations::default()
        };
        write_comparison(&dest, &records, lesson, o.recording.deflection_scale)
            .map_err(|e| Error::Run(e.to_string()))?;
    }
    Ok(())
}

fn size(p: &Path) -> String {
    let mb = std::fs::metadata(p).map(|m| m.len()).unwrap_or(0) as f64 / 1e6;
    format!("{mb:.1} MB")
}
