//! `cosim-bench`: what a run costs per communication step, against the FMI-call floor, in one
//! run.
//!
//! ```text
//! cosim-bench SYSTEM.ssp|SYSTEM.ssd [--resources DIR] --step H [--steps N] [--rounds R]
//!             [--record c.v]... [--param c.v=x]...
//! cosim-bench --fmu A.fmu --fmu B.fmu ... --step H [--steps N]
//! ```
//!
//! Every figure is a whole run of N steps from the start time on a fresh instantiation (best
//! of R rounds, the variants in alternation):
//! - floor: a loop making only the FMI calls of the exchange (each get and set of the plan on
//!   prepared buffers) and every doStep;
//! - no output: `cosim` writing rows only at the start and the end;
//! - the `--record` signals (default: the first three outputs) at every step, CSV and Parquet;
//! - every output at every step, CSV and Parquet, written on the stepping thread and through a
//!   writer thread.
//!
//! Result files go to a temporary folder and are removed after each run.

use clap::Parser;
use cosim::output::{self, ResultSink, Threaded};
use cosim::{Options, Simulation, SystemDescription};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Parser)]
#[command(
    name = "cosim-bench",
    about = "µs per communication step: the FMI-call floor, cosim without output, with a few signals and with every output (CSV, Parquet)"
)]
struct Args {
    system: Option<PathBuf>,
    #[arg(long = "fmu", conflicts_with = "system")]
    fmus: Vec<PathBuf>,
    #[arg(long = "resources")]
    resources: Vec<PathBuf>,
    #[arg(long)]
    step: f64,
    /// Communication steps per run.
    #[arg(long, default_value_t = 100_000)]
    steps: u64,
    /// Runs of each variant (the best counts).
    #[arg(long, default_value_t = 5)]
    rounds: usize,
    /// A signal of the few-signals runs (repeat; default: the first three outputs).
    #[arg(long = "record")]
    record: Vec<String>,
    #[arg(long = "param")]
    params: Vec<String>,
    /// Folder for the result files (default: the system temp folder).
    #[arg(long)]
    tmp: Option<PathBuf>,
    /// Run only variant K (0 = floor, in the order printed) once, without warm-up: for
    /// instruction counts under `valgrind --tool=callgrind`.
    #[arg(long, value_name = "K")]
    only: Option<usize>,
}

/// A variant: what is recorded, where it goes.
#[derive(Clone, Copy, PartialEq)]
enum Out {
    Floor,
    None,
    Few(&'static str, bool),
    All(&'static str, bool),
}

impl Out {
    fn label(self) -> String {
        let th = |t: bool| if t { ", writer thread" } else { "" };
        match self {
            Out::Floor => "FMI-call floor (gets, sets, doSteps only)".into(),
            Out::None => "cosim, no output".into(),
            Out::Few(e, t) => format!("cosim, few signals every step, {e}{}", th(t)),
            Out::All(e, t) => format!("cosim, every output every step, {e}{}", th(t)),
        }
    }
}

struct Bench {
    desc: SystemDescription,
    base: Options,
    few: Vec<String>,
    dir: PathBuf,
}

impl Bench {
    /// One run of a variant: seconds per step.
    fn run(&self, out: Out) -> Result<f64, String> {
        let e = |e: cosim::Error| e.to_string();
        let mut o = self.base.clone();
        match out {
            Out::Few(..) => o.record = self.few.clone(),
            Out::None => {
                o.output_interval = Some(o.stop_time.unwrap_or(0.0) - o.start_time.unwrap_or(0.0))
            }
            _ => {}
        }
        let sys = cosim::System::new(&self.desc, self.desc.load_fmus().map_err(e)?).map_err(e)?;
        let mut sim = Simulation::new(&sys, &o).map_err(e)?;
        let n = sim.n_steps();
        let wall = match out {
            Out::Floor => sim.bench_fmi_calls_only(n).map_err(e)?,
            Out::None => {
                let start = Instant::now();
                sim.run_into(&mut output::CsvWriter::new(std::io::sink()))
                    .map_err(e)?;
                start.elapsed()
            }
            Out::Few(ext, th) | Out::All(ext, th) => {
                let path = self.dir.join(format!("cosim-bench-{}.{ext}", std::process::id()));
                let r = run_to_file(&mut sim, &path, th);
                let _ = std::fs::remove_file(&path);
                r?
            }
        };
        Ok(wall.as_secs_f64() / n as f64)
    }
}

fn run_to_file(sim: &mut Simulation, path: &Path, threaded: bool) -> Result<std::time::Duration, String> {
    let start = Instant::now();
    let sink = output::open(path).map_err(|e| e.to_string())?;
    let mut sink: Box<dyn ResultSink> = if threaded {
        Box::new(Threaded::new(sink))
    } else {
        sink
    };
    sim.run_into(sink.as_mut()).map_err(|e| e.to_string())?;
    Ok(start.elapsed())
}

fn main() -> Result<(), String> {
    let a = Args::parse();
    let desc = match &a.system {
        Some(s) => SystemDescription::load(s, &a.resources),
        None => SystemDescription::quick(&a.fmus),
    }
    .map_err(|e| e.to_string())?;
    let mut base = Options {
        stop_time: Some(a.steps as f64 * a.step),
        start_time: Some(0.0),
        step: a.step,
        log: cosim::LogLevel::Quiet,
        ..Options::default()
    };
    for p in &a.params {
        let (k, v) = p.split_once('=').ok_or(format!("bad --param {p}"))?;
        base.params.push((k.into(), v.into()));
    }
    let few = if a.record.is_empty() {
        let sys = cosim::System::new(&desc, desc.load_fmus().map_err(|e| e.to_string())?)
            .map_err(|e| e.to_string())?;
        let sim = Simulation::new(&sys, &base).map_err(|e| e.to_string())?;
        sim.columns.iter().take(3).cloned().collect()
    } else {
        a.record.clone()
    };
    let bench = Bench {
        desc,
        base,
        few,
        dir: a.tmp.clone().unwrap_or_else(std::env::temp_dir),
    };
    let variants = [
        Out::Floor,
        Out::None,
        Out::Few("csv", false),
        Out::Few("parquet", false),
        Out::All("csv", false),
        Out::All("parquet", false),
        Out::All("csv", true),
        Out::All("parquet", true),
    ];
    if let Some(k) = a.only {
        let v = *variants.get(k).ok_or(format!("--only {k}: there are {} variants", variants.len()))?;
        let s = bench.run(v)?;
        println!("{}: {:.3} µs/step", v.label(), s * 1e6);
        return Ok(());
    }
    let mut best = vec![f64::INFINITY; variants.len()];
    let mut all: Vec<Vec<f64>> = vec![Vec::new(); variants.len()];
    bench.run(Out::None)?; // warm-up: page cache, lazy symbol binding
    for _ in 0..a.rounds {
        for (k, v) in variants.iter().enumerate() {
            let s = bench.run(*v)?;
            best[k] = best[k].min(s);
            all[k].push(s);
        }
    }
    report(&a, &bench, &variants, &best, &all);
    Ok(())
}

fn report(a: &Args, b: &Bench, variants: &[Out], best: &[f64], all: &[Vec<f64>]) {
    let us = |x: f64| x * 1e6;
    println!("system:  {}", b.desc.file);
    println!(
        "run:     {} steps of {} s, best of {} rounds (spread: slowest/best)",
        a.steps, a.step, a.rounds
    );
    println!("few:     {}", b.few.join(", "));
    let floor = best[0];
    let none = best[1];
    println!("{:<58} {:>9} {:>9} {:>9} {:>7}", "variant", "µs/step", "×floor", "×no-out", "spread");
    for (k, v) in variants.iter().enumerate() {
        let slow = all[k].iter().cloned().fold(0.0, f64::max);
        println!(
            "{:<58} {:>9.3} {:>9.3} {:>9.3} {:>7.2}",
            v.label(),
            us(best[k]),
            best[k] / floor,
            best[k] / none,
            slow / best[k]
        );
    }
}
