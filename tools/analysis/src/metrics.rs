//! Scalar metrics of one recorded run (a `cosim run` result CSV), computed with the analysis'
//! own functions so that a parameter sweep and `maglev-report` measure the same way:
//!
//! * [`Metric::Amplitude`] — steady amplitude |Y| of one signal at ω (rad/s): the least-squares
//!   sine + quadratic-drift fit of [`crate::fit::SineFit`] over the largest whole number of
//!   periods that fits in the window (from its first sample);
//! * [`Metric::Rms`] — root mean square √(mean x²) of one signal over the window (about zero,
//!   not about the mean: the quantities swept here are deviations from nominal);
//! * [`Metric::PeakStroke`] — max over legs and window of |leg_length_i − L0_i|, L0 the nominal
//!   leg lengths of [`stewart::Geometry`] for the plant's parameters (as in
//!   [`crate::scenarios`]): the stroke the end stops see, m;
//! * [`Metric::PeakForce`] — max over legs and window of |leg_force_i|, N;
//! * [`Metric::IssRatio`] — worst ratio, over x, y, z and the one-third-octave bands, of the
//!   payload translational acceleration band RMS (or any other three, e.g. the base's) to the
//!   ISS isolated-payload limit:
//!   [`crate::octave::third_octave_rms`] over [`crate::scenarios::BAND_RANGE_HZ`] and
//!   [`crate::scenarios::worst_ratio`], exactly as the report's disturbance scenarios. The
//!   record is the last 2^k samples of the window (the FFT length), uniformly sampled. Also
//!   gives the band centre (Hz) and the axis of the worst ratio.
//!
//! A window is `[from, to]` in the record's time (s), both ends included; by default the whole
//! record. Every value is a deterministic function of the CSV and the request.

use stewart::{Geometry, PlatformParams, LEG_COUNT};

use crate::fit::SineFit;
use crate::octave::{third_octave_rms, BandSpectrum};
use crate::scenarios::{worst_ratio, BAND_RANGE_HZ};

/// A result CSV as `cosim run` writes it: a header `time,comp.var,...`, then one row of numbers
/// per communication point (Booleans `true`/`false`), times non-decreasing.
#[derive(Debug, Clone)]
pub struct Record {
    /// Where it was read from (for messages).
    pub file: String,
    /// Times, s.
    pub times: Vec<f64>,
    /// Column names after `time`.
    pub columns: Vec<String>,
    /// Per column, one value per row.
    pub data: Vec<Vec<f64>>,
}

impl Record {
    /// Reads a result CSV.
    pub fn load(path: &std::path::Path) -> Result<Record, String> {
        let file = path.display().to_string();
        let text =
            std::fs::read_to_string(path).map_err(|e| format!("{file}: cannot read: {e}"))?;
        Self::parse(&file, &text)
    }

    /// Parses a result CSV (one pass, no allocation per row: records are large).
    pub fn parse(file: &str, text: &str) -> Result<Record, String> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines
            .next()
            .ok_or_else(|| format!("{file}: the file is empty"))?;
        let mut names = header.split(',').map(|s| s.trim().trim_matches('"'));
        if names.next() != Some("time") {
            return Err(format!("{file}: the first column must be 'time'"));
        }
        let columns: Vec<String> = names.map(str::to_string).collect();
        let mut times = Vec::new();
        let mut data = vec![Vec::new(); columns.len()];
        for (ln, line) in lines {
            let mut cells = line.split(',');
            let bad = |what: &str| format!("{file}: line {}: {what}", ln + 1);
            let t = cells
                .next()
                .and_then(parse_cell)
                .ok_or_else(|| bad("bad time"))?;
            if times.last().is_some_and(|&last| t < last) {
                return Err(bad("times must not decrease"));
            }
            times.push(t);
            let mut n = 0;
            for (col, c) in data.iter_mut().zip(cells.by_ref()) {
                col.push(parse_cell(c).ok_or_else(|| bad(&format!("'{}' is not a number", c)))?);
                n += 1;
            }
            if n != columns.len() || cells.next().is_some() {
                return Err(bad(&format!(
                    "the header has {} columns",
                    columns.len() + 1
                )));
            }
        }
        if times.is_empty() {
            return Err(format!("{file}: no data rows"));
        }
        Ok(Record {
            file: file.to_string(),
            times,
            columns,
            data,
        })
    }
}

fn parse_cell(s: &str) -> Option<f64> {
    match s.trim() {
        "true" => Some(1.0),
        "false" => Some(0.0),
        t => t.parse().ok(),
    }
}

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub enum Metric {
    /// Steady amplitude of `signal` at `omega` (rad/s).
    Amplitude {
        /// Column name, `component.variable`.
        signal: String,
        /// Angular frequency, rad/s.
        omega: f64,
    },
    /// RMS of `signal`.
    Rms {
        /// Column name, `component.variable`.
        signal: String,
    },
    /// Peak |leg length − nominal| of the plant `component` (`leg_length_1` … `_6`), m.
    PeakStroke {
        /// The plant's component name.
        component: String,
    },
    /// Peak |leg force| of the controller `component` (`leg_force_1` … `_6`), N.
    PeakForce {
        /// The controller's component name.
        component: String,
    },
    /// Worst ISS band ratio of the translational accelerations `component.{acceleration}x`,
    /// `…y`, `…z` (m/s²): by default the plant's `payload_ax`, `_ay`, `_az`.
    IssRatio {
        /// The component name.
        component: String,
        /// The variables' common prefix (default `payload_a`; `base_a` for a disturbance's
        /// base motion).
        acceleration: String,
    },
}

/// One named metric over a time window.
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    /// Output name.
    pub name: String,
    /// The metric.
    pub metric: Metric,
    /// Window start, s (inclusive).
    pub from: f64,
    /// Window end, s (inclusive).
    pub to: f64,
}

/// A metric value: a number, or a label (the worst ISS axis).
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A number (may be non-finite).
    Number(f64),
    /// A label.
    Label(&'static str),
}

/// Axis labels of the translational DOFs.
const AXES: [&str; 3] = ["x", "y", "z"];

impl Request {
    /// Parses `name=NAME,kind=KIND,...`: kinds `amplitude` (`signal`, `omega`), `rms`
    /// (`signal`), `peak_stroke` / `iss_ratio` (`component`, default `plant`; `iss_ratio` also
    /// `acceleration`, default `payload_a`), `peak_force`
    /// (`component`, default `controller`); optional `from`, `to` (s).
    pub fn parse(s: &str) -> Result<Request, String> {
        let mut kv = std::collections::BTreeMap::new();
        for item in s.split(',').filter(|i| !i.trim().is_empty()) {
            let (k, v) = item
                .split_once('=')
                .ok_or_else(|| format!("metric '{s}': '{item}' is not KEY=VALUE"))?;
            if kv.insert(k.trim(), v.trim()).is_some() {
                return Err(format!("metric '{s}': '{}' given twice", k.trim()));
            }
        }
        let mut take = |k: &str| kv.remove(k);
        let name = take("name").ok_or_else(|| format!("metric '{s}': no name="))?;
        let kind = take("kind").ok_or_else(|| format!("metric '{name}': no kind="))?;
        let num = |k: &str, v: Option<&str>, default: f64| -> Result<f64, String> {
            v.map_or(Ok(default), |v| {
                parse_number(v).ok_or_else(|| format!("metric '{name}': {k}='{v}' is not a number"))
            })
        };
        let from = num("from", take("from"), f64::NEG_INFINITY)?;
        let to = num("to", take("to"), f64::INFINITY)?;
        let need = |v: Option<&str>, k: &str| {
            v.map(str::to_string)
                .ok_or_else(|| format!("metric '{name}' ({kind}) needs {k}="))
        };
        let metric = match kind {
            "amplitude" => {
                let signal = need(take("signal"), "signal")?;
                let omega = num("omega", Some(&need(take("omega"), "omega")?), 0.0)?;
                if !(omega > 0.0 && omega.is_finite()) {
                    return Err(format!("metric '{name}': omega must be > 0 rad/s"));
                }
                Metric::Amplitude { signal, omega }
            }
            "rms" => Metric::Rms {
                signal: need(take("signal"), "signal")?,
            },
            "peak_stroke" => Metric::PeakStroke {
                component: take("component").unwrap_or("plant").to_string(),
            },
            "peak_force" => Metric::PeakForce {
                component: take("component").unwrap_or("controller").to_string(),
            },
            "iss_ratio" => Metric::IssRatio {
                component: take("component").unwrap_or("plant").to_string(),
                acceleration: take("acceleration").unwrap_or("payload_a").to_string(),
            },
            other => {
                return Err(format!(
                    "metric '{name}': unknown kind '{other}' (amplitude, rms, peak_stroke, \
                     peak_force, iss_ratio)"
                ))
            }
        };
        if let Some(k) = kv.keys().next() {
            return Err(format!("metric '{name}' ({kind}): unknown key '{k}'"));
        }
        if from > to {
            return Err(format!("metric '{name}': window from {from} > to {to}"));
        }
        Ok(Request {
            name: name.to_string(),
            metric,
            from,
            to,
        })
    }

    /// Columns of the record this metric reads.
    #[must_use]
    pub fn signals(&self) -> Vec<String> {
        let legs = |c: &str, v: &str| (1..=LEG_COUNT).map(|i| format!("{c}.{v}_{i}")).collect();
        match &self.metric {
            Metric::Amplitude { signal, .. } | Metric::Rms { signal } => vec![signal.clone()],
            Metric::PeakStroke { component } => legs(component, "leg_length"),
            Metric::PeakForce { component } => legs(component, "leg_force"),
            Metric::IssRatio {
                component,
                acceleration,
            } => ["x", "y", "z"]
                .iter()
                .map(|a| format!("{component}.{acceleration}{a}"))
                .collect(),
        }
    }

    /// Evaluates the metric on `record`; `plant` gives the nominal leg lengths. Returns
    /// `(name, value)` pairs: one, or three for the ISS ratio (`NAME`, `NAME_band_hz`,
    /// `NAME_axis`).
    pub fn evaluate(
        &self,
        record: &Record,
        plant: &PlatformParams,
    ) -> Result<Vec<(String, Value)>, String> {
        let (k0, k1) = self.window(&record.times)?;
        let cols = self.columns(record)?;
        let t = &record.times[k0..k1];
        let col = |i: usize| &record.data[cols[i]][k0..k1];
        let one = |v: f64| Ok(vec![(self.name.clone(), Value::Number(v))]);
        match &self.metric {
            Metric::Amplitude { omega, .. } => one(amplitude(t, col(0), *omega)?),
            Metric::Rms { .. } => one(rms(col(0))),
            Metric::PeakStroke { .. } => {
                let l0 = Geometry::new(plant)
                    .map_err(|e| format!("metric '{}': {e}", self.name))?
                    .nominal_lengths;
                one(peak_abs((0..LEG_COUNT).map(|i| (col(i), l0[i]))))
            }
            Metric::PeakForce { .. } => one(peak_abs((0..LEG_COUNT).map(|i| (col(i), 0.0)))),
            Metric::IssRatio { .. } => {
                let dt = uniform_step(t).ok_or_else(|| {
                    format!(
                        "metric '{}': the ISS band ratio needs a uniformly sampled record of \
                         at least 16 samples in the window",
                        self.name
                    )
                })?;
                let spectra: Vec<BandSpectrum> = (0..3)
                    .map(|d| third_octave_rms(col(d), dt, BAND_RANGE_HZ.0, BAND_RANGE_HZ.1))
                    .collect();
                let (q, band, axis) = worst_ratio(&spectra);
                Ok(vec![
                    (self.name.clone(), Value::Number(q)),
                    (format!("{}_band_hz", self.name), Value::Number(band)),
                    (format!("{}_axis", self.name), Value::Label(AXES[axis])),
                ])
            }
        }
    }

    fn window(&self, times: &[f64]) -> Result<(usize, usize), String> {
        let k0 = times.partition_point(|&t| t < self.from);
        let k1 = times.partition_point(|&t| t <= self.to);
        if k1 <= k0 {
            return Err(format!(
                "metric '{}': no samples in the window [{}, {}] s (record {} to {} s)",
                self.name,
                self.from,
                self.to,
                times.first().copied().unwrap_or(f64::NAN),
                times.last().copied().unwrap_or(f64::NAN)
            ));
        }
        Ok((k0, k1))
    }

    fn columns(&self, record: &Record) -> Result<Vec<usize>, String> {
        self.signals()
            .iter()
            .map(|s| {
                record.columns.iter().position(|c| c == s).ok_or_else(|| {
                    format!(
                        "metric '{}': the record {} has no column '{s}'",
                        self.name, record.file
                    )
                })
            })
            .collect()
    }
}

fn parse_number(s: &str) -> Option<f64> {
    s.trim().parse::<f64>().ok()
}

/// Steady amplitude |Y| at ω: [`SineFit`] over the largest whole number of periods in `t`.
fn amplitude(t: &[f64], y: &[f64], omega: f64) -> Result<f64, String> {
    let period = 2.0 * std::f64::consts::PI / omega;
    let (t0, span) = (t[0], t[t.len() - 1] - t[0]);
    let dt = if t.len() > 1 {
        span / (t.len() - 1) as f64
    } else {
        0.0
    };
    // Samples t0 + k·dt, k < N, cover N·dt; the whole periods must fit in that coverage.
    let periods = ((span + dt) / period * (1.0 + 1e-9)).floor();
    if periods < 1.0 {
        return Err(format!(
            "the window ({span} s) is shorter than one period of {omega} rad/s ({period} s)"
        ));
    }
    let width = periods * period;
    let mut fit = SineFit::new(&[omega], t0, width, 1);
    let end = t0 + width - 0.5 * dt;
    for (&ti, &yi) in t.iter().zip(y).take_while(|(&ti, _)| ti < end) {
        fit.add(ti, &[yi]);
    }
    Ok(fit.solve()[0].amplitude[0].norm())
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

fn peak_abs<'a>(cols: impl Iterator<Item = (&'a [f64], f64)>) -> f64 {
    cols.flat_map(|(c, offset)| c.iter().map(move |v| (v - offset).abs()))
        .fold(0.0, f64::max)
}

/// The sample interval of a uniformly sampled record (relative spread ≤ 1e-6), ≥ 16 samples.
fn uniform_step(t: &[f64]) -> Option<f64> {
    if t.len() < 16 {
        return None;
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let ok = dt > 0.0
        && t.windows(2)
            .all(|w| ((w[1] - w[0]) - dt).abs() <= 1e-6 * dt);
    ok.then_some(dt)
}

/// Formats metric values as one JSON object, keys in order; numbers in Rust's shortest
/// round-trip form (a reader gets the exact f64 back), non-finite numbers as `null`.
#[must_use]
pub fn to_json(values: &[(String, Value)]) -> String {
    let mut s = String::from("{");
    for (i, (k, v)) in values.iter().enumerate() {
        if i > 0 {
            s.push_str(", ");
        }
        s.push_str(&json_string(k));
        s.push_str(": ");
        match v {
            Value::Number(x) if x.is_finite() => s.push_str(&format!("{x:?}")),
            Value::Number(_) => s.push_str("null"),
            Value::Label(l) => s.push_str(&json_string(l)),
        }
    }
    s.push('}');
    s
}

fn json_string(s: &str) -> String {
    let mut o = String::from("\"");
    for ch in s.chars() {
        match ch {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if (c as u32) < 0x20 => o.push_str(&format!("\\u{:04x}", c as u32)),
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(cols: &[&str], f: impl Fn(f64) -> Vec<f64>, h: f64, n: usize) -> Record {
        let mut text = format!("time,{}\n", cols.join(","));
        for k in 0..n {
            let t = k as f64 * h;
            let row: Vec<String> = f(t).iter().map(|v| format!("{v:e}")).collect();
            text.push_str(&format!("{t:e},{}\n", row.join(",")));
        }
        Record::parse("test.csv", &text).expect("valid table")
    }

    #[test]
    fn amplitude_and_rms_of_a_sine_on_a_drift() {
        let w = 60.6;
        let rec = table(
            &["plant.payload_x"],
            |t| vec![3e-8 * (w * t + 0.4).sin() + 1e-6 * (1.0 + 0.1 * t)],
            1e-4,
            20001,
        );
        let amp = Request::parse("name=a,kind=amplitude,signal=plant.payload_x,omega=60.6,from=1")
            .unwrap();
        let v = amp.evaluate(&rec, &PlatformParams::default()).unwrap();
        let Value::Number(a) = v[0].1 else { panic!() };
        assert!((a - 3e-8).abs() < 1e-13, "{a}");
        let r = Request::parse("name=r,kind=rms,signal=plant.payload_x").unwrap();
        let Value::Number(x) = r.evaluate(&rec, &PlatformParams::default()).unwrap()[0].1 else {
            panic!()
        };
        assert!(x > 1e-6 && x < 1.2e-6, "{x}");
    }

    #[test]
    fn stroke_is_measured_from_the_geometrys_nominal_lengths() {
        let p = PlatformParams::default();
        let l0 = Geometry::new(&p).unwrap().nominal_lengths;
        let names: Vec<String> = (1..=6).map(|i| format!("plant.leg_length_{i}")).collect();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let rec = table(
            &names,
            |t| {
                (0..6)
                    .map(|i| l0[i] + if i == 4 { -2e-3 * t } else { 1e-4 })
                    .collect()
            },
            0.1,
            11,
        );
        let q = Request::parse("name=s,kind=peak_stroke,to=0.5").unwrap();
        let Value::Number(s) = q.evaluate(&rec, &p).unwrap()[0].1 else {
            panic!()
        };
        assert!((s - 1e-3).abs() < 1e-12, "{s}");
    }

    #[test]
    fn iss_ratio_of_a_tone_is_its_band_rms_over_the_limit() {
        // 20 Hz tone of amplitude A on y: band RMS A/√2 in the 20 Hz band, limit 16·20 µg.
        let a = 1e-3;
        let rec = table(
            &["plant.payload_ax", "plant.payload_ay", "plant.payload_az"],
            |t| vec![0.0, a * (2.0 * std::f64::consts::PI * 20.0 * t).sin(), 0.0],
            1e-3,
            1 << 14,
        );
        let q = Request::parse("name=iss,kind=iss_ratio").unwrap();
        let v = q.evaluate(&rec, &PlatformParams::default()).unwrap();
        let want = a / 2f64.sqrt() / crate::octave::MICRO_G / (16.0 * 19.952_623_149_688_8);
        let Value::Number(r) = v[0].1 else { panic!() };
        assert!((r / want - 1.0).abs() < 0.02, "{r} vs {want}");
        assert_eq!(v[2].1, Value::Label("y"));
        let q = Request::parse("name=b,kind=iss_ratio,component=disturbance,acceleration=base_a")
            .unwrap();
        assert_eq!(q.signals()[2], "disturbance.base_az");
    }

    #[test]
    fn bad_requests_and_records_are_named() {
        assert!(Request::parse("name=a,kind=amplitude,signal=x")
            .unwrap_err()
            .contains("omega"));
        assert!(Request::parse("name=a,kind=wobble")
            .unwrap_err()
            .contains("unknown kind"));
        assert!(Request::parse("name=a,kind=rms,signal=s,colour=red")
            .unwrap_err()
            .contains("colour"));
        let rec = table(&["a.b"], |t| vec![t], 0.1, 5);
        let q = Request::parse("name=r,kind=rms,signal=a.c").unwrap();
        assert!(q
            .evaluate(&rec, &PlatformParams::default())
            .unwrap_err()
            .contains("a.c"));
        let q = Request::parse("name=r,kind=rms,signal=a.b,from=7").unwrap();
        assert!(q
            .evaluate(&rec, &PlatformParams::default())
            .unwrap_err()
            .contains("window"));
    }

    #[test]
    fn records_parse_booleans_and_name_bad_lines() {
        let r = Record::parse("r.csv", "time,a.b,a.on\n0,1.5e0,false\n1e-1,-2,true\n\n").unwrap();
        assert_eq!(r.columns, ["a.b", "a.on"]);
        assert_eq!(
            (r.times.clone(), r.data.clone()),
            (vec![0.0, 0.1], vec![vec![1.5, -2.0], vec![0.0, 1.0]])
        );
        for (text, want) in [
            ("t,a\n0,1\n", "first column"),
            ("time,a\n0,x\n", "line 2: 'x'"),
            ("time,a\n0,1,2\n", "line 2: the header has 2"),
            ("time,a,b\n0,1\n", "line 2: the header has 3"),
            ("time,a\n1,1\n0,1\n", "line 3: times must not decrease"),
            ("time,a\n", "no data rows"),
        ] {
            let e = Record::parse("r.csv", text).unwrap_err();
            assert!(e.contains(want) && e.starts_with("r.csv"), "{e}");
        }
    }

    #[test]
    fn json_round_trips_and_escapes() {
        let v = vec![
            ("a".to_string(), Value::Number(0.1 + 0.2)),
            ("b\"".to_string(), Value::Number(f64::NAN)),
            ("c".to_string(), Value::Label("x")),
        ];
        assert_eq!(
            to_json(&v),
            "{\"a\": 0.30000000000000004, \"b\\\"\": null, \"c\": \"x\"}"
        );
    }
}
