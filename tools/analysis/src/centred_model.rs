//! The exact sampled-data model of the centred LADRC loop (module docs of [`crate::centring`],
//! "Exact model"): the controller with its leg-length measurement identified from
//! `fmu_controller::Ladrc` itself, closed around the plant linearisation at the nominal pose.
//!
//! Below both the centring section ([`crate::centring`]) and the FMU check
//! ([`crate::centring_fmu`]), which compare their runs with it.

use fmu_controller::centring::{CentringParams, CentringSlotState, MAX_ORDER};
use fmu_controller::{Inputs as CInputs, Ladrc, LadrcParams, LadrcState, SampleLaw};
use nalgebra::{DMatrix, DVector};
use stewart::linearize::input_index;
use stewart::{linearize, OperatingPoint, PlatformParams};

use crate::config::{Case, Control, Platform};
use crate::exact::{base_forcing, probe_law, read_observer, set_observer, BaseHold};
use crate::linalg::{self, c, C64};

/// Controller state words: 4 per observer channel, 3 filter states per DOF.
const NXI: usize = 24 + 6 * MAX_ORDER;

/// The LADRC of the paper with `centring`.
#[must_use]
pub fn ladrc_params(centring: CentringParams) -> LadrcParams {
    let mut p = Case::new(Platform::Maglev, Control::PAPER_LADRC)
        .ladrc_params()
        .unwrap_or_default();
    p.centring = centring;
    p
}

/// The discrete LADRC with centring as a state space on (y, δL).
struct Identified {
    a: DMatrix<f64>,
    /// [B_y | B_L], NXI × 12.
    b: DMatrix<f64>,
    c: DMatrix<f64>,
    /// [D_y | D_L], 6 × 12.
    d: DMatrix<f64>,
}

fn identify(platform: &PlatformParams, params: LadrcParams) -> Result<Identified, String> {
    let params = LadrcParams {
        force_limit: f64::MAX,
        ..params
    };
    let mut law = Ladrc::for_platform(platform, params).map_err(|e| e.to_string())?;
    let gain = law.discretisation().measurement_gain();
    let l0 = law.centring().centring.as_ref().map_or([0.0; 6], |c| c.l0);
    let template = law.state();
    let make = |v: &[f64]| -> LadrcState {
        let mut s = template;
        set_observer(&mut s, gain, v);
        let mut f = CentringSlotState {
            started: true,
            ..CentringSlotState::default()
        };
        for i in 0..6 {
            for r in 0..MAX_ORDER {
                f.filter[i][r] = v[24 + MAX_ORDER * i + r];
            }
        }
        s.centring = f;
        s
    };
    let read = |s: &LadrcState| -> Vec<f64> {
        let mut v = vec![0.0; NXI];
        read_observer(s, &mut v);
        for i in 0..6 {
            v[24 + MAX_ORDER * i..24 + MAX_ORDER * (i + 1)].copy_from_slice(&s.centring.filter[i]);
        }
        v
    };
    let base_in = CInputs {
        leg_lengths: l0,
        ..CInputs::default()
    };
    // inputs 0..6 the pose, 6..12 the leg lengths
    let unit = |inp: &mut CInputs, j: usize| {
        if j < 6 {
            inp.pose[j] = 1.0;
        } else {
            inp.leg_lengths[j - 6] += 1.0;
        }
    };
    let [a, b, c, d] = probe_law(&mut law, (NXI, 12), make, read, &base_in, unit)?;
    Ok(Identified { a, b, c, d })
}

/// The sampled-data loop of the maglev platform with the LADRC and centring.
pub struct CentredModel {
    lin: stewart::LinearModel,
    period: f64,
    gam: [DMatrix<f64>; 3],
    acl: DMatrix<f64>,
    /// Instant term of the base per unit base translation along x, y, z: (x-part, ξ-part).
    instant: [DVector<f64>; 3],
}

impl CentredModel {
    /// Builds the loop for the LADRC parameters `params` (with their centring).
    pub fn new(params: LadrcParams) -> Result<Self, String> {
        let p = Platform::Maglev.params();
        let lin = linearize(&p, &OperatingPoint::default()).map_err(|e| e.to_string())?;
        let t = params.sample_period;
        let (phi, gam) = linalg::polynomial_hold_discretisation(&lin.a, t);
        let k = identify(&p, params)?;
        let hp = stewart::nominal_h_p(&p).map_err(|e| e.to_string())?;
        let ht = DMatrix::from_fn(6, 6, |r, c| hp[(c, r)]); // H_pᵀ: δL = H_pᵀ (y − b)
        let bf = linalg::block(&lin.b, 0, input_index::LEG_FORCE, 12, 6);
        let g0bf = &gam[0] * &bf;
        let mut s = DMatrix::zeros(6, 12);
        for i in 0..6 {
            s[(i, i)] = 1.0;
        }
        let dy = linalg::block(&k.d, 0, 0, 6, 6);
        let dl = linalg::block(&k.d, 0, 6, 6, 6);
        let by = linalg::block(&k.b, 0, 0, NXI, 6);
        let bl = linalg::block(&k.b, 0, 6, NXI, 6);
        // F = C ξ + (D_y + D_L H_pᵀ) S x − D_L H_pᵀ b
        let dxs = (&dy + &dl * &ht) * &s;
        let bxs = (&by + &bl * &ht) * &s;
        let n = 12 + NXI;
        let mut m = DMatrix::zeros(n, n);
        linalg::set_block(&mut m, 0, 0, &(&phi + &g0bf * &dxs));
        linalg::set_block(&mut m, 0, 12, &(&g0bf * &k.c));
        linalg::set_block(&mut m, 12, 0, &bxs);
        linalg::set_block(&mut m, 12, 12, &k.a);
        let instant = std::array::from_fn(|dof| {
            let mut e = DVector::zeros(6);
            e[dof] = 1.0;
            let dlb = -(&ht * &e);
            let fx = &g0bf * (&dl * &dlb);
            let fxi = &bl * &dlb;
            DVector::from_fn(n, |r, _| if r < 12 { fx[r] } else { fxi[r - 12] })
        });
        Ok(Self {
            lin,
            period: t,
            gam,
            acl: m,
            instant,
        })
    }

    /// Spectral radius of the closed loop (free positions are held by the loop: all < 1).
    #[must_use]
    pub fn spectral_radius(&self) -> f64 {
        self.acl
            .clone()
            .complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max)
    }

    /// Payload pose at the sampling instants per unit base translation `e^{jωt}` along `dof`
    /// (0..3).
    #[must_use]
    pub fn response(&self, omega: f64, dof: usize, hold: BaseHold) -> Option<[C64; 6]> {
        let w = base_forcing(&self.lin, &self.gam, self.period, omega, dof, hold);
        let n = self.acl.nrows();
        let z = c(0.0, omega * self.period).exp();
        let m = DMatrix::from_fn(n, n, |r, k| {
            let d = if r == k { z } else { c(0.0, 0.0) };
            d - c(self.acl[(r, k)], 0.0)
        });
        let rhs = DVector::from_fn(n, |r, _| {
            let inst = c(self.instant[dof][r], 0.0);
            if r < 12 {
                w[r] + inst
            } else {
                inst
            }
        });
        let sol = m.lu().solve(&rhs)?;
        Some(std::array::from_fn(|i| sol[i]))
    }

    /// |x → x| transmissibility at `f` Hz (second-order hold, as the FMUs run).
    #[must_use]
    pub fn transmissibility(&self, f: f64) -> f64 {
        self.response(2.0 * std::f64::consts::PI * f, 0, BaseHold::SecondOrder)
            .map_or(f64::NAN, |r| r[0].norm())
    }
}
