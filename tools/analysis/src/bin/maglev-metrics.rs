//! `maglev-metrics`: scalar metrics of one `cosim run` result CSV, printed as one JSON object —
//! the analysis' own fit, band RMS and ISS limit (`maglev_analysis::metrics`), so a sweep and
//! `maglev-report` measure alike.
//!
//! ```text
//! maglev-metrics RESULT.csv --metric name=x_amp,kind=amplitude,signal=plant.payload_x,omega=60.6,from=1 \
//!     --metric name=iss,kind=iss_ratio,from=2 --plant height=0.08
//! maglev-metrics --signals --metric ...     # the CSV columns the metrics read, as a JSON list
//! ```
//!
//! Metric kinds: `amplitude` (`signal`, `omega` rad/s), `rms` (`signal`), `peak_stroke`
//! (`component`, default `plant`), `peak_force` (`component`, default `controller`),
//! `iss_ratio` (`component`, default `plant`; `acceleration`, default `payload_a`: the columns
//! `component.{acceleration}x|y|z`); every kind takes an optional window `from`, `to`
//! (s). `--plant NAME=VALUE` sets a plant parameter (interface name) for the nominal leg
//! lengths of `peak_stroke` (default: the maglev platform). Exit status 1 with a message on
//! stderr on any error.

use std::process::ExitCode;

use maglev_analysis::metrics::{to_json, Record, Request};
use stewart::PlatformParams;

const USAGE: &str = "usage: maglev-metrics RESULT.csv --metric name=N,kind=K[,KEY=VALUE...] \
[--metric ...] [--plant NAME=VALUE ...]\n       maglev-metrics --signals --metric ...";

struct Args {
    csv: Option<String>,
    signals: bool,
    requests: Vec<Request>,
    plant: PlatformParams,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        csv: None,
        signals: false,
        requests: Vec::new(),
        plant: PlatformParams::default(),
    };
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        let mut value = |what: &str| it.next().ok_or_else(|| format!("{what} needs a value"));
        match arg.as_str() {
            "--metric" => a.requests.push(Request::parse(&value("--metric")?)?),
            "--plant" => {
                let kv = value("--plant")?;
                let (k, v) = kv
                    .split_once('=')
                    .ok_or_else(|| format!("--plant '{kv}' is not NAME=VALUE"))?;
                let x: f64 = v
                    .trim()
                    .parse()
                    .map_err(|_| format!("--plant {kv}: '{v}' is not a number"))?;
                a.plant
                    .set(k.trim(), x)
                    .map_err(|e| format!("--plant {kv}: {e}"))?;
            }
            "--signals" => a.signals = true,
            "-h" | "--help" => return Err(USAGE.to_string()),
            s if s.starts_with('-') => return Err(format!("unknown option '{s}'\n{USAGE}")),
            s if a.csv.is_none() => a.csv = Some(s.to_string()),
            s => return Err(format!("unexpected argument '{s}'\n{USAGE}")),
        }
    }
    if a.requests.is_empty() {
        return Err(format!("no --metric given\n{USAGE}"));
    }
    Ok(a)
}

fn run() -> Result<String, String> {
    let a = parse_args()?;
    if a.signals {
        let mut cols: Vec<String> = Vec::new();
        for s in a.requests.iter().flat_map(Request::signals) {
            if !cols.contains(&s) {
                cols.push(s);
            }
        }
        let quoted: Vec<String> = cols.iter().map(|c| format!("\"{c}\"")).collect();
        return Ok(format!("[{}]", quoted.join(", ")));
    }
    let csv = a
        .csv
        .ok_or_else(|| format!("no result CSV given\n{USAGE}"))?;
    let record = Record::load(std::path::Path::new(&csv))?;
    let mut values = Vec::new();
    for r in &a.requests {
        values.extend(r.evaluate(&record, &a.plant)?);
    }
    Ok(to_json(&values))
}

fn main() -> ExitCode {
    match run() {
        Ok(json) => {
            println!("{json}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("maglev-metrics: {e}");
            ExitCode::FAILURE
        }
    }
}
