//! `lvwind compare` and `lvwind demo`: several flights in one recording.

use super::{flight_options, FlightArgs};
use crate::compare::{build_cases, case_rows, fly_cases, format_case_rows, parse_case, CaseResult};
use crate::demo::{run_demo, DEMOS};
use crate::record::compare::{write_comparison, CaseRecord, Lesson};
use crate::record::{check_viewer_url, Destinations};
use crate::units::UnitSystem;
use crate::{Error, Result};
use clap::Args;
use std::path::{Path, PathBuf};

/// Where a comparison's recording goes, and how it is drawn.
#[derive(Debug, Clone, Args)]
pub struct ComparisonOutput {
    /// Output directory (the recording and the JSON summary).
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Write the Rerun recording here instead of OUT/<name>.rrd.
    #[arg(long, value_name = "PATH", conflicts_with = "no_record")]
    pub save: Option<PathBuf>,
    /// Do not write the Rerun recording file.
    #[arg(long)]
    pub no_record: bool,
    /// Spawn a Rerun viewer (`rerun` on PATH) and stream the recording to it.
    #[arg(long)]
    pub spawn: bool,
    /// Stream the recording to a running Rerun viewer.
    #[arg(long, value_name = "URL", num_args = 0..=1,
          default_missing_value = "rerun+http://127.0.0.1:9876/proxy")]
    pub connect: Option<String>,
    /// Magnification of the bending deflection and slosh displacement in the vehicle views.
    #[arg(long, default_value_t = 20.0)]
    pub deflection_scale: f64,
    /// Unit system of the printed table.
    #[arg(long, value_enum, default_value_t = UnitSystem::Si)]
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

/// Options of `lvwind demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// The demo (see --list).
    pub name: Option<String>,
    /// List the demos.
    #[arg(long)]
    pub list: bool,
    /// Outputs.
    #[command(flatten)]
    pub output: ComparisonOutput,
}

/// `lvwind compare`: flies the cases and writes them into one recording.
pub fn compare(a: CompareArgs) -> Result<()> {
    check_output(&a.output)?;
    let specs = a
        .cases
        .iter()
        .map(|c| parse_case(c))
        .collect::<Result<Vec<_>>>()?;
    let results = fly_cases(build_cases(&specs, &flight_options(&a.flight, true))?)?;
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

/// `lvwind demo`: lists the demos, or flies one into a recording.
pub fn demo(a: DemoArgs) -> Result<()> {
    let name = match (&a.name, a.list) {
        (Some(n), false) => n,
        _ => {
            for d in DEMOS {
                println!("{:<16} {}", d.name, d.summary);
            }
            return Ok(());
        }
    };
    check_output(&a.output)?;
    let run = run_demo(name, &crate::flight::FlightOptions::default())?;
    let figures = serde_json::to_value(&run.figures).unwrap_or_default();
    finish(
        &a.output,
        &format!("demo-{}", run.demo.name),
        &run.results,
        &run.lesson,
        Some(figures),
    )?;
    if !a.output.json {
        println!("{}:", run.demo.name);
        for f in &run.figures {
            println!("  {}: {:.4} {}", f.name, f.value, f.unit);
        }
    }
    Ok(())
}

fn check_output(o: &ComparisonOutput) -> Result<()> {
    if !(o.deflection_scale.is_finite() && o.deflection_scale >= 0.0) {
        return Err(Error::Input(format!(
            "--deflection-scale: {} must be finite and not negative",
            o.deflection_scale
        )));
    }
    if let Some(url) = &o.connect {
        check_viewer_url(url).map_err(|e| Error::Input(format!("--connect {e}")))?;
    }
    Ok(())
}

/// Prints the table (or JSON), writes OUT/<stem>.json and the recording.
fn finish(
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
    crate::fsutil::write_atomic(&json_path, text.as_bytes())
        .map_err(|e| Error::Run(format!("{}: cannot write: {e}", json_path.display())))?;
    let dest = Destinations {
        save: if o.no_record {
            None
        } else {
            Some(
                o.save
                    .clone()
                    .unwrap_or_else(|| o.out.join(format!("{stem}.rrd"))),
            )
        },
        spawn: o.spawn,
        connect: o.connect.clone(),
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
    write_comparison(&dest, &records, lesson, o.deflection_scale)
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
