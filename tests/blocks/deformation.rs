//! Tests of `src/blocks/deformation`.
