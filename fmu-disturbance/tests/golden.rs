//! Golden values: the broadband random source is built from IEEE basic operations and `sqrt`
//! (own RNG and logarithm; nalgebra's matrix exponential and Cholesky at construction, whose only
//! `libm` calls choose the Padé degree and scaling power), so its output bits are pinned here and
//! must be the same on every platform and build. (The analytic sources and the flutter modes use
//! the platform's `sin`/`cos`/`exp` and are bit-reproducible per platform.)

mod common;
use common::*;
use spacecraft_disturbance::rng::Xoshiro256;
use spacecraft_disturbance::{Disturbance, DisturbanceParams};

fn fnv(words: impl Iterator<Item = u64>) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for w in words {
        for b in w.to_le_bytes() {
            h ^= b as u64;
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

#[test]
fn gaussian_stream_is_pinned() {
    let mut g = Xoshiro256::from_seed(2024);
    let mut v = vec![];
    for _ in 0..5000 {
        let (a, b) = g.next_normal_pair();
        v.push(a.to_bits());
        v.push(b.to_bits());
    }
    let h = fnv(v.into_iter());
    println!("gaussian stream hash {h:#018x}");
    assert_eq!(h, GAUSSIAN_HASH);
}

#[test]
fn random_source_output_is_pinned() {
    let p = DisturbanceParams {
        random_enabled: true,
        random_psd: [1.0, 2.0, 3.0, 1e-10, 2e-10, 3e-10],
        random_seed: 1,
        ..all_off()
    };
    let mut d = Disturbance::new(&p, 0.0).unwrap();
    let run = run_samples(&mut d, 10_000);
    let h = fnv(run.iter().flat_map(|r| r[..18].to_vec()).map(f64::to_bits));
    println!(
        "random source hash {h:#018x}, last base_ax {:.17e}",
        run[10_000][12]
    );
    assert_eq!(h, RANDOM_HASH);
}

const GAUSSIAN_HASH: u64 = 0xde14_6f0c_d41a_b8d9;
const RANDOM_HASH: u64 = 0xc78a_44f4_f322_cf5d;
