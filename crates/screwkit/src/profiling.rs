//! Instruments for the native benchmark (`benches/native/`), not part of the library's API:
//! operation counts of the compiled kernels.

use crate::model::Robot;

pub use crate::kernels::count::OperationCount;

/// The operations each kernel does for one call on `robot`, by name (`fk`, `jacobian`, `rnea`,
/// `crba`, `aba`), counted by running it on counting numbers; the kernels' control flow does
/// not depend on the values, so the counts hold for every state. `None` for a robot the kernels
/// do not cover.
///
/// # Example
/// ```
/// let r = screwkit::model::load("ur5").unwrap();
/// let counts = screwkit::profiling::operation_counts(&r).unwrap();
/// let rnea = counts.iter().find(|(name, _)| *name == "rnea").unwrap().1;
/// // Sines and cosines go in chunks of 8 joints (one vectorised pass): 8 for 6 joints.
/// assert_eq!(rnea.sin_cos, 8);
/// assert!(rnea.flops() > 6 * 100);
/// ```
#[must_use]
pub fn operation_counts(robot: &Robot) -> Option<Vec<(&'static str, OperationCount)>> {
    let chain = robot.kinematic_chain.as_ref()?;
    let kernel = robot.dynamics.as_ref()?.kernel.as_ref()?;
    Some(crate::kernels::count::operation_counts(chain, kernel))
}

/// The arithmetic operations of `robot`'s compiled RNEA (the single call's, without a tip wrench
/// and with one; a fused multiply-add is one operation), compiling it if it was not yet; `None`
/// where it is not compiled (no kernel, `SCREWKIT_NO_JIT` set, a CPU without AVX or another than
/// x86-64, or a chain that folds too little or runs too long to pay).
///
/// # Example
/// ```
/// let r = screwkit::model::load("ur5").unwrap();
/// if let Some((without_tip, with_tip)) = screwkit::profiling::compiled_rnea_operations(&r) {
///     assert!(without_tip < with_tip);
/// }
/// ```
#[must_use]
pub fn compiled_rnea_operations(robot: &Robot) -> Option<(usize, usize)> {
    compiled_operations(robot, crate::kernels::compiled::Kernel::Rnea)
}

/// [`compiled_rnea_operations`] for the forward dynamics' articulated-body algorithm.
///
/// # Example
/// ```
/// let r = screwkit::model::load("ur5").unwrap();
/// if let Some((without_tip, with_tip)) = screwkit::profiling::compiled_aba_operations(&r) {
///     assert!(without_tip < with_tip);
/// }
/// ```
#[must_use]
pub fn compiled_aba_operations(robot: &Robot) -> Option<(usize, usize)> {
    compiled_operations(robot, crate::kernels::compiled::Kernel::Aba)
}

fn compiled_operations(robot: &Robot, which: crate::kernels::compiled::Kernel) -> Option<(usize, usize)> {
    let kernel = robot.dynamics.as_ref()?.kernel.as_ref()?;
    Some((
        kernel.compiled.get(kernel, which, false)?.arithmetic,
        kernel.compiled.get(kernel, which, true)?.arithmetic,
    ))
}
