//! `step`, `advance_samples`, `outputs_at` and state get/set/serialise do not touch the heap.

use spacecraft_disturbance::{Disturbance, DisturbanceParams};
#[global_allocator]
static GLOBAL: alloc_counter::Counting = alloc_counter::Counting;

#[test]
fn stepping_does_not_allocate() {
    let mut p = DisturbanceParams {
        rwa_enabled: true,
        rwa_speed_final_rpm: 3000.0,
        rwa_ramp_duration: 1.0,
        flutter_enabled: true,
        thermal_snap_enabled: true,
        thermal_snap_period: 0.1,
        random_enabled: true,
        ..DisturbanceParams::default()
    };
    p.flutter[0].amplitude = 1e-3;
    p.flutter[0].sustained = true;
    let mut d = Disturbance::new(&p, 0.0).unwrap();
    let (acc, n) = alloc_counter::count(|| {
        let mut acc = 0.0;
        let mut t = 0.0;
        for k in 1..=2000u64 {
            d.step(t, 1e-3);
            t = k as f64 * 1e-3;
            acc += d.outputs_at(t).base_acceleration[0];
        }
        let s = d.state();
        let bytes = d.serialize_state();
        d.set_state(&s).unwrap();
        d.deserialize_state(&bytes).unwrap();
        acc
    });
    assert!(acc.is_finite());
    assert_eq!(n, 0, "{n} heap allocations while stepping");

    // The counter does see allocations (so the test above can fail).
    let (v, n) = alloc_counter::count(|| std::hint::black_box(vec![1u8; 16]));
    drop(v);
    assert!(n >= 1);
}
