//! The getters and setters of both standards: one checked path from the importer's arrays to
//! the instance. FMI 3.0 passes `nValues` beside `nValueReferences` and must pass equal counts
//! (every variable of this layer is a scalar); FMI 2.0 has one count.

use crate::api::ApiFn;
use crate::ffi::{cstrs, guard, slice, slice_mut};
use crate::instance::{CallError, CallResult, Instance};
use crate::model::Model;
use std::ffi::{c_char, c_int};

/// The arrays' names in the standard's own words, for the error messages.
fn names(nv: Option<usize>) -> (&'static str, &'static str) {
    match nv {
        Some(_) => ("valueReferences", "values"),
        None => ("vr", "value"),
    }
}

/// The number of values: `nValues` (FMI 3.0) must equal `nValueReferences`.
pub(crate) fn count(n: usize, nv: Option<usize>) -> Result<usize, CallError> {
    match nv {
        Some(nv) if nv != n => Err(CallError(format!(
            "{n} value references but nValues = {nv} (all variables are scalars)"
        ))),
        _ => Ok(n),
    }
}

/// A typed getter: counts and pointers checked, then the instance reads.
///
/// # Safety
/// FMI pointer rules: `vr` and `v` valid for `n` (and `nv`) elements or null.
pub unsafe fn get<M: Model, T>(
    c: *mut std::ffi::c_void,
    fname: &'static ApiFn,
    vr: *const u32,
    n: usize,
    v: *mut T,
    nv: Option<usize>,
    read: impl FnOnce(&mut Instance<M>, &[u32], &mut [T]) -> CallResult,
) -> i32 {
    guard::<M>(c, fname, |i| {
        let (nvr, nval) = names(nv);
        let len = count(n, nv)?;
        read(i, slice(vr, n, nvr)?, slice_mut(v, len, nval)?)
    })
}

/// A typed setter: counts and pointers checked, then the instance checks and writes.
///
/// # Safety
/// As [`get`].
pub unsafe fn set<M: Model, T>(
    c: *mut std::ffi::c_void,
    fname: &'static ApiFn,
    vr: *const u32,
    n: usize,
    v: *const T,
    nv: Option<usize>,
    write: impl FnOnce(&mut Instance<M>, &[u32], &[T]) -> CallResult,
) -> i32 {
    guard::<M>(c, fname, |i| {
        let (nvr, nval) = names(nv);
        let len = count(n, nv)?;
        write(i, slice(vr, n, nvr)?, slice(v, len, nval)?)
    })
}

/// The string setter: every pointer must be a C string.
///
/// # Safety
/// As [`get`]; each non-null string NUL-terminated.
pub unsafe fn set_strings<M: Model>(
    c: *mut std::ffi::c_void,
    fname: &'static ApiFn,
    vr: *const u32,
    n: usize,
    v: *const *const c_char,
    nv: Option<usize>,
) -> i32 {
    guard::<M>(c, fname, |i: &mut Instance<M>| {
        let (nvr, nval) = names(nv);
        let len = count(n, nv)?;
        i.set_string(slice(vr, n, nvr)?, &cstrs(v, len, nval)?)
    })
}

/// FMI 2.0 Booleans are C `int`s.
pub fn get_bool_fmi2<M: Model>(i: &mut Instance<M>, vrs: &[u32], out: &mut [c_int]) -> CallResult {
    i.get_bool(vrs, out, c_int::from)
}

/// FMI 3.0 Booleans are C `bool`s.
pub fn get_bool_fmi3<M: Model>(i: &mut Instance<M>, vrs: &[u32], out: &mut [bool]) -> CallResult {
    i.get_bool(vrs, out, |b| b)
}

/// FMI 3.0 Booleans set as bytes, not `bool`s: an importer may pass any non-zero byte for
/// true, which is no valid Rust `bool`.
pub fn set_bool_bytes<M: Model>(i: &mut Instance<M>, vrs: &[u32], xs: &[u8]) -> CallResult {
    i.set_bool(vrs, xs)
}
