//! The per-thread scratch of a robot's algorithms: [`Workspace`], sized by [`Robot::workspace`].

use super::robot::Robot;
use crate::rigid::{Se3, Twist};
use nalgebra::{Matrix6, Matrix6xX};

/// # Scratch
impl Robot {
    /// A fresh workspace sized for this robot.
    #[must_use]
    pub fn workspace(&self) -> Workspace {
        let n = self.dof();
        Workspace {
            jacobian: Matrix6xX::zeros(n),
            t: vec![Se3::identity(); n],
            v: vec![Twist::default(); n],
            vdot: vec![Twist::default(); n],
            motions: vec![[0.0; 3]; n],
            rnea: vec![[0.0; 6]; n],
            crba: vec![[0.0; crate::kernels::dynamics::CRBA_SCRATCH]; n],
            crba_vector: vec![0.0; crate::kernels::simd::crba_vector_len(n)],
            aba: vec![crate::kernels::dynamics::AbaJoint::zero(); n],
            compiled: vec![0.0; crate::kernels::compiled::aba_outputs(n)],
            zeros: vec![0.0; n],
            joint_vector: vec![0.0; n],
            coriolis: vec![CoriolisLink::default(); n],
            coriolis_kernel: vec![[0.0; crate::kernels::dynamics::CORIOLIS_SCRATCH]; n],
            derivatives: vec![DerivativeLink::default(); n],
            derivatives_kernel: vec![[0.0; crate::kernels::dynamics::DERIVATIVES_SCRATCH]; n],
            derivatives_columns: vec![0.0; crate::kernels::dynamics::DERIVATIVES_COLUMNS * n],
            dense: vec![0.0; 2 * n * n],
            articulated: vec![0.0; 43 * n],
        }
    }
}

/// Per-thread scratch space for a robot's algorithms, built by [`Robot::workspace`].
#[derive(Debug, Clone, PartialEq)]
pub struct Workspace {
    pub(crate) jacobian: Matrix6xX<f64>,
    /// T_{i,i−1}(θ) of the Newton-Euler forward pass.
    pub(crate) t: Vec<Se3>,
    /// Link twists V_i.
    pub(crate) v: Vec<Twist>,
    /// Link accelerations V̇_i.
    pub(crate) vdot: Vec<Twist>,
    /// Scratch of the compiled kernels (`crate::kernels::dynamics`).
    pub(crate) motions: Vec<[f64; 3]>,
    pub(crate) rnea: Vec<[f64; 6]>,
    pub(crate) crba: Vec<crate::kernels::dynamics::CrbaScratch<f64>>,
    /// The vector mass matrix's poses and axes (see `crate::kernels::simd`).
    pub(crate) crba_vector: Vec<f64>,
    pub(crate) aba: Vec<crate::kernels::dynamics::AbaJoint<f64>>,
    /// The compiled ABA's outputs (`crate::kernels::compiled`).
    pub(crate) compiled: Vec<f64>,
    /// n zeros (θ̇ = 0 or θ̈ = 0 for the parts of the inverse dynamics); always zero between calls.
    pub(crate) zeros: Vec<f64>,
    /// A joint vector of scratch (M θ̇ for the kinetic energy).
    pub(crate) joint_vector: Vec<f64>,
    /// The Coriolis matrix's per-link quantities (`crate::dynamics`, book form).
    pub(crate) coriolis: Vec<CoriolisLink>,
    /// The same for the Coriolis kernel.
    pub(crate) coriolis_kernel: Vec<crate::kernels::dynamics::CoriolisScratch>,
    /// The derivatives' per-link quantities (`crate::dynamics`).
    pub(crate) derivatives: Vec<DerivativeLink>,
    /// The same for the derivatives' kernel.
    pub(crate) derivatives_kernel: Vec<crate::kernels::dynamics::DerivativesScratch>,
    /// The kernel's per-joint vectors again, one row of n per component, for the output's rows.
    pub(crate) derivatives_columns: Vec<f64>,
    /// Two n × n matrices of scratch (a Cholesky factor and a copy) for the dense linear algebra.
    pub(crate) dense: Vec<f64>,
    /// The articulated-body solve's bias forces and accelerations for 3n columns, U_i and D_i (43n).
    pub(crate) articulated: Vec<f64>,
}

/// One link's quantities in {s} for the Coriolis matrix (`crate::dynamics`'s O(n²) form).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct CoriolisLink {
    /// S_i, joint i's screw axis in {s}.
    pub(crate) s: nalgebra::Vector6<f64>,
    /// Ṡ_i = [ad_{V_i}] S_i.
    pub(crate) s_dot: nalgebra::Vector6<f64>,
    /// G_i in {s}.
    pub(crate) g: Matrix6<f64>,
    /// B_i.
    pub(crate) b: Matrix6<f64>,
}

/// One link's quantities in {s} for the derivatives of the dynamics (`crate::dynamics`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct DerivativeLink {
    /// S_i.
    pub(crate) s: nalgebra::Vector6<f64>,
    /// ΔV_i = [ad_{V_{i−1}}] S_i.
    pub(crate) dv: nalgebra::Vector6<f64>,
    /// a_i = [ad_{A_{i−1}}] S_i + [ad_{V_{i−1}}] ΔV_i.
    pub(crate) a: nalgebra::Vector6<f64>,
    /// Ĝ_i S_i (then, from the backward pass on).
    pub(crate) p: nalgebra::Vector6<f64>,
    /// B̂_iᵀ S_i.
    pub(crate) r: nalgebra::Vector6<f64>,
    /// G_i, B_i and F_i of the forward pass.
    pub(crate) g: Matrix6<f64>,
    pub(crate) b: Matrix6<f64>,
    pub(crate) f: nalgebra::Vector6<f64>,
}
