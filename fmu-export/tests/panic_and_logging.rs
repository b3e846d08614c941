//! A model that panics must not take the host down: the panic is caught at the C ABI, logged,
//! and the instance becomes fatal (only freeing it is allowed). Each log category is a switch:
//! with logging off at instantiation FMI 3.0 delivers only errors and fatal errors, and
//! fmi3SetDebugLogging turns the named categories on or off one by one.

use fmu_export::{
    export_fmu, Logger, Model, ModelError, ModelInfo, Real, StateReader, StateWriter, TableBuilder,
    Values, Var,
};
use std::ffi::{c_char, c_int, c_void, CStr};
use std::sync::Mutex;

#[derive(Clone)]
struct Vars {
    u: Real,
    y: Real,
}

struct Panicky {
    vars: Vars,
}

impl Model for Panicky {
    type Vars = Vars;
    fn info() -> ModelInfo {
        ModelInfo {
            model_name: "Panicky",
            model_identifier: "Panicky",
            description: "panics in doStep when u > 1; logs an event every step",
            version: "0",
            default_start_time: 0.0,
            default_stop_time: 1.0,
            default_step_size: 0.1,
            can_handle_variable_communication_step_size: true,
            log_categories: &[],
        }
    }
    fn declare(t: &mut TableBuilder) -> Vars {
        let u = t.real(Var::input("u", 0.0));
        let y = t.real(Var::output("y").depends_on(&[u.vr]));
        Vars { u, y }
    }
    fn initialize(
        vars: &Vars,
        _v: &Values,
        _t0: f64,
        _log: &mut Logger,
    ) -> Result<Self, ModelError> {
        Ok(Self { vars: vars.clone() })
    }
    fn update_outputs(&mut self, v: &mut Values) {
        v[self.vars.y] = 2.0 * v[self.vars.u];
    }
    fn do_step(
        &mut self,
        v: &mut Values,
        t: f64,
        _h: f64,
        log: &mut Logger,
    ) -> Result<(), ModelError> {
        log.event(&format!("step at {t}"));
        if v[self.vars.u] > 1.0 {
            panic!("u too large");
        }
        if v[self.vars.u] < -1.0 {
            log.warning("u is very negative");
        }
        Ok(())
    }
    fn save_state(&self, _w: &mut StateWriter) {}
    fn load_state(&mut self, _r: &mut StateReader) -> Result<(), ModelError> {
        Ok(())
    }
}

export_fmu!(Panicky);

use fmi_abi::fmi3::linked::*;

static LOG: Mutex<Vec<(c_int, String, String)>> = Mutex::new(Vec::new());

unsafe extern "C" fn logger(
    _env: *mut c_void,
    status: c_int,
    cat: *const c_char,
    msg: *const c_char,
) {
    LOG.lock().unwrap().push((
        status,
        CStr::from_ptr(cat).to_string_lossy().into(),
        CStr::from_ptr(msg).to_string_lossy().into(),
    ));
}

fn step(c: *mut c_void, t: f64) -> c_int {
    let (mut a, mut b, mut e, mut l) = (false, false, false, 0.0);
    unsafe { fmi3DoStep(c, t, 0.1, false, &mut a, &mut b, &mut e, &mut l) }
}

#[test]
fn panic_is_caught_logged_and_makes_the_instance_fatal() {
    let token = std::ffi::CString::new(__fmu_spec().description.token.clone()).unwrap();
    unsafe {
        let c = fmi3InstantiateCoSimulation(
            c"p".as_ptr(),
            token.as_ptr(),
            std::ptr::null(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            std::ptr::null_mut(),
            Some(logger),
            None,
        );
        assert!(!c.is_null());
        assert_eq!(
            fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            0
        );
        assert_eq!(fmi3ExitInitializationMode(c), 0);

        // Logging off (FMI 3.0): only errors and fatal errors are delivered.
        let u = [1u32];
        let since = |n: usize| LOG.lock().unwrap()[n..].to_vec();
        let cats_of = |l: &[(c_int, String, String)]| {
            let mut c: Vec<String> = l.iter().map(|(_, c, _)| c.clone()).collect();
            c.dedup();
            c
        };
        let n0 = LOG.lock().unwrap().len();
        assert_eq!(fmi3SetFloat64(c, u.as_ptr(), 1, [-2.0].as_ptr(), 1), 0);
        assert_eq!(step(c, 0.0), 0);
        assert!(since(n0).is_empty(), "{:?}", since(n0));
        // Categories switch one by one (FMI 3.0.2 §2.3.1); the others stay as they are.
        let warn = [c"logStatusWarning".as_ptr()];
        let events = [c"logEvents".as_ptr()];
        assert_eq!(fmi3SetDebugLogging(c, true, 1, warn.as_ptr()), 0);
        let n1 = LOG.lock().unwrap().len();
        assert_eq!(step(c, 0.1), 0);
        assert_eq!(cats_of(&since(n1)), ["logStatusWarning"], "{:?}", since(n1));
        assert!(since(n1)[0].2.contains("very negative"));
        assert_eq!(fmi3SetDebugLogging(c, true, 1, events.as_ptr()), 0);
        let n2 = LOG.lock().unwrap().len();
        assert_eq!(step(c, 0.2), 0);
        assert_eq!(
            cats_of(&since(n2)),
            ["logEvents", "logStatusWarning"],
            "{:?}",
            since(n2)
        );
        assert_eq!(fmi3SetDebugLogging(c, false, 1, warn.as_ptr()), 0);
        let n3 = LOG.lock().unwrap().len();
        assert_eq!(fmi3SetFloat64(c, u.as_ptr(), 1, [0.5].as_ptr(), 1), 0);
        assert_eq!(step(c, 0.3), 0);
        assert_eq!(cats_of(&since(n3)), ["logEvents"], "{:?}", since(n3));
        assert!(since(n3)[0].2.contains("step at 0.3"));
        // nCategories = 0 switches every category.
        assert_eq!(fmi3SetDebugLogging(c, true, 0, std::ptr::null()), 0);
        let n4 = LOG.lock().unwrap().len();
        assert_eq!(fmi3SetFloat64(c, u.as_ptr(), 1, [-2.0].as_ptr(), 1), 0);
        assert_eq!(step(c, 0.4), 0);
        assert_eq!(
            cats_of(&since(n4)),
            ["logCalls", "logEvents", "logStatusWarning"],
            "{:?}",
            since(n4)
        );
        assert_eq!(fmi3SetFloat64(c, u.as_ptr(), 1, [0.5].as_ptr(), 1), 0);
        assert_eq!(step(c, 0.5), 0);
        let t = 0.6;
        assert_eq!(
            fmi3SetDebugLogging(c, false, 1, [c"logCalls".as_ptr()].as_ptr()),
            0
        );
        // Output feedthrough is current after a set.
        let y = [2u32];
        let mut out = [0.0];
        assert_eq!(fmi3GetFloat64(c, y.as_ptr(), 1, out.as_mut_ptr(), 1), 0);
        assert_eq!(out[0], 1.0);

        // The panic stays on this side of the ABI.
        assert_eq!(fmi3SetFloat64(c, u.as_ptr(), 1, [5.0].as_ptr(), 1), 0);
        assert_eq!(step(c, t), 4, "a panic must return fmi3Fatal");
        assert!(LOG
            .lock()
            .unwrap()
            .iter()
            .any(|(s, _, m)| *s == 4 && m.contains("caught panic") && m.contains("u too large")));
        // Fatal: everything but freeing is refused.
        assert_eq!(fmi3GetFloat64(c, y.as_ptr(), 1, out.as_mut_ptr(), 1), 4);
        assert_eq!(step(c, t), 4);
        fmi3FreeInstance(c);
    }
}
