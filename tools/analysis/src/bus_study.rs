//! The spacecraft-bus study: the platform on a free bus (`examples/bus_closed_loop.ssd`:
//! SpacecraftDisturbance wheel → SpacecraftBus ⇄ StewartPlatform + LadrcController), run on the
//! built FMUs through the co-simulation master.
//!
//! 1. **Momentum.** Wheel off, payload thrown at (1, −0.5, 0) mm/s and (1, 0, 2) mrad/s: the
//!    LADRC stops it and the bus takes its momentum. Linear and angular momentum (about O's
//!    origin) of bus + payload, from the bus's `bus_p*`/`bus_h*` outputs and the payload's pose
//!    and velocity, against their initial values: the coupling error of the co-simulation, for
//!    h = 1e-4 / 1e-3 s, Gauss–Seidel and Jacobi.
//! 2. **One-way vs two-way.** The payload acceleration in one-third-octave bands under the
//!    Ithaco E-wheel at 3000 rpm, for a 500 kg bus and a 50 kg microsatellite: two-way (the free
//!    bus, pushed back by the legs) beside one-way (`examples/maglev_ladrc_rwa.ssd`: the same
//!    wheel on SpacecraftDisturbance's built-in rigid bus of the same mass properties, a
//!    prescribed base motion).
//!
//! Writes `bus_momentum.csv`, `bus_bands.csv` and (with plots) `bus_bands.png`.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use cosim::{Algorithm, SystemDescription};

use crate::octave::{iss_limit_micro_g, third_octave_rms, MICRO_G};
use crate::options::{Backend, Options};
use crate::parallel;

/// Payload of the example (the paper's maglev platform): mass, inertia in P, nominal centre of
/// mass above O's origin.
const M_P: f64 = 8.14;
const I_P: [f64; 3] = [0.041, 0.044, 0.080];
const Z_P: f64 = 0.079;

type V3 = [f64; 3];

/// A spacecraft the platform rides on.
#[derive(Debug, Clone, Copy)]
struct Spacecraft {
    label: &'static str,
    mass: f64,
    inertia: V3,
    /// Platform base origin above the centre of mass, m.
    mount_z: f64,
    /// Wheel centre from the centre of mass, m.
    wheel: V3,
}

const CRAFT: [Spacecraft; 2] = [
    Spacecraft {
        label: "500 kg bus",
        mass: 500.0,
        inertia: [300.0, 350.0, 400.0],
        mount_z: 0.6,
        wheel: [0.4, 0.3, -0.2],
    },
    Spacecraft {
        label: "50 kg microsatellite",
        mass: 50.0,
        inertia: [2.0, 2.2, 2.5],
        mount_z: 0.3,
        wheel: [0.12, 0.09, -0.06],
    },
];

/// The platform and wheel of a spectrum run.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Setup {
    label: &'static str,
    /// Spring legs, uncontrolled (PassiveController at zero force) instead of maglev + LADRC.
    elastic: bool,
    wheel_rpm: f64,
    settle: f64,
}

const SETUPS: [Setup; 2] = [
    Setup {
        label: "maglev + LADRC, wheel 3000 rpm",
        elastic: false,
        wheel_rpm: 3000.0,
        settle: 0.4,
    },
    // The wheel's fundamental on the elastic platform's x mode (60.6 rad/s = 578.7 rpm), the
    // case where the payload's reaction matters most.
    Setup {
        label: "elastic, uncontrolled, wheel 578.7 rpm (on the 60.6 rad/s mode)",
        elastic: true,
        wheel_rpm: 578.7,
        settle: 4.0,
    },
];

/// Momentum drift of one run.
#[derive(Debug, Clone)]
struct Drift {
    h: f64,
    alg: Algorithm,
    p_scale: f64,
    h_scale: f64,
    p_max: f64,
    p_rate: f64,
    h_max: f64,
    h_rate: f64,
    bus_share: f64,
}

/// Band spectra of one spacecraft: worst axis per band, µg.
#[derive(Debug, Clone)]
struct Spectra {
    craft: Spacecraft,
    setup: Setup,
    centres: Vec<f64>,
    one_way: Vec<f64>,
    two_way: Vec<f64>,
    rms_one: f64,
    rms_two: f64,
}

/// The computed study.
pub struct BusStudy {
    drift: Vec<Drift>,
    spectra: Vec<Spectra>,
    plots: Result<(), String>,
}

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn norm(a: &V3) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// exp(sign·θ̃) v (Rodrigues).
fn rotate(theta: &V3, v: &V3, sign: f64) -> V3 {
    let th = theta.map(|x| sign * x);
    let a = norm(&th);
    if a < 1e-300 {
        return *v;
    }
    let k = th.map(|x| x / a);
    let kv = cross(&k, v);
    let kkv = cross(&k, &kv);
    std::array::from_fn(|i| v[i] + a.sin() * kv[i] + (1.0 - a.cos()) * kkv[i])
}

/// A recorded run: header and rows.
struct Table {
    head: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn read(p: &Path) -> Result<Table, String> {
        let text = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
        let mut lines = text.lines();
        let head = lines
            .next()
            .unwrap_or("")
            .split(',')
            .map(str::to_string)
            .collect();
        let rows = lines
            .map(|l| {
                l.split(',')
                    .map(|c| c.parse::<f64>().unwrap_or(f64::NAN))
                    .collect()
            })
            .collect();
        Ok(Table { head, rows })
    }

    fn col(&self, name: &str) -> Result<Vec<f64>, String> {
        let i = self
            .head
            .iter()
            .position(|c| c == name)
            .ok_or_else(|| format!("no column {name}"))?;
        Ok(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// The four packed systems: two-way and one-way, maglev + LADRC and elastic uncontrolled.
struct Systems {
    two: PathBuf,
    one: PathBuf,
    two_elastic: PathBuf,
    one_elastic: PathBuf,
}

/// Packs `examples/<name>.ssd` with the FMUs of `fmus` into `work`; `uncontrolled` swaps the
/// LadrcController for a PassiveController at its defaults (zero force), same connectors.
fn pack(name: &str, fmus: &Path, work: &Path, uncontrolled: bool) -> Result<PathBuf, String> {
    let ex = workspace().join("examples");
    let mut ssd = ex.join(format!("{name}.ssd"));
    let tag = if uncontrolled { "_passive" } else { "" };
    if uncontrolled {
        let text = std::fs::read_to_string(&ssd).map_err(|e| format!("{}: {e}", ssd.display()))?;
        let ctrl = format!("<ssd:ParameterBinding source=\"resources/{name}_controller.ssv\"/>");
        if !text.contains(&ctrl) {
            return Err(format!(
                "{}: no controller parameter binding {ctrl}",
                ssd.display()
            ));
        }
        let text = text
            .replace(
                "resources/LadrcController.fmu",
                "resources/PassiveController.fmu",
            )
            .replace(&ctrl, "");
        let dir = work.join(format!("{name}{tag}"));
        std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
        let plant = format!("{name}_plant.ssv");
        std::fs::copy(ex.join(&plant), dir.join(&plant)).map_err(|e| format!("{plant}: {e}"))?;
        ssd = dir.join(format!("{name}.ssd"));
        std::fs::write(&ssd, text).map_err(|e| e.to_string())?;
    }
    let out = work.join(format!("{name}{tag}.ssp"));
    cosim::pack_ssp(&ssd, fmus, &out).map_err(|e| e.to_string())?;
    Ok(out)
}

/// Runs a packed system with parameters and recorded variables; returns the table.
fn run(
    ssp: &Path,
    out: &Path,
    h: f64,
    stop: f64,
    alg: Algorithm,
    params: &[(String, String)],
    record: &[String],
) -> Result<Table, String> {
    let desc = SystemDescription::load(ssp, &[]).map_err(|e| e.to_string())?;
    let opts = cosim::Options {
        stop_time: Some(stop),
        step: h,
        algorithm: alg,
        params: params.to_vec(),
        record: record.to_vec(),
        ..cosim::Options::default()
    };
    cosim::run_description(&desc, &opts, out).map_err(|e| e.to_string())?;
    Table::read(out)
}

fn kv(k: &str, v: impl ToString) -> (String, String) {
    (k.to_string(), v.to_string())
}

/// One momentum run of the closed loop.
fn momentum_run(ssp: &Path, work: &Path, h: f64, alg: Algorithm) -> Result<Drift, String> {
    let stop = 2.0;
    let params = [
        kv("disturbance.rwa_enabled", "false"),
        kv("plant.init_vx", 1e-3),
        kv("plant.init_vy", -5e-4),
        kv("plant.init_wx", 1e-3),
        kv("plant.init_wz", 2e-3),
    ];
    let mut rec: Vec<String> = [
        "x", "y", "z", "rx", "ry", "rz", "vx", "vy", "vz", "wx", "wy", "wz",
    ]
    .iter()
    .map(|n| format!("plant.payload_{n}"))
    .collect();
    rec.extend(
        ["px", "py", "pz", "hx", "hy", "hz"]
            .iter()
            .map(|n| format!("bus.bus_{n}")),
    );
    let out = work.join(format!("momentum_{h}_{alg:?}.csv"));
    let t = run(ssp, &out, h, stop, alg, &params, &rec)?;
    let c: Vec<Vec<f64>> = rec.iter().map(|n| t.col(n)).collect::<Result<_, _>>()?;
    let at = |k: usize| -> (V3, V3, V3) {
        let v = [c[6][k], c[7][k], c[8][k]];
        let mv = v.map(|x| M_P * x);
        let r = [c[0][k], c[1][k], Z_P + c[2][k]];
        let th = [c[3][k], c[4][k], c[5][k]];
        let wp = rotate(&th, &[c[9][k], c[10][k], c[11][k]], -1.0);
        let iw = rotate(&th, &[I_P[0] * wp[0], I_P[1] * wp[1], I_P[2] * wp[2]], 1.0);
        let rmv = cross(&r, &mv);
        let pb = [c[12][k], c[13][k], c[14][k]];
        let p: V3 = std::array::from_fn(|i| mv[i] + pb[i]);
        let hh: V3 = std::array::from_fn(|i| rmv[i] + iw[i] + c[15 + i][k]);
        (p, hh, pb)
    };
    let n = t.rows.len();
    let (p0, h0, _) = at(0);
    let dev = |a: &V3, b: &V3| norm(&[a[0] - b[0], a[1] - b[1], a[2] - b[2]]);
    let (mut p_max, mut h_max) = (0.0f64, 0.0f64);
    for k in 0..n {
        let (p, hh, _) = at(k);
        p_max = p_max.max(dev(&p, &p0));
        h_max = h_max.max(dev(&hh, &h0));
    }
    let (pe, he, pb) = at(n - 1);
    let (sp, sh) = (norm(&p0), norm(&h0));
    Ok(Drift {
        h,
        alg,
        p_scale: sp,
        h_scale: sh,
        p_max: p_max / sp,
        p_rate: dev(&pe, &p0) / sp / stop,
        h_max: h_max / sh,
        h_rate: dev(&he, &h0) / sh / stop,
        bus_share: norm(&pb) / sp,
    })
}

/// The spectrum record: 2^LOG2 samples of 1e-4 s after the setup's settling time.
const LOG2: u32 = 14;

/// Worst-axis band RMS (µg) of the payload acceleration of one run.
fn bands(t: &Table) -> Result<(Vec<f64>, Vec<f64>, f64), String> {
    let n = 1usize << LOG2;
    let mut centres = Vec::new();
    let mut worst: Vec<f64> = Vec::new();
    let mut total = 0.0f64;
    for a in ["ax", "ay", "az"] {
        let x = t.col(&format!("plant.payload_{a}"))?;
        let rec = &x[x.len().saturating_sub(n)..];
        let s = third_octave_rms(rec, 1e-4, 1.0, 300.0);
        total = total.max(s.total_rms / MICRO_G);
        if centres.is_empty() {
            centres = s.bands.iter().map(|b| b.centre).collect();
            worst = vec![0.0; centres.len()];
        }
        for (w, r) in worst.iter_mut().zip(&s.rms) {
            *w = w.max(r / MICRO_G);
        }
    }
    Ok((centres, worst, total))
}

/// One-way and two-way spectra of one spacecraft.
fn spectra(
    craft: &Spacecraft,
    setup: &Setup,
    sys: &Systems,
    work: &Path,
) -> Result<Spectra, String> {
    let stop = setup.settle + (1u64 << LOG2) as f64 * 1e-4;
    let (two, one) = if setup.elastic {
        (&sys.two_elastic, &sys.one_elastic)
    } else {
        (&sys.two, &sys.one)
    };
    let rec: Vec<String> = ["ax", "ay", "az"]
        .iter()
        .map(|a| format!("plant.payload_{a}"))
        .collect();
    let wheel = |p: &mut Vec<(String, String)>| {
        p.push(kv("disturbance.rwa_speed_rpm", setup.wheel_rpm));
        p.push(kv("disturbance.rwa_speed_final_rpm", setup.wheel_rpm));
        if setup.elastic {
            p.push(kv("plant.leg_stiffness", 19304.5));
            p.push(kv("plant.leg_damping", 14.02));
            p.push(kv("plant.backemf_damping", 0.0));
        }
        p.push(kv("disturbance.rwa_ramp_duration", 0.0));
        for (i, a) in ["x", "y", "z"].iter().enumerate() {
            p.push(kv(&format!("disturbance.rwa_mount_{a}"), craft.wheel[i]));
        }
    };
    let mut p2 = Vec::new();
    wheel(&mut p2);
    p2.push(kv("bus.mass", craft.mass));
    for (i, a) in ["xx", "yy", "zz"].iter().enumerate() {
        p2.push(kv(&format!("bus.inertia_{a}"), craft.inertia[i]));
    }
    p2.push(kv("bus.mount_z", craft.mount_z));
    let mut p1 = Vec::new();
    wheel(&mut p1);
    p1.push(kv("disturbance.bus_mass", craft.mass));
    for (i, a) in ["xx", "yy", "zz"].iter().enumerate() {
        p1.push(kv(
            &format!("disturbance.bus_inertia_{a}"),
            craft.inertia[i],
        ));
    }
    p1.push(kv("disturbance.bus_base_offset_z", craft.mount_z));
    let tag = format!("{}_{}", craft.mass, setup.elastic);
    let t2 = run(
        two,
        &work.join(format!("two_{tag}.csv")),
        1e-4,
        stop,
        Algorithm::GaussSeidel,
        &p2,
        &rec,
    )?;
    let t1 = run(
        one,
        &work.join(format!("one_{tag}.csv")),
        1e-4,
        stop,
        Algorithm::GaussSeidel,
        &p1,
        &rec,
    )?;
    let (centres, two_way, rms_two) = bands(&t2)?;
    let (_, one_way, rms_one) = bands(&t1)?;
    Ok(Spectra {
        craft: *craft,
        setup: *setup,
        centres,
        one_way,
        two_way,
        rms_one,
        rms_two,
    })
}

impl BusStudy {
    /// Runs the study on the FMI 2.0 FMUs of the report's backend.
    pub fn compute(opts: &Options) -> Result<Self, String> {
        let Backend::Fmu(fmus) = &opts.backend else {
            return Err("needs the built FMUs (SpacecraftBus among them): run `cargo run --release -p fmu-bundle`".into());
        };
        if !fmus.join("SpacecraftBus.fmu").is_file() {
            return Err(format!("no SpacecraftBus.fmu in {}", fmus.display()));
        }
        let work = std::env::temp_dir().join(format!("maglev-bus-study-{}", std::process::id()));
        std::fs::create_dir_all(&work).map_err(|e| format!("{}: {e}", work.display()))?;
        let sys = Systems {
            two: pack("bus_closed_loop", fmus, &work, false)?,
            one: pack("maglev_ladrc_rwa", fmus, &work, false)?,
            two_elastic: pack("bus_closed_loop", fmus, &work, true)?,
            one_elastic: pack("maglev_ladrc_rwa", fmus, &work, true)?,
        };
        let two = sys.two.clone();
        let mjobs: Vec<(f64, Algorithm)> = [1e-4, 1e-3]
            .iter()
            .flat_map(|h| [(*h, Algorithm::GaussSeidel), (*h, Algorithm::Jacobi)])
            .collect();
        let drift = parallel::map(&mjobs, |(h, a)| momentum_run(&two, &work, *h, *a))
            .into_iter()
            .collect::<Result<Vec<_>, _>>()?;
        let sjobs: Vec<(Spacecraft, Setup)> = SETUPS
            .iter()
            .flat_map(|s| CRAFT.iter().map(move |c| (*c, *s)))
            .collect();
        let spectra = parallel::map(&sjobs, |(c, s)| spectra(c, s, &sys, &work))
            .into_iter()
            .collect::<Result<Vec<_>, _>>()?;
        let _ = std::fs::remove_dir_all(&work);
        let s = Self {
            drift,
            spectra,
            plots: Ok(()),
        };
        s.write_csv(&opts.out)?;
        let plots = if opts.plots {
            opts.run_plot_script("plot_bus_study.py")
        } else {
            Err("plots not requested".into())
        };
        Ok(Self { plots, ..s })
    }

    fn write_csv(&self, out: &Path) -> Result<(), String> {
        let file = |name: &str| {
            let p = out.join(name);
            std::fs::File::create(&p)
                .map(std::io::BufWriter::new)
                .map_err(|e| format!("{}: {e}", p.display()))
        };
        let mut f = file("bus_momentum.csv")?;
        let w = |e: std::io::Error| e.to_string();
        writeln!(
            f,
            "h,algorithm,p_scale,h_scale,p_max_rel,p_drift_per_s,h_max_rel,h_drift_per_s,bus_share"
        )
        .map_err(w)?;
        for d in &self.drift {
            writeln!(
                f,
                "{},{:?},{:e},{:e},{:e},{:e},{:e},{:e},{}",
                d.h, d.alg, d.p_scale, d.h_scale, d.p_max, d.p_rate, d.h_max, d.h_rate, d.bus_share
            )
            .map_err(w)?;
        }
        let mut f = file("bus_bands.csv")?;
        writeln!(
            f,
            "spacecraft,mass,platform,f_centre,one_way_ug,two_way_ug,iss_limit_ug"
        )
        .map_err(w)?;
        for s in &self.spectra {
            for (k, fc) in s.centres.iter().enumerate() {
                let lim = iss_limit_micro_g(*fc).map_or(String::new(), |x| format!("{x:e}"));
                writeln!(
                    f,
                    "{},{},\"{}\",{fc:e},{:e},{:e},{lim}",
                    s.craft.label, s.craft.mass, s.setup.label, s.one_way[k], s.two_way[k]
                )
                .map_err(w)?;
            }
        }
        Ok(())
    }

    /// Bands where the one-way level is within 60 dB of its peak: the largest two-way/one-way
    /// ratio in dB (either sign) and its band.
    fn worst_ratio(s: &Spectra) -> (f64, f64) {
        let peak = s.one_way.iter().cloned().fold(0.0, f64::max);
        let mut worst = (0.0f64, 0.0);
        for ((f, a), b) in s.centres.iter().zip(&s.one_way).zip(&s.two_way) {
            if *a > 1e-3 * peak && *b > 0.0 {
                let db = 20.0 * (b / a).log10();
                if db.abs() > worst.0.abs() {
                    worst = (db, *f);
                }
            }
        }
        worst
    }

    /// The markdown of the section.
    pub fn markdown(&self, md: &mut String) {
        let _ = writeln!(
            md,
            "\n## The platform on a free spacecraft bus (system-level closed loop)\n"
        );
        let _ = writeln!(md, "`examples/bus_closed_loop.ssd`: SpacecraftDisturbance's reaction wheel pushes a free rigid **SpacecraftBus**, which carries the maglev platform under LADRC; the legs' reaction (`base_reaction_*`) pushes the bus back and the bus's motion at the mount is the platform's base motion. Run on the FMI 2.0 FMUs through the Rust master.\n");
        let _ = writeln!(
            md,
            "### Momentum of bus + payload through the co-simulation\n"
        );
        let _ = writeln!(md, "Wheel off; payload thrown at (1, −0.5, 0) mm/s and (1, 0, 2) mrad/s; 2 s. The LADRC stops the payload and the bus takes its momentum (\"bus share\": |P_bus|/|P₀| at the end). Momentum scale: the initial payload momenta |P₀| = {:.3e} kg·m/s, |H₀| = {:.3e} kg·m²/s (about O's origin). Max: the largest deviation over the run; drift: the deviation at the end per second of run, both relative to the scale.\n", self.drift.first().map_or(0.0, |d| d.p_scale), self.drift.first().map_or(0.0, |d| d.h_scale));
        let _ = writeln!(md, "| h (s) | algorithm | max \\|ΔP\\|/\\|P₀\\| | drift \\|ΔP\\|/(T\\|P₀\\|) (1/s) | max \\|ΔH\\|/\\|H₀\\| | drift \\|ΔH\\|/(T\\|H₀\\|) (1/s) | bus share |\n|---|---|---|---|---|---|---|");
        for d in &self.drift {
            let _ = writeln!(
                md,
                "| {:e} | {:?} | {:.2e} | {:.2e} | {:.2e} | {:.2e} | {:.6} |",
                d.h, d.alg, d.p_max, d.p_rate, d.h_max, d.h_rate, d.bus_share
            );
        }
        let _ = writeln!(md, "\nThe bus holds the legs' reaction over each step while the plant integrates the legs continuously, so each step leaves an impulse error of about ½h²·Ḟ: the momentum error is first order in h (≈ ½h·|ΔF| over the run, an offset acquired while the reaction changes, not a steady drift). Jacobi feeds every input from the previous exchange, so the bus sees the reaction one step late while it changes fast (the first milliseconds): a far larger deviation on the way, the same end value.\n");
        let _ = writeln!(md, "### One-way (prescribed base) vs two-way (free bus)\n");
        let _ = writeln!(md, "![bus bands](bus_bands.png)\n");
        let _ = writeln!(md, "Ithaco E-wheel (empirical harmonic model) on the bus at constant speed; payload acceleration, worst axis per one-third-octave band, record of 2^{LOG2} samples of 1e-4 s after the settling time (0.4 s maglev, 4 s elastic). One-way: SpacecraftDisturbance's built-in rigid bus with the same mass, inertia and mount (linearised kinematics, the wheel's quasi-static base motion) prescribes the base. Two-way: the free SpacecraftBus, pushed back by the legs. The bus: 500 kg, inertia (300, 350, 400) kg·m², mount 0.6 m above the centre of mass, wheel at (0.4, 0.3, −0.2) m; the microsatellite: 50 kg, (2.0, 2.2, 2.5) kg·m², 0.3 m, wheel at (0.12, 0.09, −0.06) m.\n");
        let _ = writeln!(md, "| platform, wheel | spacecraft | payload RMS one-way (µg) | two-way (µg) | two-way / one-way | largest band difference |\n|---|---|---|---|---|---|");
        for s in &self.spectra {
            let (db, f) = Self::worst_ratio(s);
            let _ = writeln!(
                md,
                "| {} | {} | {:.4e} | {:.4e} | {:.4} | {:+.2} dB at {:.1} Hz |",
                s.setup.label,
                s.craft.label,
                s.rms_one,
                s.rms_two,
                s.rms_two / s.rms_one,
                db,
                f
            );
        }
        let _ = writeln!(md, "\nThe maglev legs have no stiffness and the LADRC holds the payload still in inertial space, so the legs pass almost no force to the bus and the prescribed-base (one-way) result holds even on the microsatellite. On spring legs at the suspension mode the payload loads the bus: the coupled mode moves to ω₀·√(1 + m_p/m_bus) (+0.8 % on the 500 kg bus, +7.8 % on the microsatellite), so a line that sits on the one-way resonance is detuned in the two-way system.\n");
        if let Err(e) = &self.plots {
            let _ = writeln!(
                md,
                "\n> Plot not made: {e}. The CSV is complete (`bus_bands.csv`)."
            );
        }
        let _ = writeln!(md, "\nFiles: `bus_momentum.csv` (the momentum table), `bus_bands.csv` (bands, both models, ISS limit).\n");
    }
}

/// The section: computes, writes its files and appends its markdown (or says why it could not
/// run).
pub fn section(md: &mut String, opts: &Options) -> Result<(), String> {
    match BusStudy::compute(opts) {
        Ok(s) => s.markdown(md),
        Err(e) => {
            let _ = writeln!(
                md,
                "\n## The platform on a free spacecraft bus\n\nNot run: {e}.\n"
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The study on the built FMUs (skipped with a message when they are not built).
    #[test]
    fn study_figures_hold_their_physics() {
        let fmus = workspace().join("target/fmu/fmi2");
        if !fmus.join("SpacecraftBus.fmu").is_file() {
            eprintln!(
                "skipped: no {}/SpacecraftBus.fmu (cargo run --release -p fmu-bundle)",
                fmus.display()
            );
            return;
        }
        let out =
            std::env::temp_dir().join(format!("maglev-bus-study-test-{}", std::process::id()));
        std::fs::create_dir_all(&out).unwrap();
        let opts = Options {
            out: out.clone(),
            backend: Backend::Fmu(fmus),
            fmi3_dir: None,
            quick: true,
            plots: false,
            python: PathBuf::new(),
        };
        let s = BusStudy::compute(&opts).unwrap();
        let mut md = String::new();
        s.markdown(&mut md);
        println!("{md}");
        let gs = |h: f64| {
            s.drift
                .iter()
                .find(|d| d.h == h && d.alg == Algorithm::GaussSeidel)
                .unwrap()
        };
        assert!((gs(1e-4).bus_share - 1.0).abs() < 1e-3);
        assert!(gs(1e-4).p_max < 1e-4 && gs(1e-4).h_max < 1e-4);
        let r = gs(1e-3).p_rate / gs(1e-4).p_rate;
        assert!((5.0..20.0).contains(&r), "first order in h: {r}");
        for sp in &s.spectra {
            assert!(sp.rms_one > 0.0 && sp.rms_two > 0.0);
            assert_eq!(sp.one_way.len(), sp.two_way.len());
            let ratio = sp.rms_two / sp.rms_one;
            if !sp.setup.elastic {
                // Zero-stiffness legs under LADRC: the one-way result holds.
                assert!((ratio - 1.0).abs() < 1e-2, "{}: {ratio}", sp.craft.label);
            } else if sp.craft.mass < 100.0 {
                // Spring legs on their mode, light bus: the one-way result is far off.
                assert!(ratio < 0.5, "{}: {ratio}", sp.craft.label);
            }
        }
        assert!(out.join("bus_bands.csv").is_file() && out.join("bus_momentum.csv").is_file());
        let _ = std::fs::remove_dir_all(&out);
    }
}
