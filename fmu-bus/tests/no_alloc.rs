//! `step`, `acceleration`, the mount kinematics and the state encoding do not touch the heap.

use nalgebra::Vector3;
use spacecraft_bus::{state, Bus, BusParams, InitialState, Loads, Wrench};
#[global_allocator]
static GLOBAL: alloc_counter::Counting = alloc_counter::Counting;

#[test]
fn stepping_does_not_allocate() {
    let p = BusParams {
        initial: InitialState {
            angular_velocity: Vector3::new(0.1, -0.2, 0.3),
            ..InitialState::default()
        },
        ..BusParams::default()
    };
    let mut bus = Bus::new(&p, 0.0);
    let mut loads = Loads {
        reaction: Wrench::from_six(&[1.0, -2.0, 0.5, 0.1, 0.0, -0.3]),
        ..Loads::default()
    };
    loads.ext[1].force = Vector3::new(0.0, 3.0, 0.0);
    let (sink, n) = alloc_counter::count(|| {
        let mut sink = 0.0;
        for _ in 0..2000 {
            bus.step(&loads, 1e-3).unwrap();
            let a = bus.acceleration(&loads);
            sink += bus.base_pose()[0] + bus.base_velocity()[3] + bus.base_acceleration(&a)[2];
            sink += bus.angular_momentum().x + bus.kinetic_energy();
            let b = state::to_bytes(bus.state());
            bus.set_state(state::from_bytes(&b).unwrap());
        }
        sink
    });
    assert!(sink.is_finite());
    assert_eq!(n, 0, "heap allocations in the stepping path");
}
