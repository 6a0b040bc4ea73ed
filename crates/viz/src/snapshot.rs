//! Particle snapshots (the paper's Figs. 6, 12, 18): every disc drawn to scale
//! as a filled circle coloured by a per-disc value (e.g. |v₂|/v₀), the target
//! as a dark band, a title and a colour bar, encoded as PNG.
//!
//! Discs are rasterised directly into the RGB buffer (a pixel is filled when
//! its centre lies inside the disc; a disc covering no pixel centre still
//! fills the pixel containing its centre), so 500 000 discs take well under a
//! second. Text is drawn with plotters and the embedded font.

use plotters::backend::RGBPixel;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::colormap::{normalise, Colormap, Rgb};
use crate::font::{ensure_registered, text_size, FONT_FAMILY};
use crate::text::TextBackend;
use crate::util::{draw_err, encode_png, fmt_tick, sanitise_range};
use crate::VizError;

/// Largest side of the particle panel, pixels; larger requests are scaled
/// down uniformly (aspect ratio kept).
pub const MAX_PANEL_PX: u32 = 4096;

/// Colour of the target band.
pub const TARGET_COLOUR: Rgb = [55, 55, 60];

/// Background colour of the image.
pub const BACKGROUND: Rgb = [255, 255, 255];
const MARGIN: u32 = 14;
const TITLE_H: u32 = 40;
const TITLE_PX: u32 = 20;
const BAR_GAP: u32 = 18;
const BAR_W: u32 = 22;
const BAR_MIN_H: u32 = 160;
const BAR_MAX_H: u32 = 420;
const LABEL_H: u32 = 30;
const TICK_LABEL_W: u32 = 80;

/// A particle snapshot to draw. Lengths are in metres, in the simulation's
/// frame (x₂ up; the picture shows x₂ increasing upwards).
#[derive(Debug, Clone, Copy)]
pub struct Snapshot<'a> {
    /// Disc centres, x₁ (m).
    pub x: &'a [f64],
    /// Disc centres, x₂ (m); same length as `x`.
    pub y: &'a [f64],
    /// Disc diameter D (m); 0 draws one pixel per disc.
    pub diameter: f64,
    /// Colour value per disc (e.g. |v₂|/v₀, dimensionless); same length as
    /// `x`. NaN values are drawn in [`crate::colormap::NAN_COLOUR`].
    pub values: &'a [f64],
    /// Values mapped to the ends of the colour map. A non-finite range is
    /// replaced by the extent of the finite values; a zero-width one is padded.
    pub value_range: (f64, f64),
    /// Colour map.
    pub colormap: Colormap,
    /// Visible region `(xmin, xmax, ymin, ymax)` (m). Reversed ends are
    /// swapped, zero-width extents padded by one diameter.
    pub view: (f64, f64, f64, f64),
    /// Target surface x₂ = x_t (m): everything below it is drawn as a dark band.
    pub target_y: Option<f64>,
    /// Width of the particle panel (pixels, ≥ 1); the image adds margins, the
    /// title and the colour bar. The panel height follows from the view's
    /// aspect ratio; if either side would exceed [`MAX_PANEL_PX`], both are
    /// scaled down.
    pub width_px: u32,
    /// Title above the panel (may be empty).
    pub title: &'a str,
    /// Label above the colour bar, e.g. "|v₂|/v₀".
    pub colorbar_label: &'a str,
}

/// Where things ended up in a rendered snapshot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SnapshotLayout {
    /// Image size `(width, height)`, pixels.
    pub image_px: (u32, u32),
    /// Particle panel `(x0, y0, width, height)` in image pixels.
    pub panel_px: (u32, u32, u32, u32),
    /// Pixels per metre.
    pub scale: f64,
    /// The view actually used `(xmin, xmax, ymin, ymax)`, metres.
    pub view: (f64, f64, f64, f64),
    /// The colour range actually used.
    pub value_range: (f64, f64),
    /// Colour bar `(x0, y0, width, height)` in image pixels (top = high end).
    pub colorbar_px: (u32, u32, u32, u32),
}

impl SnapshotLayout {
    /// Image position (fractional pixels, column and row) of the point `(x, y)` (m).
    pub fn to_pixel(&self, x: f64, y: f64) -> (f64, f64) {
        let (x0, y0, _, _) = self.panel_px;
        (
            x0 as f64 + (x - self.view.0) * self.scale,
            y0 as f64 + (self.view.3 - y) * self.scale,
        )
    }
}

/// A rendered snapshot: PNG bytes and its layout.
#[derive(Debug, Clone)]
pub struct RenderedSnapshot {
    /// The PNG file image.
    pub png: Vec<u8>,
    /// Geometry of the picture.
    pub layout: SnapshotLayout,
}

/// Renders the snapshot and returns the PNG file bytes.
pub fn snapshot_png(s: &Snapshot) -> Result<Vec<u8>, VizError> {
    render_snapshot(s).map(|r| r.png)
}

/// Renders the snapshot and returns the PNG bytes with the layout used.
pub fn render_snapshot(s: &Snapshot) -> Result<RenderedSnapshot, VizError> {
    let (buf, layout) = rasterise(s)?;
    let (w, h) = layout.image_px;
    let png = encode_png(buf, w, h)?;
    Ok(RenderedSnapshot { png, layout })
}

fn check_inputs(s: &Snapshot) -> Result<(), VizError> {
    for (what, len) in [("y", s.y.len()), ("values", s.values.len())] {
        if len != s.x.len() {
            return Err(VizError::LengthMismatch {
                what,
                expected: s.x.len(),
                got: len,
            });
        }
    }
    if !(s.diameter.is_finite() && s.diameter >= 0.0) {
        return Err(VizError::InvalidValue {
            what: "diameter",
            value: s.diameter,
        });
    }
    let (a, b, c, d) = s.view;
    for (what, v) in [
        ("view.xmin", a),
        ("view.xmax", b),
        ("view.ymin", c),
        ("view.ymax", d),
    ] {
        if !v.is_finite() {
            return Err(VizError::InvalidValue { what, value: v });
        }
    }
    if s.width_px == 0 {
        return Err(VizError::InvalidSize {
            width: 0,
            height: 0,
            max: MAX_PANEL_PX,
        });
    }
    Ok(())
}

/// Sorted view with zero-width extents padded by a diameter (or 1 m).
fn resolve_view(s: &Snapshot) -> (f64, f64, f64, f64) {
    let pad = if s.diameter > 0.0 { s.diameter } else { 1.0 };
    let fix = |a: f64, b: f64| {
        let (lo, hi) = (a.min(b), a.max(b));
        if hi - lo > 0.0 && (hi - lo).is_finite() {
            (lo, hi)
        } else {
            let (l, h) = sanitise_range(lo - 0.5 * pad, hi + 0.5 * pad);
            if h - l > 0.0 {
                (l, h)
            } else {
                sanitise_range(lo, hi)
            }
        }
    };
    let (x0, x1) = fix(s.view.0, s.view.1);
    let (y0, y1) = fix(s.view.2, s.view.3);
    (x0, x1, y0, y1)
}

fn resolve_value_range(s: &Snapshot) -> (f64, f64) {
    let (a, b) = s.value_range;
    let (lo, hi) = if a.is_finite() && b.is_finite() {
        (a.min(b), a.max(b))
    } else {
        let finite = s.values.iter().copied().filter(|v| v.is_finite());
        let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(v), h.max(v))
        });
        if lo > hi {
            (0.0, 1.0)
        } else {
            (lo, hi)
        }
    };
    let (lo, hi) = sanitise_range(lo, hi);
    if a.is_finite() && b.is_finite() && a > b {
        (hi, lo)
    } else {
        (lo, hi)
    }
}

/// Draws everything into an RGB buffer; returns it with the layout.
fn rasterise(s: &Snapshot) -> Result<(Vec<u8>, SnapshotLayout), VizError> {
    ensure_registered()?;
    check_inputs(s)?;
    let view = resolve_view(s);
    let value_range = resolve_value_range(s);
    let (vw, vh) = (view.1 - view.0, view.3 - view.2);

    // Panel size: width as requested, height from the aspect ratio, both
    // scaled down together if either exceeds the cap.
    let max = MAX_PANEL_PX as f64;
    let mut scale = s.width_px.min(MAX_PANEL_PX) as f64 / vw;
    if vh * scale > max {
        scale = max / vh;
    }
    if !(scale.is_finite() && scale > 0.0) {
        return Err(VizError::InvalidValue {
            what: "view (pixels per metre)",
            value: scale,
        });
    }
    let pw = ((vw * scale).round() as u32).clamp(1, MAX_PANEL_PX);
    let ph = ((vh * scale).round() as u32).clamp(1, MAX_PANEL_PX);

    // Layout: title strip, panel at left, colour bar strip at right.
    let top = if s.title.is_empty() { MARGIN } else { TITLE_H };
    let label_w = text_width(s.colorbar_label, 17);
    let strip_w = BAR_GAP + (BAR_W + TICK_LABEL_W).max(label_w + 4) + MARGIN;
    let bar_h = ph.clamp(BAR_MIN_H, BAR_MAX_H);
    let body_h = ph.max(bar_h + LABEL_H);
    let title_w = text_width(s.title, TITLE_PX) + 2 * MARGIN;
    let (w, h) = ((MARGIN + pw + strip_w).max(title_w), top + body_h + MARGIN);
    let (ox, oy) = (MARGIN, top);
    let bar = (ox + pw + BAR_GAP, oy + LABEL_H, BAR_W, bar_h);

    let mut buf = BACKGROUND.repeat(w as usize * h as usize);
    let mut img = Canvas { buf: &mut buf, w };
    let panel = (ox, oy, pw, ph);

    // Frame just outside the panel.
    img.rect_outline(ox - 1, oy - 1, pw + 2, ph + 2, [150, 150, 150]);

    // Target band: every panel row whose centre lies below x₂ = x_t.
    if let Some(t) = s.target_y.filter(|t| t.is_finite()) {
        let row = oy as f64 + (view.3 - t) * scale; // image row of the surface
        let first = row.round().clamp(oy as f64, (oy + ph) as f64) as u32;
        img.fill_rect(ox, first, pw, oy + ph - first, TARGET_COLOUR);
    }

    // Discs.
    let r = 0.5 * s.diameter * scale;
    for i in 0..s.x.len() {
        let (x, y) = (s.x[i], s.y[i]);
        if !(x.is_finite() && y.is_finite()) {
            continue;
        }
        let cx = ox as f64 + (x - view.0) * scale;
        let cy = oy as f64 + (view.3 - y) * scale;
        let colour = s.colormap.rgb(normalise(s.values[i], value_range));
        img.disc(cx, cy, r, panel, colour);
    }

    // Colour bar gradient (top = high end) with a thin frame.
    let (bx, by, bw, bh) = bar;
    for j in 0..bh {
        let t = 1.0 - (j as f64 + 0.5) / bh as f64;
        img.fill_rect(bx, by + j, bw, 1, s.colormap.rgb(t));
    }
    img.rect_outline(bx - 1, by - 1, bw + 2, bh + 2, [0, 0, 0]);

    let layout = SnapshotLayout {
        image_px: (w, h),
        panel_px: panel,
        scale,
        view,
        value_range,
        colorbar_px: bar,
    };
    draw_text(&mut buf, s, &layout)?;
    Ok((buf, layout))
}

/// Width in pixels of `text` at `size` px with the embedded font.
fn text_width(text: &str, size: u32) -> u32 {
    text_size(text, size as f64).0
}

fn draw_text(buf: &mut [u8], s: &Snapshot, l: &SnapshotLayout) -> Result<(), VizError> {
    let (w, h) = l.image_px;
    let bitmap =
        BitMapBackend::<RGBPixel>::with_buffer_and_format(buf, (w, h)).map_err(draw_err)?;
    let root = TextBackend::new(bitmap).into_drawing_area();
    let (ox, oy, pw, _) = l.panel_px;
    let (bx, by, bw, bh) = l.colorbar_px;
    let style = |size: u32, h: HPos, v: VPos| {
        TextStyle::from((FONT_FAMILY, size).into_font())
            .color(&BLACK)
            .pos(Pos::new(h, v))
    };
    if !s.title.is_empty() {
        // centred over the panel unless that would push it off the image
        let half = text_width(s.title, TITLE_PX) / 2;
        let centre = (ox + pw / 2).clamp(
            half + MARGIN,
            (w - half).saturating_sub(MARGIN).max(half + MARGIN),
        ) as i32;
        let title_style = style(TITLE_PX, HPos::Center, VPos::Center);
        root.draw(&Text::new(s.title, (centre, (oy / 2) as i32), title_style))
            .map_err(draw_err)?;
    }
    if !s.colorbar_label.is_empty() {
        let label_style = style(17, HPos::Left, VPos::Center);
        root.draw(&Text::new(
            s.colorbar_label,
            (bx as i32, (by - LABEL_H / 2) as i32),
            label_style,
        ))
        .map_err(draw_err)?;
    }
    let (lo, hi) = l.value_range;
    let tick_style = style(14, HPos::Left, VPos::Center);
    for k in 0..=4 {
        let f = k as f64 / 4.0;
        let v = lo + f * (hi - lo);
        let yy = by as f64 + (1.0 - f) * (bh as f64 - 1.0);
        let yy = yy.round() as i32;
        let x0 = (bx + bw) as i32;
        root.draw(&PathElement::new(vec![(x0, yy), (x0 + 5, yy)], BLACK))
            .map_err(draw_err)?;
        root.draw(&Text::new(
            fmt_tick(v, hi - lo),
            (x0 + 8, yy),
            tick_style.clone(),
        ))
        .map_err(draw_err)?;
    }
    root.present().map_err(draw_err)?;
    Ok(())
}

/// A tightly packed RGB buffer of width `w` with clipped primitives.
struct Canvas<'a> {
    buf: &'a mut [u8],
    w: u32,
}

impl Canvas<'_> {
    fn height(&self) -> u32 {
        (self.buf.len() / (3 * self.w as usize)) as u32
    }

    fn fill_span(&mut self, row: u32, c0: u32, c1: u32, c: Rgb) {
        // columns c0..c1 (exclusive), already clipped
        let start = (row as usize * self.w as usize + c0 as usize) * 3;
        let end = (row as usize * self.w as usize + c1 as usize) * 3;
        for px in self.buf[start..end].chunks_exact_mut(3) {
            px.copy_from_slice(&c);
        }
    }

    fn fill_rect(&mut self, x: u32, y: u32, w: u32, h: u32, c: Rgb) {
        let (iw, ih) = (self.w, self.height());
        let (x1, y1) = (x.saturating_add(w).min(iw), y.saturating_add(h).min(ih));
        for row in y.min(ih)..y1 {
            if x < x1 {
                self.fill_span(row, x, x1, c);
            }
        }
    }

    fn rect_outline(&mut self, x: u32, y: u32, w: u32, h: u32, c: Rgb) {
        if w == 0 || h == 0 {
            return;
        }
        self.fill_rect(x, y, w, 1, c);
        self.fill_rect(x, y + h - 1, w, 1, c);
        self.fill_rect(x, y, 1, h, c);
        self.fill_rect(x + w - 1, y, 1, h, c);
    }

    /// Fills the disc of centre (cx, cy) and radius r (pixels), clipped to
    /// `clip = (x0, y0, w, h)`: pixels whose centres are inside, plus the
    /// pixel containing the centre.
    fn disc(&mut self, cx: f64, cy: f64, r: f64, clip: (u32, u32, u32, u32), c: Rgb) {
        let (x0, y0, w, h) = clip;
        let (xmin, ymin) = (x0 as f64, y0 as f64);
        let (xmax, ymax) = ((x0 + w) as f64, (y0 + h) as f64);
        // (the centre lies inside the bounding box, so this also covers it)
        if cx + r < xmin || cx - r >= xmax || cy + r < ymin || cy - r >= ymax {
            return;
        }
        let r2 = r * r;
        let row0 = (cy - r - 0.5).ceil().clamp(ymin, ymax);
        let row1 = (cy + r - 0.5).floor().clamp(ymin - 1.0, ymax - 1.0);
        let mut row = row0;
        while row <= row1 {
            let dy = row + 0.5 - cy;
            let rem = r2 - dy * dy;
            if rem >= 0.0 {
                let half = rem.sqrt();
                let c0 = (cx - half - 0.5).ceil().clamp(xmin, xmax);
                let c1 = ((cx + half - 0.5).floor() + 1.0).clamp(xmin, xmax);
                if c0 < c1 {
                    self.fill_span(row as u32, c0 as u32, c1 as u32, c);
                }
            }
            row += 1.0;
        }
        if cx >= xmin && cx < xmax && cy >= ymin && cy < ymax {
            let (col, row) = (cx.floor() as u32, cy.floor() as u32);
            self.fill_span(row, col, col + 1, c);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base<'a>(x: &'a [f64], y: &'a [f64], v: &'a [f64]) -> Snapshot<'a> {
        Snapshot {
            x,
            y,
            diameter: 1.0,
            values: v,
            value_range: (0.0, 1.0),
            colormap: Colormap::Jet,
            view: (0.0, 10.0, 0.0, 10.0),
            target_y: None,
            width_px: 100,
            title: "",
            colorbar_label: "",
        }
    }

    fn pixel(buf: &[u8], w: u32, (c, r): (u32, u32)) -> Rgb {
        let i = (r as usize * w as usize + c as usize) * 3;
        [buf[i], buf[i + 1], buf[i + 2]]
    }

    #[test]
    fn disc_is_round_and_to_scale() {
        let (x, y, v) = ([5.0], [5.0], [1.0]);
        let s = base(&x, &y, &v);
        let (buf, l) = rasterise(&s).unwrap();
        assert_eq!(l.scale, 10.0);
        let colour = Colormap::Jet.rgb(1.0);
        let (cx, cy) = l.to_pixel(5.0, 5.0);
        let w = l.image_px.0;
        // radius 5 px: inside at 4 px, outside at 6 px, in all four directions
        for (dx, dy) in [(1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0)] {
            let at = |d: f64| ((cx + dx * d) as u32, (cy + dy * d) as u32);
            assert_eq!(pixel(&buf, w, at(4.0)), colour);
            assert_eq!(pixel(&buf, w, at(6.5)), BACKGROUND);
        }
        // corner of the bounding box is outside the disc
        assert_eq!(
            pixel(&buf, w, ((cx + 4.5) as u32, (cy + 4.5) as u32)),
            BACKGROUND
        );
    }

    #[test]
    fn tiny_discs_get_a_pixel_and_off_panel_discs_are_clipped() {
        let x = [5.0, -100.0, 1e300, 9.99];
        let y = [5.0, 5.0, 1e300, 0.01];
        let v = [0.0, 1.0, 1.0, f64::NAN];
        let mut s = base(&x, &y, &v);
        s.diameter = 1e-6;
        let (buf, l) = rasterise(&s).unwrap();
        let (cx, cy) = l.to_pixel(5.0, 5.0);
        assert_eq!(
            pixel(&buf, l.image_px.0, (cx as u32, cy as u32)),
            Colormap::Jet.rgb(0.0)
        );
        let (cx, cy) = l.to_pixel(9.99, 0.01);
        assert_eq!(
            pixel(&buf, l.image_px.0, (cx as u32, cy as u32)),
            crate::colormap::NAN_COLOUR
        );
    }

    #[test]
    fn target_band_below_surface() {
        let mut s = base(&[], &[], &[]);
        s.target_y = Some(2.0);
        let (buf, l) = rasterise(&s).unwrap();
        let w = l.image_px.0;
        let (c, r) = l.to_pixel(5.0, 1.0);
        assert_eq!(pixel(&buf, w, (c as u32, r as u32)), TARGET_COLOUR);
        let (c, r) = l.to_pixel(5.0, 3.0);
        assert_eq!(pixel(&buf, w, (c as u32, r as u32)), BACKGROUND);
    }

    #[test]
    fn tall_views_are_capped() {
        let mut s = base(&[], &[], &[]);
        s.view = (0.0, 1.0, 0.0, 100.0);
        s.width_px = 1000;
        let (_, l) = rasterise(&s).unwrap();
        assert_eq!(l.panel_px.3, MAX_PANEL_PX);
        assert_eq!(l.panel_px.2, 41);
    }
}
