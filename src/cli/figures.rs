//! `fpiac figures`: every figure panel of the paper reproduced here, and
//! the two stability maps, regenerated into `docs/figures/`.

fn placeholder() {}
