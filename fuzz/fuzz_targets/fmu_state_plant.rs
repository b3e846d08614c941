//! FMU-state decoding of the StewartPlatform (see state.rs).
#![no_main]

#[path = "state.rs"]
mod state;

models! {
    PLANT: fmu_plant::StewartPlatform,
}
