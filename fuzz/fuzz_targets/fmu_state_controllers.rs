//! FMU-state decoding of the LadrcController, PdController and PassiveController (see state.rs).
#![no_main]

#[path = "state.rs"]
mod state;

models! {
    LADRC: fmu_controller::fmi::ControllerFmu<fmu_controller::Ladrc>,
    PD: fmu_controller::fmi::ControllerFmu<fmu_controller::Pd>,
    PASSIVE: fmu_controller::fmi::ControllerFmu<fmu_controller::Passive>,
}
