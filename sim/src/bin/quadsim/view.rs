//! `quadsim view`: recorded flights as one self-contained 3-D replay page.

use std::path::{Path, PathBuf};

use clap::Args;

use sim::view::{read_track, write_page, Track};
use sim::Vehicle;

use crate::Failure;

#[derive(Args)]
pub struct ViewArgs {
    /// Flight CSVs (`quadsim fly`'s flight.csv) or trajectory CSVs (t,x,y,z,...,qw,...,w4);
    /// several share one scene, each in its own colour.
    #[arg(required = true)]
    flights: Vec<PathBuf>,
    /// Page to write. Default: the first CSV's path with the extension .html.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Vehicle drawn (arms, rotors): hummingbird, crazyflie or paper. Default: the `vehicle`
    /// of a summary.json beside the CSV (as `quadsim fly` writes), else hummingbird.
    #[arg(long)]
    vehicle: Option<String>,
    /// Names shown for the flights, comma separated. Default: each file's stem (its folder's
    /// name for a file called flight.csv).
    #[arg(long, value_delimiter = ',')]
    names: Vec<String>,
    /// Page title. Default: the flights' names.
    #[arg(long)]
    title: Option<String>,
}

/// The name a flight CSV is shown under: its stem, or its folder's name for `flight.csv`.
fn flight_name(path: &Path) -> String {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string());
    if stem == "flight" {
        if let Some(dir) = path
            .parent()
            .and_then(Path::file_name)
            .map(|d| d.to_string_lossy().into_owned())
        {
            return dir;
        }
    }
    stem
}

/// The vehicle named in a summary.json beside `csv` (as `quadsim fly` writes), if any.
fn summary_vehicle(csv: &Path) -> Option<String> {
    let text = std::fs::read_to_string(csv.with_file_name("summary.json")).ok()?;
    let json: serde_json::Value = serde_json::from_str(&text).ok()?;
    json.get("vehicle")?.as_str().map(str::to_string)
}

pub fn run(args: &ViewArgs) -> Result<(), Failure> {
    if !args.names.is_empty() && args.names.len() != args.flights.len() {
        return Err(format!(
            "--names has {} names for {} flights",
            args.names.len(),
            args.flights.len()
        )
        .into());
    }
    let mut tracks = Vec::new();
    for (k, path) in args.flights.iter().enumerate() {
        let vehicle_name = match &args.vehicle {
            Some(v) => v.clone(),
            None => summary_vehicle(path).unwrap_or_else(|| "hummingbird".into()),
        };
        let vehicle = Vehicle::by_name(&vehicle_name)?;
        let name = args
            .names
            .get(k)
            .cloned()
            .unwrap_or_else(|| flight_name(path));
        tracks.push(read_track(path, &name, &vehicle)?);
    }
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| args.flights[0].with_extension("html"));
    let title = args.title.clone().unwrap_or_else(|| {
        tracks
            .iter()
            .map(|t| t.name.as_str())
            .collect::<Vec<_>>()
            .join(" vs ")
    });
    write_page(&output, &tracks, &title)?;
    let samples: usize = tracks.iter().map(Track::len).sum();
    outln!(
        "{} flight{}, {samples} samples: wrote {} ({:.0} kB)",
        tracks.len(),
        if tracks.len() == 1 { "" } else { "s" },
        output.display(),
        std::fs::metadata(&output).map_or(0.0, |m| m.len() as f64 / 1e3)
    );
    Ok(())
}
