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
//! - every output at every step, CSV and Parquet.
//!
//! Beside the wall time it prints the CPU time of the stepping thread (Linux), which a machine
//! shared with other work disturbs much less.
//!
//! Result files go to a temporary folder and are removed after each run.

use clap::Parser;
use cosim::output;
use cosim::{Options, Simulation, SystemDescription};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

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
    Few(&'static str),
    All(&'static str),
}

impl Out {
    fn label(self) -> String {
        match self {
            Out::Floor => "FMI-call floor (gets, sets, doSteps only)".into(),
            Out::None => "cosim, no output".into(),
            Out::Few(e) => format!("cosim, few signals every step, {e}"),
            Out::All(e) => format!("cosim, every output every step, {e}"),
        }
    }
}

struct Bench {
    desc: SystemDescription,
    base: Options,
    few: Vec<String>,
    dir: PathBuf,
}

/// CPU time the calling thread has run (Linux: `/proc/thread-self/schedstat`).
fn thread_cpu_time() -> Option<Duration> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = s.split_whitespace().next()?.parse().ok()?;
    Some(Duration::from_nanos(ns))
}

/// One run's cost per step: wall time, CPU time of the stepping thread.
#[derive(Clone, Copy, Default)]
struct Cost {
    wall: f64,
    cpu: f64,
}

impl Bench {
    /// One run of a variant: seconds per step.
    fn run(&self, out: Out) -> Result<Cost, String> {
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
        let n = sim.n_steps() as f64;
        let cpu0 = thread_cpu_time().unwrap_or_default();
        let start = Instant::now();
        match out {
            Out::Floor => {
                sim.bench_fmi_calls_only(sim.n_steps()).map_err(e)?;
            }
            Out::None => {
                sim.run_into(&mut output::CsvWriter::new(std::io::sink()))
                    .map_err(e)?;
            }
            Out::Few(ext) | Out::All(ext) => {
                let path = self
                    .dir
                    .join(format!("cosim-bench-{}.{ext}", std::process::id()));
                let r = run_to_file(&mut sim, &path);
                let _ = std::fs::remove_file(&path);
                r?;
            }
        }
        let wall = start.elapsed();
        let cpu = thread_cpu_time().unwrap_or_default().saturating_sub(cpu0);
        Ok(Cost {
            wall: wall.as_secs_f64() / n,
            cpu: cpu.as_secs_f64() / n,
        })
    }
}

fn run_to_file(sim: &mut Simulation, path: &Path) -> Result<(), String> {
    let mut sink = output::open(path).map_err(|e| e.to_string())?;
    sim.run_into(sink.as_mut()).map_err(|e| e.to_string())?;
    Ok(())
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
        Out::Few("csv"),
        Out::Few("parquet"),
        Out::All("csv"),
        Out::All("parquet"),
    ];
    if let Some(k) = a.only {
        let v = *variants
            .get(k)
            .ok_or(format!("--only {k}: there are {} variants", variants.len()))?;
        let c = bench.run(v)?;
        println!("{}: {:.3} µs/step", v.label(), c.wall * 1e6);
        return Ok(());
    }
    let mut runs: Vec<Vec<Cost>> = vec![Vec::new(); variants.len()];
    bench.run(Out::None)?; // warm-up: page cache, lazy symbol binding
    for _ in 0..a.rounds {
        for (k, v) in variants.iter().enumerate() {
            runs[k].push(bench.run(*v)?);
        }
    }
    report(&a, &bench, &variants, &runs);
    Ok(())
}

/// The smallest of a field over the runs.
fn best(runs: &[Cost], f: impl Fn(&Cost) -> f64) -> f64 {
    runs.iter().map(f).fold(f64::INFINITY, f64::min)
}

fn report(a: &Args, b: &Bench, variants: &[Out], runs: &[Vec<Cost>]) {
    let us = |x: f64| x * 1e6;
    println!("system:  {}", b.desc.file);
    println!(
        "run:     {} steps of {} s, best of {} rounds; wall time and CPU time of the stepping \
         thread; spread: slowest/best wall",
        a.steps, a.step, a.rounds
    );
    println!("few:     {}", b.few.join(", "));
    let floor = (best(&runs[0], |c| c.wall), best(&runs[0], |c| c.cpu));
    let none = (best(&runs[1], |c| c.wall), best(&runs[1], |c| c.cpu));
    println!(
        "{:<48} {:>8} {:>7} {:>7} | {:>8} {:>7} {:>7} | {:>6}",
        "variant (µs per step)", "wall", "×floor", "×none", "CPU", "×floor", "×none", "spread"
    );
    for (k, v) in variants.iter().enumerate() {
        let (w, c) = (best(&runs[k], |c| c.wall), best(&runs[k], |c| c.cpu));
        let slow = runs[k].iter().map(|c| c.wall).fold(0.0, f64::max);
        println!(
            "{:<48} {:>8.3} {:>7.3} {:>7.3} | {:>8.3} {:>7.3} {:>7.3} | {:>6.2}",
            v.label(),
            us(w),
            w / floor.0,
            w / none.0,
            us(c),
            c / floor.1,
            c / none.1,
            slow / w
        );
    }
}
