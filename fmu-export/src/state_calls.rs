//! The FMU-state calls, the same in FMI 2.0 and 3.0 (`fmi2GetFMUstate` / `fmi3GetFMUState`
//! and the serialization functions): a state is a boxed [`Snapshot`] behind the importer's
//! pointer, serialized with the layer's versioned format (module `state`).

use crate::api::ApiFn;
use crate::ffi::guard;
use crate::instance::{CallError, Snapshot};
use crate::logger::Status;
use crate::model::Model;
use std::ffi::{c_int, c_void};

/// Stores a snapshot behind `*state`, reusing an earlier allocation when the importer passes one.
unsafe fn store_state(state: *mut *mut c_void, s: Snapshot) -> Result<(), CallError> {
    if state.is_null() {
        return Err(CallError("FMUstate pointer is null".into()));
    }
    if (*state).is_null() {
        *state = Box::into_raw(Box::new(s)).cast();
    } else {
        *(*state).cast::<Snapshot>() = s;
    }
    Ok(())
}

unsafe fn state_ref<'a>(state: *const c_void) -> Result<&'a Snapshot, CallError> {
    if state.is_null() {
        return Err(CallError("FMUstate is null".into()));
    }
    Ok(&*state.cast::<Snapshot>())
}

/// # Safety
/// FMI 2.0 pointer rules (shared with FMI 3.0).
pub unsafe fn get_fmu_state<M: Model>(
    c: *mut c_void,
    state: *mut *mut c_void,
    fname: &'static ApiFn,
) -> c_int {
    guard::<M>(c, fname, |i| {
        store_state(state, i.get_state()?)?;
        Ok(Status::Ok)
    })
}

/// # Safety
/// FMI pointer rules.
pub unsafe fn set_fmu_state<M: Model>(
    c: *mut c_void,
    state: *mut c_void,
    fname: &'static ApiFn,
) -> c_int {
    guard::<M>(c, fname, |i| i.set_state(state_ref(state)?))
}

/// # Safety
/// FMI pointer rules.
pub unsafe fn free_fmu_state<M: Model>(
    c: *mut c_void,
    state: *mut *mut c_void,
    fname: &'static ApiFn,
) -> c_int {
    guard::<M>(c, fname, |_| {
        if !state.is_null() && !(*state).is_null() {
            drop(Box::from_raw((*state).cast::<Snapshot>()));
            *state = std::ptr::null_mut();
        }
        Ok(Status::Ok)
    })
}

/// # Safety
/// FMI pointer rules.
pub unsafe fn serialized_size<M: Model>(
    c: *mut c_void,
    state: *mut c_void,
    size: *mut usize,
    fname: &'static ApiFn,
) -> c_int {
    guard::<M>(c, fname, |i| {
        if size.is_null() {
            return Err(CallError("size pointer is null".into()));
        }
        *size = i.serialize(state_ref(state)?).len();
        Ok(Status::Ok)
    })
}

/// # Safety
/// FMI pointer rules.
pub unsafe fn serialize<M: Model>(
    c: *mut c_void,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
    fname: &'static ApiFn,
) -> c_int {
    guard::<M>(c, fname, |i| {
        let data = i.serialize(state_ref(state)?);
        if size < data.len() {
            return Err(CallError(format!(
                "buffer of {size} bytes is smaller than the state ({} bytes)",
                data.len()
            )));
        }
        if bytes.is_null() {
            return Err(CallError("serializedState is a null pointer".into()));
        }
        std::ptr::copy_nonoverlapping(data.as_ptr(), bytes, data.len());
        Ok(Status::Ok)
    })
}

/// # Safety
/// FMI pointer rules.
pub unsafe fn deserialize<M: Model>(
    c: *mut c_void,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
    fname: &'static ApiFn,
) -> c_int {
    guard::<M>(c, fname, |i| {
        if size > MAX_STATE_BYTES {
            return Err(CallError(format!(
                "serialized state of {size} bytes is larger than the {MAX_STATE_BYTES} this FMU \
                 ever writes"
            )));
        }
        let s = i.deserialize(slice_bytes(bytes, size)?)?;
        store_state(state, s)?;
        Ok(Status::Ok)
    })
}

/// The largest serialized FMU state accepted (64 MiB; the layer's own are a few kB).
pub const MAX_STATE_BYTES: usize = 1 << 26;

/// The serialized state as bytes: null only for size 0, bounded by [`MAX_STATE_BYTES`].
unsafe fn slice_bytes<'a>(p: *const u8, n: usize) -> Result<&'a [u8], CallError> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(CallError(format!(
            "serializedState is a null pointer for {n} bytes"
        )));
    }
    Ok(std::slice::from_raw_parts(p, n))
}
