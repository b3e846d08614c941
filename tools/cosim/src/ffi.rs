//! The C library functions and the logger shim the importer hands to FMI 2.0 FMUs. The FMI
//! declarations themselves are `fmi-abi`'s.

use fmi_abi::fmi2::{fmi2ComponentEnvironment, fmi2Status, fmi2String};
use std::ffi::c_void;

extern "C" {
    pub fn calloc(nobj: usize, size: usize) -> *mut c_void;
    pub fn free(obj: *mut c_void);
    /// csrc/logger.c: formats with vsnprintf and forwards to the sink at the start of `env`.
    pub fn cosim_fmi2_logger(
        env: fmi2ComponentEnvironment,
        instance_name: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
}
