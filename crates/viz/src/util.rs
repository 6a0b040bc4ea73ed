//! Small helpers shared by the modules: PNG encoding, axis-range sanitising,
//! tick formatting, XML/HTML escaping.

use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};

use crate::VizError;

/// Largest magnitude an axis end may have; keeps plotters' arithmetic finite.
pub(crate) const MAX_ABS: f64 = 1e300;
/// Smallest axis span; keeps plotters' tick computation away from underflow.
pub(crate) const MIN_SPAN: f64 = 1e-100;

pub(crate) fn draw_err<E: std::fmt::Debug>(e: E) -> VizError {
    VizError::Draw(format!("{e:?}"))
}

/// Encodes a tightly packed 8-bit RGB buffer as PNG.
pub(crate) fn encode_png(buf: Vec<u8>, w: u32, h: u32) -> Result<Vec<u8>, VizError> {
    let mut out = Vec::new();
    PngEncoder::new_with_quality(&mut out, CompressionType::Fast, FilterType::Adaptive)
        .write_image(&buf, w, h, ExtendedColorType::Rgb8)
        .map_err(|e| VizError::Encode(e.to_string()))?;
    Ok(out)
}

/// Makes `(lo, hi)` (finite, lo ≤ hi) safe to plot: clamps the ends to
/// ±[`MAX_ABS`] and pads a (nearly) zero-width range symmetrically.
pub(crate) fn sanitise_range(lo: f64, hi: f64) -> (f64, f64) {
    let lo = lo.clamp(-MAX_ABS, MAX_ABS);
    let hi = hi.clamp(-MAX_ABS, MAX_ABS);
    let mag = lo.abs().max(hi.abs());
    if hi - lo >= (mag * 1e-9).max(MIN_SPAN) {
        return (lo, hi);
    }
    let mid = 0.5 * (lo + hi);
    let half = if mag == 0.0 {
        1.0
    } else {
        (mag * 0.05).max(MIN_SPAN)
    };
    (mid - half, mid + half)
}

/// Formats an axis tick value `v` for an axis spanning `span` units.
pub(crate) fn fmt_tick(v: f64, span: f64) -> String {
    if !v.is_finite() {
        return String::new();
    }
    let step = (span / 10.0).abs();
    let a = v.abs();
    if a <= step * 1e-6 || a == 0.0 {
        return "0".to_string();
    }
    if !(1e-4..1e6).contains(&a) {
        let s = format!("{v:.2e}");
        return match s.split_once('e') {
            Some((m, e)) => format!("{}e{e}", trim_zeros(m)),
            None => s,
        };
    }
    let d = if step > 0.0 && step.is_finite() {
        ((-step.log10()).ceil() + 1.0).clamp(0.0, 10.0) as usize
    } else {
        3
    };
    trim_zeros(&format!("{v:.d$}")).to_string()
}

fn trim_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

/// Escapes `& < > " '` for use in XML/HTML text and attribute values.
pub(crate) fn escape_xml(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_format_compactly() {
        assert_eq!(fmt_tick(0.5, 1.0), "0.5");
        assert_eq!(fmt_tick(2000.0, 4000.0), "2000");
        assert_eq!(fmt_tick(1e-17, 1.0), "0");
        assert_eq!(fmt_tick(1.5e7, 1e8), "1.5e7");
        assert_eq!(fmt_tick(0.05, 0.6), "0.05");
        assert_eq!(fmt_tick(f64::NAN, 1.0), "");
    }

    #[test]
    fn ranges_sanitised() {
        assert_eq!(sanitise_range(0.0, 0.0), (-1.0, 1.0));
        assert_eq!(sanitise_range(10.0, 10.0), (9.5, 10.5));
        assert_eq!(sanitise_range(-1e308, 1e308), (-MAX_ABS, MAX_ABS));
        let (a, b) = sanitise_range(1e-250, 1e-250);
        assert!(b - a >= MIN_SPAN);
    }

    #[test]
    fn escaping() {
        assert_eq!(
            escape_xml(r#"<a href="x">&'"#),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;"
        );
    }
}
