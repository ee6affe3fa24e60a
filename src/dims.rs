//! Sizes fixed at compile time or at run time: the blocks and kernels that
//! are generic over nalgebra's [`Dim`] read their sizes through [`size`],
//! which is a constant for [`Const`](nalgebra::Const) (so loops have a
//! known length and unroll) and the run-time value for [`Dyn`](nalgebra::Dyn).
//! The engine holds such blocks with `Dyn` sizes; a compiled graph with the
//! sizes of its ports ([`Block::type_args`](crate::engine::Block::type_args)).

use nalgebra::Dim;

/// The size of dimension `D`: its constant for a fixed `D`, else `runtime`.
#[inline(always)]
pub fn size<D: Dim>(runtime: usize) -> usize {
    D::try_to_usize().unwrap_or(runtime)
}

/// Checks that a prepared block's run-time size `runtime` of `what` fits
/// dimension `D` (always for `Dyn`), for
/// [`FromPrepared`](crate::engine::FromPrepared).
pub fn check<D: Dim>(what: &str, runtime: usize) -> Result<(), String> {
    match D::try_to_usize() {
        Some(n) if n != runtime => Err(format!(
            "{what} is {runtime} but the compiled form has {n}: regenerate with `fpiac compile`"
        )),
        _ => Ok(()),
    }
}

/// The Rust type of a fixed dimension `n`, for
/// [`Block::type_args`](crate::engine::Block::type_args).
pub fn fixed(n: usize) -> String {
    format!("nalgebra::Const<{n}>")
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Const, Dyn};

    #[test]
    fn a_fixed_size_is_its_constant_and_a_dynamic_one_the_run_time_value() {
        assert_eq!(size::<Const<3>>(7), 3);
        assert_eq!(size::<Dyn>(7), 7);
        assert!(check::<Const<3>>("the dimension", 3).is_ok());
        assert!(check::<Dyn>("the dimension", 5).is_ok());
        let e = check::<Const<3>>("the dimension", 2).unwrap_err();
        assert!(e.contains("the dimension is 2 but the compiled form has 3"), "{e}");
    }
}
