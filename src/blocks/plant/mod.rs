//! The plant (SPEC §4.5).
