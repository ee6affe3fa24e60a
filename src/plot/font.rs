//! The embedded font. plotters' `ab_glyph` text rendering has no font of its
//! own; DejaVu Sans is registered once under the family name [`FONT`].

use plotters::style::{FontStyle, register_font};
use std::sync::OnceLock;

/// The font family every panel uses.
pub const FONT: &str = "sans-serif";

/// Registers DejaVu Sans as [`FONT`] (once; later calls are free).
pub fn ensure_font() -> Result<(), String> {
    static DONE: OnceLock<Result<(), String>> = OnceLock::new();
    DONE.get_or_init(|| {
        register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
            .map_err(|_| "the embedded DejaVu Sans font could not be read".to_string())
    })
    .clone()
}
