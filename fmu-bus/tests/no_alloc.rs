//! `step`, `acceleration`, the mount kinematics and the state encoding do not touch the heap.

use nalgebra::Vector3;
use spacecraft_bus::{state, Bus, BusParams, InitialState, Loads, Wrench};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            COUNT.with(|n| n.set(n.get() + 1));
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            COUNT.with(|n| n.set(n.get() + 1));
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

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
    COUNTING.with(|c| c.set(true));
    let mut sink = 0.0;
    for _ in 0..2000 {
        bus.step(&loads, 1e-3).unwrap();
        let a = bus.acceleration(&loads);
        sink += bus.base_pose()[0] + bus.base_velocity()[3] + bus.base_acceleration(&a)[2];
        sink += bus.angular_momentum().x + bus.kinetic_energy();
        let b = state::to_bytes(bus.state());
        bus.set_state(state::from_bytes(&b).unwrap());
    }
    COUNTING.with(|c| c.set(false));
    assert!(sink.is_finite());
    assert_eq!(
        COUNT.with(|n| n.get()),
        0,
        "heap allocations in the stepping path"
    );
}
