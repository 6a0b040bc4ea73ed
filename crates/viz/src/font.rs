//! The embedded DejaVu Sans font, registered with plotters' `ab_glyph` text
//! backend so that text renders identically on any machine, with or without
//! system fonts. Licence: `assets/DejaVu-LICENSE.txt` (Bitstream Vera / public
//! domain changes), shipped next to the font.

use std::sync::OnceLock;

use ab_glyph::{point, Font, FontRef, PxScale, ScaleFont};
use plotters::style::FontStyle;

use crate::VizError;

/// The raw bytes of DejaVu Sans (TrueType), embedded at compile time.
pub static DEJAVU_SANS: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The font family name under which the embedded font is registered with
/// plotters. It is plotters' own default family name, so text that plotters
/// draws with its defaults also uses the embedded font.
pub const FONT_FAMILY: &str = "sans-serif";

static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
static FONT: OnceLock<Option<FontRef<'static>>> = OnceLock::new();

/// The parsed embedded font (None only if the embedded bytes were corrupt).
fn font() -> Option<&'static FontRef<'static>> {
    FONT.get_or_init(|| FontRef::try_from_slice(DEJAVU_SANS).ok())
        .as_ref()
}

/// Size of the layout box of one line of `text` at `size_px` (the font's
/// ascent-to-descent height in pixels, as plotters uses it): `(width,
/// height)` in pixels, where height is the ascent (descenders hang below, as
/// in plotters' own layout). Control characters are ignored.
pub fn text_size(text: &str, size_px: f64) -> (u32, u32) {
    let Some(font) = font() else {
        return (0, 0);
    };
    let size = sane_size(size_px);
    let scaled = font.as_scaled(PxScale::from(size));
    let mut caret = 0.0f32;
    let mut prev = None;
    for c in text.chars().filter(|c| !c.is_control()) {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            caret += scaled.kern(p, id);
        }
        caret += scaled.h_advance(id);
        prev = Some(id);
    }
    (
        caret.max(0.0).ceil() as u32,
        scaled.ascent().max(0.0).ceil() as u32,
    )
}

fn sane_size(size_px: f64) -> f32 {
    if size_px.is_finite() {
        size_px.clamp(1.0, 1000.0) as f32
    } else {
        12.0
    }
}

/// Rasterises one line of `text` at `size_px`, calling `put(x, y, coverage)`
/// for every touched pixel, with (0, 0) the top-left of the layout box of
/// [`text_size`] (baseline at y = ascent) and coverage in [0, 1]. Unlike
/// plotters' own ab_glyph renderer this honours each glyph's side bearings,
/// so combining marks (the macron of "p̄") sit over their base letter.
pub fn rasterise_text(text: &str, size_px: f64, mut put: impl FnMut(i32, i32, f32)) {
    let Some(font) = font() else {
        return;
    };
    let scale = PxScale::from(sane_size(size_px));
    let scaled = font.as_scaled(scale);
    let baseline = scaled.ascent();
    let mut caret = 0.0f32;
    let mut prev = None;
    for c in text.chars().filter(|c| !c.is_control()) {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            caret += scaled.kern(p, id);
        }
        let glyph = id.with_scale_and_position(scale, point(caret, baseline));
        if let Some(outline) = font.outline_glyph(glyph) {
            let b = outline.px_bounds();
            let (x0, y0) = (b.min.x as i32, b.min.y as i32);
            outline.draw(|x, y, cov| put(x0 + x as i32, y0 + y as i32, cov.clamp(0.0, 1.0)));
        }
        caret += scaled.h_advance(id);
        prev = Some(id);
    }
}

/// Registers the embedded font with plotters (once per process; later calls
/// are free). Every drawing function of this crate calls it first.
pub fn ensure_registered() -> Result<(), VizError> {
    REGISTERED
        .get_or_init(|| {
            for style in [FontStyle::Normal, FontStyle::Bold, FontStyle::Italic] {
                plotters::style::register_font(FONT_FAMILY, style, DEJAVU_SANS)
                    .map_err(|_| "embedded DejaVu Sans is not a valid font".to_string())?;
            }
            Ok(())
        })
        .clone()
        .map_err(VizError::Font)
}

/// Characters of `text` that the embedded font has no glyph for (they would
/// render as nothing or as a box). Whitespace and control characters are
/// ignored. Useful to check axis labels such as "p̄", "Ī_t", "⟨v₂⟩/v₀".
pub fn missing_glyphs(text: &str) -> Vec<char> {
    let Some(font) = font() else {
        return text.chars().filter(|c| !c.is_whitespace()).collect();
    };
    let mut out: Vec<char> = text
        .chars()
        .filter(|c| !c.is_whitespace() && !c.is_control())
        .filter(|&c| font.glyph_id(c).0 == 0)
        .collect();
    out.dedup();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn font_registers_and_is_idempotent() {
        ensure_registered().unwrap();
        ensure_registered().unwrap();
    }

    #[test]
    fn paper_notation_has_glyphs() {
        for label in [
            "p̄",
            "t̄",
            "t̂",
            "Ī_t",
            "Īₜ",
            "⟨v₂⟩/v₀",
            "|v₂|/v₀",
            "M̄",
            "ρ̄",
            "ε_D",
            "x₂/D",
            "→ ∞",
            "w/D",
            "Δt",
            "μ",
            "Ī_R^ss",
        ] {
            assert!(
                missing_glyphs(label).is_empty(),
                "{label}: {:?}",
                missing_glyphs(label)
            );
        }
        assert_eq!(missing_glyphs("a\u{10FFFD}b"), vec!['\u{10FFFD}']);
    }

    /// Bounding box of the pixels `rasterise_text` touches.
    fn ink(text: &str, size: f64) -> (i32, i32, i32, i32) {
        let mut b = (i32::MAX, i32::MAX, i32::MIN, i32::MIN);
        rasterise_text(text, size, |x, y, c| {
            if c > 0.3 {
                b = (b.0.min(x), b.1.min(y), b.2.max(x), b.3.max(y));
            }
        });
        b
    }

    #[test]
    fn combining_macron_sits_over_its_letter() {
        let p = ink("p", 40.0);
        let pbar = ink("p\u{304}", 40.0);
        // same horizontal extent (within a pixel or two), taller upwards
        assert!(
            (pbar.0 - p.0).abs() <= 2 && (pbar.2 - p.2).abs() <= 3,
            "{p:?} vs {pbar:?}"
        );
        assert!(pbar.1 < p.1 - 3);
        assert_eq!(text_size("p\u{304}", 40.0).0, text_size("p", 40.0).0);
    }

    #[test]
    fn text_size_is_sane() {
        assert_eq!(text_size("", 20.0).0, 0);
        let (w, h) = text_size("1000", 20.0);
        assert!(w > 30 && w < 60 && h > 10 && h <= 20, "{w}×{h}");
        // digits are tabular and sit inside the advance box
        let b = ink("1000", 20.0);
        assert!(b.0 >= 0 && b.2 < w as i32);
        let _ = text_size("x", f64::NAN);
        rasterise_text("\n\t", 1e9, |_, _, _| {});
    }
}
