//! Sizes fixed at compile time or at run time: the blocks and kernels that
//! are generic over nalgebra's [`Dim`] read their sizes through [`size`],
//! which is a constant for [`Const`](nalgebra::Const) (so loops have a
//! known length and unroll) and the run-time value for [`Dyn`](nalgebra::Dyn).
//! The engine holds such blocks with `Dyn` sizes; a compiled graph with the
//! sizes of its ports ([`Block::type_args`](crate::engine::Block::type_args)).

pub use nalgebra::{Const, Dim, Dyn};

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
    format!("fpiac::dims::Const<{n}>")
}

/// `by_size!(n, |N| expr)`: `expr` with the type `N` standing for
/// `Const<n>` when `n` is 1 to 4, for `Dyn` otherwise. The one place where a
/// run-time size picks compiled code: a block or solver calls it once, when
/// it is prepared, to choose the kernel (a function pointer) its cycle then
/// calls; `expr` must have the same type in every case (cast to the
/// function pointer type).
#[macro_export]
macro_rules! by_size {
    ($n:expr, |$d:ident| $e:expr) => {
        match $n {
            1 => {
                type $d = $crate::dims::Const<1>;
                $e
            }
            2 => {
                type $d = $crate::dims::Const<2>;
                $e
            }
            3 => {
                type $d = $crate::dims::Const<3>;
                $e
            }
            4 => {
                type $d = $crate::dims::Const<4>;
                $e
            }
            _ => {
                type $d = $crate::dims::Dyn;
                $e
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fixed_size_is_its_constant_and_a_dynamic_one_the_run_time_value() {
        assert_eq!(size::<Const<3>>(7), 3);
        assert_eq!(size::<Dyn>(7), 7);
        assert!(check::<Const<3>>("the dimension", 3).is_ok());
        assert!(check::<Dyn>("the dimension", 5).is_ok());
        let e = check::<Const<3>>("the dimension", 2).unwrap_err();
        assert!(
            e.contains("the dimension is 2 but the compiled form has 3"),
            "{e}"
        );
    }

    #[test]
    fn by_size_picks_the_constant_up_to_4_and_dyn_beyond() {
        fn value<D: Dim>() -> Option<usize> {
            D::try_to_usize()
        }
        for n in 0..8 {
            let got = crate::by_size!(n, |N| value::<N>());
            assert_eq!(got, (1..=4).contains(&n).then_some(n), "n = {n}");
        }
    }
}
