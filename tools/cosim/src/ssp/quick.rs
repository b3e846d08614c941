//! Quick mode: FMUs wired by matching variable names, without a system description file.

use super::structure::{Component, Connection, SystemDescription};
use crate::error::{Error, Result};
use crate::fmu::Fmu;
use std::path::{Path, PathBuf};
use std::sync::Arc;

impl SystemDescription {
    /// Quick mode: the FMUs connected by matching names (an input takes the output of the same
    /// name of another component). Components are named after the models (`_2`, `_3`, … for
    /// repeats). An input name that two other components output is an error. One FMU brings
    /// its `DefaultExperiment` ([`SystemDescription::fmu_experiment`]).
    pub fn quick(paths: &[PathBuf]) -> Result<SystemDescription> {
        let mut fmus = Vec::new();
        for p in paths {
            fmus.push(Fmu::load(p)?);
        }
        Self::quick_from(fmus)
    }

    /// Quick mode from FMUs already loaded.
    pub fn quick_from(fmus: Vec<Arc<Fmu>>) -> Result<SystemDescription> {
        let mut names: Vec<String> = Vec::new();
        for f in &fmus {
            let base = f.md.model_name.clone();
            let mut n = base.clone();
            let mut k = 2;
            while names.contains(&n) {
                n = format!("{base}_{k}");
                k += 1;
            }
            names.push(n);
        }
        let mut connections = Vec::new();
        for (j, g) in fmus.iter().enumerate() {
            for inp in g.inputs() {
                let sources: Vec<usize> = fmus
                    .iter()
                    .enumerate()
                    .filter(|(i, f)| *i != j && f.outputs().any(|o| o.name == inp.name))
                    .map(|(i, _)| i)
                    .collect();
                if sources.len() > 1 {
                    return Err(Error::new(
                        "quick mode",
                        format!("input {}.{}", names[j], inp.name),
                        format!(
                            "ambiguous: output {} of {}",
                            inp.name,
                            sources
                                .iter()
                                .map(|i| names[*i].as_str())
                                .collect::<Vec<_>>()
                                .join(" and ")
                        ),
                    ));
                }
                if let Some(&i) = sources.first() {
                    connections.push(Connection {
                        start_element: Some(names[i].clone()),
                        start_connector: inp.name.clone(),
                        end_element: Some(names[j].clone()),
                        end_connector: inp.name.clone(),
                        suppress_unit_conversion: false,
                        line: 0,
                    });
                }
            }
        }
        let start = fmus
            .iter()
            .filter_map(|f| f.md.default_experiment.as_ref()?.start_time)
            .next();
        let mut d = SystemDescription::empty("quick mode", "quick", Path::new("."));
        d.components = fmus
            .iter()
            .zip(&names)
            .map(|(f, n)| Component {
                name: n.clone(),
                source: f.file.clone(),
                path: Some(PathBuf::from(&f.file)),
                connectors: Vec::new(),
                step: None,
                line: 0,
            })
            .collect();
        d.connections = connections;
        d.start_time = start;
        // One FMU is a complete experiment: it says how long and with which step (as fmpy and
        // fmusim take it). Several FMUs' experiments need not agree: only the start is taken.
        if let [f] = &fmus[..] {
            d.fmu_experiment = f.md.default_experiment.clone();
            d.stop_time = d.fmu_experiment.as_ref().and_then(|e| e.stop_time);
        }
        d.loaded = Some(fmus);
        Ok(d)
    }
}
