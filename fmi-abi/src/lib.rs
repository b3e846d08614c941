//! The FMI 2.0 and FMI 3.0 C ABI, declared once for the whole workspace.
//!
//! Layer: the bottom of the workspace next to `model-description`; it imports no workspace
//! crate (only `libloading`). Exporters (`fmu-export`), importers (`cosim`), the C-API tests
//! and the fuzz targets take every FMI type and signature from here.
//!
//! Each standard has a module ([`fmi2`], [`fmi3`]) with the types of its platform header, the
//! constants of its enums under the header's names, the callback types, and one list of its
//! functions, [`fmi2_functions!`] and [`fmi3_functions!`]. That list is the only place a
//! signature is written. It expands, here, to
//! - a function-pointer type per function, named as the header names it (`fmi2DoStepTYPE`);
//! - a table of every function, [`fmi2::Functions`] / [`fmi3::Functions`], each entry an
//!   `Option` (a library need not export the functions of an interface it lacks), filled from
//!   a loaded library ([`fmi2::Functions::load`]) or, with the `linked` feature, from the
//!   symbols linked into the program ([`fmi2::Functions::linked`]);
//! - with `linked`, the `extern "C"` declarations themselves ([`fmi2::linked`]).
//!
//! An exporter passes its own macro to the list to define the functions (see `fmu-export`).
//!
//! Callback pointer types are `Option`s, since C allows NULL for each of them.
#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]

pub mod fmi2;
pub mod fmi3;
mod table;

pub use table::Missing;
