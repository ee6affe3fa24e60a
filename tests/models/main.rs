//! Tests of the mechanical models, mirroring `src/models`.
