//! SSP 1.0 system descriptions: `.ssp` archives and bare `.ssd` files (with their `.ssv`
//! parameter sets), and the quick mode that wires FMUs by matching names. Packing is in
//! [`crate::pack`], Connectors against FMUs in [`crate::connectors`].
//!
//! Elements and attributes are matched on local names, so any namespace prefixes work.
//!
//! Sources (`Component@source`, `ParameterBinding@source`) are looked up, in this order:
//! 1. relative to the folder of the `.ssd` (for an `.ssp`: the archive's root),
//! 2. by file name in that folder (so `resources/maglev_pd_plant.ssv` finds
//!    `examples/maglev_pd_plant.ssv`),
//! 3. by file name in each `--resources DIR` given (e.g. `target/fmu/fmi2`).
//!
//! `file:` URIs are taken as paths.
//!
//! Messages name files as the user gave them: a member of an archive is `X.ssp/member`, never
//! the temporary folder the archive is unpacked into.
//!
//! Modules, top-down: [`archive`] (`.ssp` / `.ssd` in, the entry points) and [`quick`] (quick
//! mode) → [`ssd`] (the SSD's structure: system, components, connectors, connections) →
//! [`bindings`] (parameter bindings mapped onto component variables) → [`ssv`] (SSV parameter
//! sets, literal values) → [`sources`] (where files are looked up, how messages name them) →
//! [`structure`] (the types all of them fill in). Loading the FMUs of a description
//! ([`SystemDescription::load_fmus`]) checks its Connectors, so it lives a layer up, in
//! [`crate::connectors`].

mod archive;
mod bindings;
mod quick;
mod sources;
mod ssd;
mod ssv;
mod structure;

pub use sources::resolve_source;
pub use ssv::{parse_ssv, SsvParameter};
pub use structure::{
    Component, Connection, Connector, ConnectorKind, Literal, ParameterValue, SystemDescription,
};
