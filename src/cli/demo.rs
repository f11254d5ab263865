//! `lvwind demo`: the built-in teaching demos, each a comparison with its explanation.

use super::compare::{check_output, finish, ComparisonOutput};
use clap::Args;
use lvwind::study::{run_demo, DEMOS};
use lvwind::Result;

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

/// Lists the demos, or flies one into a recording.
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
    let run = run_demo(name, &lvwind::flight::FlightOptions::default())?;
    let figures = serde_json::to_value(&run.figures).unwrap_or_default();
    finish(
        &a.output,
        &format!("demo-{}", run.demo.name),
        &run.results,
        &run.lesson,
        Some(figures),
    )?;
    if !a.output.json {
        println!(
            "{}, the lesson's figures (the headline's among them; measured on the lesson's stretch of flight, not over the whole flight as the table above):",
            run.demo.name
        );
        for f in &run.figures {
            let value = lvwind::units::for_people(f.value);
            println!(
                "  {}: {}",
                f.name,
                [value.as_str(), f.unit.as_str()].join(" ").trim_end()
            );
        }
    }
    Ok(())
}
