//! The embedded font: DejaVu Sans (from the `dejavu` crate), registered with plotters'
//! `ab_glyph` text renderer under the family name `sans-serif`, so that text renders the same
//! on a machine without any system fonts.

use std::sync::OnceLock;

use plotters::style::{register_font, FontStyle};

use crate::PlotError;

/// The font family every figure uses. In SVG output it is written as the CSS generic
/// `font-family="sans-serif"`, which every viewer resolves.
pub(crate) const FAMILY: &str = "sans-serif";

/// Registers DejaVu Sans (regular and bold) once per process.
pub(crate) fn ensure() -> Result<(), PlotError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        register_font(FAMILY, FontStyle::Normal, dejavu::sans::regular()).is_ok()
            && register_font(FAMILY, FontStyle::Bold, dejavu::sans::bold()).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(PlotError::Font)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::style::{FontDesc, FontFamily};

    #[test]
    fn embedded_font_measures_text() {
        ensure().unwrap();
        let (w, h) = FontDesc::new(FontFamily::Name(FAMILY), 20.0, FontStyle::Normal)
            .box_size("Depth z (m)")
            .unwrap();
        assert!(w > 50 && h > 5, "{w}×{h}");
    }

    #[test]
    fn no_system_font_fallback() {
        // Only registered families exist: the renderer never looks for system fonts.
        ensure().unwrap();
        let desc = FontDesc::new(FontFamily::Name("DejaVu Serif"), 20.0, FontStyle::Normal);
        assert!(desc.box_size("x").is_err());
    }
}
