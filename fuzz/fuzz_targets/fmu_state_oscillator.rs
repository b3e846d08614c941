//! FMU-state decoding of the Oscillator (the layer's test model) (see state.rs).
#![no_main]

#[path = "state.rs"]
mod state;

models! {
    OSCILLATOR: fmu_oscillator::Oscillator,
}
