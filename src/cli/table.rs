//! `lvwind table`: trails C to G flown and printed beside the seed paper's Table I
//! ([`lvwind::study::table_rows`]), with the paper's assumption of the wind at the CG's
//! altitude along the whole body (gust penetration off).

use super::options::VehicleArg;
use clap::Args;
use lvwind::report;
use lvwind::Result;
use std::path::PathBuf;

/// Options of `lvwind table`.
#[derive(Debug, Args)]
#[command(mut_arg("vehicle", |a| a.help("Vehicle file (default: the embedded booster)")))]
pub struct TableArgs {
    /// Which vehicle.
    #[command(flatten)]
    pub vehicle: VehicleArg,
    /// Directory holding trail-c.csv ... trail-g.csv (default: the shipped profiles,
    /// embedded in the program).
    #[arg(long)]
    pub profiles: Option<PathBuf>,
    /// JSON output.
    #[arg(long)]
    pub json: bool,
}

/// Flies the trails and prints the table (or JSON).
pub fn table(a: TableArgs) -> Result<()> {
    let v = a.vehicle.load()?;
    let rows = lvwind::study::table_rows(&v, a.profiles.as_deref())?;
    if a.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&rows).expect("serializable")
        );
    } else {
        print!("{}", report::format_table(&rows));
    }
    Ok(())
}
