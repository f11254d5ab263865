//! `lvwind compare`: several flights in one recording (and the outputs `lvwind demo`
//! shares).

use super::options::{FlightArgs, RecordingArgs};
use clap::Args;
use lvwind::record::compare::{write_comparison, CaseRecord, Lesson};
use lvwind::record::Destinations;
use lvwind::report::format_case_rows;
use lvwind::study::{build_cases, case_rows, fly_cases, parse_case, CaseResult};
use lvwind::units::UnitSystem;
use lvwind::{Error, Result};
use std::path::{Path, PathBuf};

/// Where a comparison's recording goes, and how it is drawn.
#[derive(Debug, Clone, Args)]
pub struct ComparisonOutput {
    /// Output directory (the recording and the JSON summary).
    #[arg(long, default_value = "out")]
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
}

/// Options of `lvwind compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// A case, `LABEL[:ITEM,...]`, repeated (2 to 8 make a comparison). Items:
    /// `profile=FILE`, `calm`, `vehicle=FILE`, `set.KEY=VALUE` (override a key of the
    /// vehicle file, e.g. `set.control.attitude_sensor_station_m=16.0`), `rigid`,
    /// `static-aeroelastic`, `no-slosh`, `no-bending`, `wind-scale=X`. Without `profile=`
    /// or `calm` a case flies the default profile (trail C).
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
    let specs = a
        .cases
        .iter()
        .map(|c| parse_case(c))
        .collect::<Result<Vec<_>>>()?;
    let results = fly_cases(build_cases(&specs, &a.flight.options(true))?)?;
    let labels: Vec<&str> = results.iter().map(|r| r.case.label.as_str()).collect();
    let lesson = Lesson {
        title: format!("lvwind compare: {}", labels.join(", ")),
        markdown: format!(
            "# Comparison\n\n{}\n\nEach case is the subtree `cases/<label>`; its series are \
             overlaid in the plots in the case's colour, its vehicle has a view of its own.",
            results
                .iter()
                .map(|r| format!(
                    "- **{}**: {} through {}",
                    r.case.label,
                    r.trajectory.vehicle,
                    r.trajectory.profile.as_deref().unwrap_or("calm air")
                ))
                .collect::<Vec<_>>()
                .join("\n")
        ),
        focus_s: None,
    };
    finish(&a.output, "compare", &results, &lesson, None)
}

/// Checks the outputs' options before anything is flown.
pub fn check_output(o: &ComparisonOutput) -> Result<()> {
    o.recording.check()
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
    }
    std::fs::create_dir_all(&o.out)
        .map_err(|e| Error::Run(format!("{}: cannot create: {e}", o.out.display())))?;
    let json_path = o.out.join(format!("{stem}.json"));
    lvwind::io::write_atomic(&json_path, text.as_bytes())
        .map_err(|e| Error::Run(format!("{}: cannot write: {e}", json_path.display())))?;
    let dest = Destinations {
        save: if o.recording.no_record {
            None
        } else {
            Some(
                o.recording
                    .save
                    .clone()
                    .unwrap_or_else(|| o.out.join(format!("{stem}.rrd"))),
            )
        },
        spawn: o.recording.spawn,
        connect: o.recording.connect.clone(),
        ..Destinations::default()
    };
    if dest.is_empty() {
        return Ok(());
    }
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
    write_comparison(&dest, &records, lesson, o.recording.deflection_scale)
        .map_err(|e| Error::Run(e.to_string()))?;
    if !o.json {
        if let Some(p) = &dest.save {
            println!(
                "wrote {} ({}, recorded in {:.2} s)",
                p.display(),
                size(p),
                start.elapsed().as_secs_f64()
            );
        }
    }
    Ok(())
}

fn size(p: &Path) -> String {
    let mb = std::fs::metadata(p).map(|m| m.len()).unwrap_or(0) as f64 / 1e6;
    format!("{mb:.1} MB")
}
