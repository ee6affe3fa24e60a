//! Adaptive deformation laws (SPEC §4.7).
