//! Mechanical models (SPEC §4.4).
