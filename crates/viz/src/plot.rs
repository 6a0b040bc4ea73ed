//! Line and marker figures (the paper's Figs. 5b, 7, 13: p̄ vs t̄, ⟨v₂⟩/v₀ vs
//! x₂/D, Ī_t vs t̂, …) rendered with plotters into an RGB buffer and encoded
//! as PNG bytes.
//!
//! Data are plotted in whatever units the caller uses (usually the paper's
//! normalised quantities); axis labels should say which. Non-finite points are
//! skipped (a line is broken there), and everything outside the axis ranges is
//! clipped. A zero-width range is padded so there is always something to draw.

use plotters::backend::RGBPixel;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::clip::clip_polyline;
use crate::colormap::{normalise, Colormap, Rgb};
use crate::font::{ensure_registered, FONT_FAMILY};
use crate::text::TextBackend;
use crate::util::{draw_err, encode_png, fmt_tick, sanitise_range};
use crate::VizError;

/// Largest allowed side of a figure, pixels.
pub const MAX_FIGURE_PX: u32 = 8192;

/// The fixed palette series colours are taken from, in order (colour-blind
/// friendly "Okabe–Ito"-like hues, plus black), cycling when there are more
/// series than colours.
pub const PALETTE: [Rgb; 8] = [
    [0, 0, 0],       // black
    [0, 114, 178],   // blue
    [213, 94, 0],    // vermilion
    [0, 158, 115],   // bluish green
    [204, 121, 167], // reddish purple
    [230, 159, 0],   // orange
    [86, 180, 233],  // sky blue
    [140, 140, 0],   // olive
];

/// Shape of the markers of a [`Style::Markers`] series.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Marker {
    /// Open circle.
    #[default]
    Circle,
    /// Filled circle.
    Dot,
    /// Open square.
    Square,
    /// Open triangle.
    Triangle,
    /// Diagonal cross.
    Cross,
}

/// How a series is drawn. Sizes are in pixels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// A solid polyline through the points (e.g. foam model / FE results).
    Line {
        /// Stroke width, pixels (0 is drawn as 1).
        width_px: u32,
    },
    /// A dashed polyline through the points (e.g. an analytic asymptote).
    Dashed {
        /// Stroke width, pixels (0 is drawn as 1).
        width_px: u32,
    },
    /// One marker per point, no line (e.g. discrete-element results).
    Markers {
        /// Marker shape.
        shape: Marker,
        /// Marker radius / half-width, pixels (0 is drawn as 1).
        size_px: u32,
    },
}

impl Default for Style {
    fn default() -> Self {
        Style::Line { width_px: 2 }
    }
}

/// One data series of a [`Figure`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend text; an empty label keeps the series out of the legend.
    pub label: String,
    /// Data points `(x, y)` in axis units; non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// How to draw it.
    pub style: Style,
    /// Colour override; `None` takes the next [`PALETTE`] entry by position.
    pub colour: Option<Rgb>,
}

impl Series {
    /// A solid 2 px line.
    pub fn line(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            label: label.into(),
            points,
            style: Style::Line { width_px: 2 },
            colour: None,
        }
    }

    /// A dashed 2 px line.
    pub fn dashed(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            style: Style::Dashed { width_px: 2 },
            ..Series::line(label, points)
        }
    }

    /// Open circles of radius 4 px.
    pub fn markers(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series {
            style: Style::Markers {
                shape: Marker::Circle,
                size_px: 4,
            },
            ..Series::line(label, points)
        }
    }

    /// The same series with an explicit colour.
    pub fn with_colour(mut self, colour: Rgb) -> Self {
        self.colour = Some(colour);
        self
    }
}

/// Where the legend box goes inside the plot area.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LegendPosition {
    /// Top right corner (default).
    #[default]
    UpperRight,
    /// Top left corner.
    UpperLeft,
    /// Bottom right corner.
    LowerRight,
    /// Bottom left corner.
    LowerLeft,
    /// No legend.
    Hidden,
}

/// A colour bar drawn at the right of the plot area, for series coloured by a quantity (e.g.
/// the time of each profile) instead of labelled one by one.
#[derive(Debug, Clone, PartialEq)]
pub struct ColourBar {
    /// Text above the bar, e.g. "t̄".
    pub label: String,
    /// The values at the bottom and at the top of the bar.
    pub range: (f64, f64),
    /// The colour map.
    pub colormap: Colormap,
    /// The part of the colour map the bar spans, as fractions of it (e.g. (0, 0.85) to leave
    /// out viridis' pale yellow end).
    pub span: (f64, f64),
}

impl ColourBar {
    /// A bar over the whole of `colormap` for values in `range`.
    pub fn new(label: impl Into<String>, range: (f64, f64), colormap: Colormap) -> Self {
        ColourBar {
            label: label.into(),
            range,
            colormap,
            span: (0.0, 1.0),
        }
    }

    /// The colour of value `v` (clamped to the range; NaN gives the map's NaN colour).
    pub fn rgb(&self, v: f64) -> Rgb {
        self.colormap
            .rgb(self.span.0 + (self.span.1 - self.span.0) * normalise(v, self.range))
    }
}

/// A 2D line/marker figure.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title drawn above the plot.
    pub title: String,
    /// Horizontal axis label (Unicode allowed, e.g. "t̄").
    pub x_label: String,
    /// Vertical axis label (Unicode allowed, e.g. "p̄").
    pub y_label: String,
    /// Image width, pixels (1..=[`MAX_FIGURE_PX`]).
    pub width_px: u32,
    /// Image height, pixels (1..=[`MAX_FIGURE_PX`]).
    pub height_px: u32,
    /// The data.
    pub series: Vec<Series>,
    /// Horizontal axis range in data units; `None` fits the data (+5 %).
    pub x_range: Option<(f64, f64)>,
    /// Vertical axis range in data units; `None` fits the data (+5 %).
    pub y_range: Option<(f64, f64)>,
    /// A line of small text under the plot, e.g. "quick scale: W = 100 D".
    pub caption: Option<String>,
    /// Legend placement.
    pub legend: LegendPosition,
    /// A colour bar at the right of the plot area; `None`: none.
    pub colour_bar: Option<ColourBar>,
}

impl Figure {
    /// An empty 900×600 px figure with the given title and axis labels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Figure {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            width_px: 900,
            height_px: 600,
            series: Vec::new(),
            x_range: None,
            y_range: None,
            caption: None,
            legend: LegendPosition::UpperRight,
            colour_bar: None,
        }
    }
}

/// The data → pixel mapping of a rendered figure (exactly the one plotters
/// used), so callers and tests can find where a data point landed.
#[derive(Clone)]
pub struct PixelMap {
    coord: Cartesian2d<RangedCoordf64, RangedCoordf64>,
    /// Horizontal axis range actually used, data units.
    pub x_range: (f64, f64),
    /// Vertical axis range actually used, data units.
    pub y_range: (f64, f64),
    /// Plot area in image pixels: `(x0, y0, x1, y1)`, exclusive ends.
    pub plot_area_px: (i32, i32, i32, i32),
}

impl std::fmt::Debug for PixelMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PixelMap")
            .field("x_range", &self.x_range)
            .field("y_range", &self.y_range)
            .field("plot_area_px", &self.plot_area_px)
            .finish()
    }
}

impl PixelMap {
    /// Image pixel `(column, row)` of the data point `(x, y)`.
    pub fn to_pixel(&self, x: f64, y: f64) -> (i32, i32) {
        self.coord.translate(&(x, y))
    }
}

/// A rendered figure: PNG bytes and the coordinate mapping used.
#[derive(Debug, Clone)]
pub struct RenderedFigure {
    /// The PNG file image.
    pub png: Vec<u8>,
    /// Data → pixel mapping.
    pub map: PixelMap,
}

/// Renders `fig` and returns the PNG file bytes.
pub fn line_figure(fig: &Figure) -> Result<Vec<u8>, VizError> {
    render_figure(fig).map(|r| r.png)
}

/// Renders `fig` and returns the PNG bytes with the data → pixel mapping.
pub fn render_figure(fig: &Figure) -> Result<RenderedFigure, VizError> {
    ensure_registered()?;
    let (w, h) = (fig.width_px, fig.height_px);
    if w == 0 || h == 0 || w > MAX_FIGURE_PX || h > MAX_FIGURE_PX {
        return Err(VizError::InvalidSize {
            width: w,
            height: h,
            max: MAX_FIGURE_PX,
        });
    }
    let x_range = resolve_range(
        fig.x_range,
        fig.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)),
    );
    let y_range = resolve_range(
        fig.y_range,
        fig.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)),
    );

    let mut buf = vec![255u8; w as usize * h as usize * 3];
    let map = draw_figure(fig, &mut buf, (w, h), x_range, y_range)?;
    let png = encode_png(buf, w, h)?;
    Ok(RenderedFigure { png, map })
}

/// Axis range: the requested one (sanitised) or the data's extent plus 5 %.
fn resolve_range(requested: Option<(f64, f64)>, data: impl Iterator<Item = f64>) -> (f64, f64) {
    if let Some((a, b)) = requested {
        if a.is_finite() && b.is_finite() {
            return sanitise_range(a.min(b), a.max(b));
        }
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in data.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return (0.0, 1.0);
    }
    let pad = 0.05 * (hi - lo);
    sanitise_range(lo - pad, hi + pad)
}

fn draw_figure(
    fig: &Figure,
    buf: &mut [u8],
    (w, h): (u32, u32),
    x_range: (f64, f64),
    y_range: (f64, f64),
) -> Result<PixelMap, VizError> {
    let bitmap =
        BitMapBackend::<RGBPixel>::with_buffer_and_format(buf, (w, h)).map_err(draw_err)?;
    let backend = TextBackend::new(bitmap);
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(draw_err)?;

    // Text sizes scale with the figure (reference: 600 px on the short side).
    let k = (w.min(h) as f64 / 600.0).clamp(0.35, 4.0);
    let px = |v: f64| ((v * k).round() as i32).max(1);
    let caption_h = if fig.caption.is_some() {
        px(26.0) as u32
    } else {
        0
    };
    let (plot_root, caption_root) = root.split_vertically(h.saturating_sub(caption_h));
    let bar_w = if fig.colour_bar.is_some() {
        px(90.0) as u32
    } else {
        0
    };
    let (plot_root, bar_root) = plot_root.split_horizontally(w.saturating_sub(bar_w));

    let mut chart = ChartBuilder::on(&plot_root)
        .caption(&fig.title, (FONT_FAMILY, px(24.0)))
        .margin(px(14.0))
        .x_label_area_size(px(58.0))
        .y_label_area_size(px(82.0))
        .build_cartesian_2d(x_range.0..x_range.1, y_range.0..y_range.1)
        .map_err(draw_err)?;

    let x_span = x_range.1 - x_range.0;
    let y_span = y_range.1 - y_range.0;
    let x_fmt = move |v: &f64| fmt_tick(*v, x_span);
    let y_fmt = move |v: &f64| fmt_tick(*v, y_span);
    chart
        .configure_mesh()
        .x_desc(fig.x_label.as_str())
        .y_desc(fig.y_label.as_str())
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style((FONT_FAMILY, px(15.0)))
        .axis_desc_style((FONT_FAMILY, px(19.0)))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(205, 205, 205))
        .axis_style(BLACK.stroke_width(px(1.0) as u32))
        .draw()
        .map_err(draw_err)?;

    let clip = (x_range.0, x_range.1, y_range.0, y_range.1);
    let mut any_label = false;
    for (i, s) in fig.series.iter().enumerate() {
        let c = s.colour.unwrap_or(PALETTE[i % PALETTE.len()]);
        let colour = RGBColor(c[0], c[1], c[2]);
        let label = s.label.as_str();
        any_label |= !label.is_empty();
        match s.style {
            Style::Line { width_px } | Style::Dashed { width_px } => {
                let dashed = matches!(s.style, Style::Dashed { .. });
                let style = colour.stroke_width(width_px.max(1));
                let dash = (6 * width_px.max(1)) as i32;
                for piece in clip_polyline(&s.points, clip) {
                    if dashed {
                        chart.draw_series(DashedLineSeries::new(piece, dash, dash * 2 / 3, style))
                    } else {
                        chart.draw_series(LineSeries::new(piece, style))
                    }
                    .map_err(draw_err)?;
                }
                if !label.is_empty() {
                    let legend_w = px(24.0);
                    chart
                        .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
                        .map_err(draw_err)?
                        .label(label)
                        .legend(move |(x, y)| {
                            let d = legend_w / 4;
                            let (a, b) = if dashed { (d, 2 * d) } else { (legend_w, 0) };
                            EmptyElement::at((x, y))
                                + PathElement::new(vec![(0, 0), (a, 0)], style)
                                + PathElement::new(
                                    vec![(b, 0), (if dashed { 3 * d } else { 0 }, 0)],
                                    style,
                                )
                        });
                }
            }
            Style::Markers { shape, size_px } => {
                let r = size_px.max(1) as i32;
                let stroke = colour.stroke_width(((r + 2) / 4).max(1) as u32);
                let inside: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|&(x, y)| x >= clip.0 && x <= clip.1 && y >= clip.2 && y <= clip.3)
                    .collect();
                // Each shape is its own element type: expand the same code per shape.
                macro_rules! draw_markers {
                    ($make:expr) => {{
                        let anno = chart
                            .draw_series(inside.iter().map(|&p| $make(p)))
                            .map_err(draw_err)?;
                        if !label.is_empty() {
                            anno.label(label).legend(move |(x, y)| $make((x + r, y)));
                        }
                    }};
                }
                match shape {
                    Marker::Circle => draw_markers!(|p| Circle::new(p, r, stroke)),
                    Marker::Dot => draw_markers!(|p| Circle::new(p, r, colour.filled())),
                    Marker::Square => {
                        draw_markers!(
                            |p| EmptyElement::at(p) + Rectangle::new([(-r, -r), (r, r)], stroke)
                        )
                    }
                    Marker::Triangle => draw_markers!(|p| TriangleMarker::new(p, r + 1, stroke)),
                    Marker::Cross => draw_markers!(|p| Cross::new(p, r, stroke)),
                }
            }
        }
    }

    if any_label {
        let pos = match fig.legend {
            LegendPosition::UpperRight => Some(SeriesLabelPosition::UpperRight),
            LegendPosition::UpperLeft => Some(SeriesLabelPosition::UpperLeft),
            LegendPosition::LowerRight => Some(SeriesLabelPosition::LowerRight),
            LegendPosition::LowerLeft => Some(SeriesLabelPosition::LowerLeft),
            LegendPosition::Hidden => None,
        };
        if let Some(pos) = pos {
            chart
                .configure_series_labels()
                .position(pos)
                .margin(px(10.0))
                .legend_area_size(px(30.0))
                .label_font((FONT_FAMILY, px(16.0)))
                .background_style(WHITE.mix(0.9))
                .border_style(RGBColor(120, 120, 120))
                .draw()
                .map_err(draw_err)?;
        }
    }

    if let Some(bar) = &fig.colour_bar {
        let (_, ys) = chart.plotting_area().get_pixel_range();
        draw_colour_bar(&bar_root, bar, (ys.start, ys.end), px)?;
    }

    if let Some(text) = &fig.caption {
        let style = TextStyle::from((FONT_FAMILY, px(15.0)).into_font())
            .color(&RGBColor(70, 70, 70))
            .pos(plotters::style::text_anchor::Pos::new(
                plotters::style::text_anchor::HPos::Left,
                plotters::style::text_anchor::VPos::Center,
            ));
        caption_root
            .draw(&Text::new(
                text.as_str(),
                (px(14.0), caption_h as i32 / 2),
                style,
            ))
            .map_err(draw_err)?;
    }

    let (xs, ys) = chart.plotting_area().get_pixel_range();
    let map = PixelMap {
        coord: chart.as_coord_spec().clone(),
        x_range,
        y_range,
        plot_area_px: (xs.start, ys.start, xs.end, ys.end),
    };
    root.present().map_err(draw_err)?;
    Ok(map)
}

/// The colour bar in its strip `area` (at the right of the plot), spanning the plot area's
/// rows `rows`: a gradient with a frame, five ticks labelled with their values, the label above.
fn draw_colour_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    bar: &ColourBar,
    rows: (i32, i32),
    px: impl Fn(f64) -> i32,
) -> Result<(), VizError> {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    let (top, bottom) = (rows.0.max(px(40.0)), rows.1);
    let (x0, x1) = (px(6.0), px(24.0));
    let bh = (bottom - top).max(1);
    for j in 0..bh {
        let t = 1.0 - (j as f64 + 0.5) / bh as f64;
        let v = bar.range.0 + t * (bar.range.1 - bar.range.0);
        let c = bar.rgb(v);
        area.draw(&Rectangle::new(
            [(x0, top + j), (x1, top + j + 1)],
            RGBColor(c[0], c[1], c[2]).filled(),
        ))
        .map_err(draw_err)?;
    }
    area.draw(&Rectangle::new(
        [(x0, top), (x1, bottom)],
        BLACK.stroke_width(1),
    ))
    .map_err(draw_err)?;
    let span = bar.range.1 - bar.range.0;
    let tick = TextStyle::from((FONT_FAMILY, px(14.0)).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for k in 0..=4 {
        let f = k as f64 / 4.0;
        let y = bottom - (f * bh as f64).round() as i32;
        area.draw(&PathElement::new(
            vec![(x1, y), (x1 + px(4.0), y)],
            BLACK.stroke_width(1),
        ))
        .map_err(draw_err)?;
        let label = fmt_tick(bar.range.0 + f * span, span.abs());
        area.draw(&Text::new(label, (x1 + px(7.0), y), tick.clone()))
            .map_err(draw_err)?;
    }
    let head = TextStyle::from((FONT_FAMILY, px(17.0)).into_font())
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Bottom));
    area.draw(&Text::new(bar.label.as_str(), (x0, top - px(8.0)), head))
        .map_err(draw_err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_padded_and_fitted() {
        assert_eq!(resolve_range(None, std::iter::empty()), (0.0, 1.0));
        let (lo, hi) = resolve_range(None, [1.0, 1.0, f64::NAN].into_iter());
        assert!(lo < 1.0 && hi > 1.0);
        let (lo, hi) = resolve_range(Some((2.0, 0.0)), std::iter::empty());
        assert_eq!((lo, hi), (0.0, 2.0));
        let (lo, hi) = resolve_range(Some((f64::NAN, 1.0)), [0.0, 10.0].into_iter());
        assert_eq!((lo, hi), (-0.5, 10.5));
    }
}
