//! FMU-state decoding of the SpacecraftDisturbance (see state.rs).
#![no_main]

#[path = "state.rs"]
mod state;

models! {
    DISTURBANCE: spacecraft_disturbance::fmu::SpacecraftDisturbance,
}
