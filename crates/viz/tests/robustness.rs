//! Degenerate inputs (empty series, NaN/∞ values, zero ranges, huge or tiny
//! numbers, bad sizes) give a picture or an error, never a panic.

use viz::plot::Marker;
use viz::{
    line_figure, snapshot_png, vtu_bytes, Colormap, Figure, LegendPosition, Series, Snapshot,
    Style, VizError, VtuParticles,
};

fn decodes(png: &[u8]) -> (u32, u32) {
    let img = image::load_from_memory(png).unwrap();
    (img.width(), img.height())
}

#[test]
fn figures_survive_degenerate_data() {
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    let cases: Vec<Vec<(f64, f64)>> = vec![
        vec![],
        vec![(nan, nan)],
        vec![(1.0, 1.0)],
        vec![(1.0, 1.0), (1.0, 1.0)],
        vec![(0.0, 0.0), (nan, 1.0), (1.0, inf), (2.0, -inf), (3.0, 3.0)],
        vec![(-1e308, 1e308), (1e308, -1e308)],
        vec![(1e-310, 1e-310), (2e-310, 3e-310)],
        vec![(1e15, 1.0), (1e15 + 1.0, 1.0)],
        (0..10_000).map(|i| (i as f64, (i as f64).sin())).collect(),
    ];
    let styles = [
        Style::Line { width_px: 0 },
        Style::Dashed { width_px: 3 },
        Style::Markers {
            shape: Marker::Square,
            size_px: 0,
        },
        Style::Markers {
            shape: Marker::Triangle,
            size_px: 5,
        },
        Style::Markers {
            shape: Marker::Cross,
            size_px: 5,
        },
    ];
    let ranges = [
        None,
        Some((0.0, 0.0)),
        Some((nan, 1.0)),
        Some((5.0, -5.0)),
        Some((-inf, inf)),
    ];
    for (k, pts) in cases.iter().enumerate() {
        let mut fig = Figure::new("", "", "");
        fig.width_px = 200;
        fig.height_px = 150;
        fig.legend = [
            LegendPosition::UpperLeft,
            LegendPosition::Hidden,
            LegendPosition::LowerRight,
        ][k % 3];
        for (j, style) in styles.iter().enumerate() {
            fig.series.push(Series {
                label: format!("s{j}"),
                points: pts.clone(),
                style: *style,
                colour: None,
            });
        }
        fig.x_range = ranges[k % ranges.len()];
        fig.y_range = ranges[(k + 2) % ranges.len()];
        let png = line_figure(&fig).unwrap_or_else(|e| panic!("case {k}: {e}"));
        assert_eq!(decodes(&png), (200, 150));
    }
    // an empty figure with no series at all, and a tiny one
    assert!(line_figure(&Figure::new("empty", "x", "y")).is_ok());
    let mut tiny = Figure::new("t", "x", "y");
    tiny.width_px = 1;
    tiny.height_px = 1;
    tiny.caption = Some("c".into());
    tiny.series
        .push(Series::line("l", vec![(0.0, 0.0), (1.0, 1.0)]));
    let _ = line_figure(&tiny); // a 1×1 figure may fail to lay out, but must not panic
}

#[test]
fn figure_sizes_are_checked() {
    let mut fig = Figure::new("t", "x", "y");
    fig.width_px = 0;
    assert!(matches!(
        line_figure(&fig),
        Err(VizError::InvalidSize { width: 0, .. })
    ));
    fig.width_px = 100_000;
    assert!(matches!(
        line_figure(&fig),
        Err(VizError::InvalidSize { .. })
    ));
}

fn snap<'a>(x: &'a [f64], y: &'a [f64], v: &'a [f64]) -> Snapshot<'a> {
    Snapshot {
        x,
        y,
        diameter: 1.0,
        values: v,
        value_range: (0.0, 1.0),
        colormap: Colormap::Jet,
        view: (0.0, 10.0, 0.0, 10.0),
        target_y: Some(0.0),
        width_px: 64,
        title: "t",
        colorbar_label: "|v₂|/v₀",
    }
}

#[test]
fn snapshots_survive_degenerate_data() {
    let nan = f64::NAN;
    let x = [nan, 1.0, 1e300, -1e300, 5.0, f64::INFINITY];
    let y = [1.0, nan, 1e300, 5.0, -1e300, 1.0];
    let v = [nan, 0.5, f64::INFINITY, -1.0, 2.0, 0.0];
    let mut s = snap(&x, &y, &v);
    assert!(snapshot_png(&s).is_ok());
    for range in [(0.0, 0.0), (nan, nan), (1.0, 0.0), (f64::NEG_INFINITY, 1.0)] {
        s.value_range = range;
        decodes(&snapshot_png(&s).unwrap());
    }
    for view in [
        (0.0, 0.0, 0.0, 0.0),
        (10.0, 0.0, 10.0, 0.0),
        (0.0, 1e-12, 0.0, 1e3),
        (0.0, 1e300, 0.0, 1e-300),
    ] {
        s.view = view;
        let png = snapshot_png(&s).unwrap_or_else(|e| panic!("{view:?}: {e}"));
        let (w, h) = decodes(&png);
        assert!(w <= 4096 + 400 && h <= 4096 + 200, "{view:?}: {w}×{h}");
    }
    s.view = (0.0, 10.0, 0.0, 10.0);
    s.target_y = Some(nan);
    assert!(snapshot_png(&s).is_ok());
    s.target_y = Some(1e300);
    assert!(snapshot_png(&s).is_ok());
    s.diameter = 1e6; // every disc covers the whole panel
    assert!(snapshot_png(&s).is_ok());
    s.diameter = 0.0;
    assert!(snapshot_png(&s).is_ok());
    s.width_px = 1_000_000; // clamped
    s.view = (0.0, 1.0, 0.0, 0.001);
    assert!(snapshot_png(&s).is_ok());

    // empty data, and errors for impossible requests
    assert!(snapshot_png(&snap(&[], &[], &[])).is_ok());
    let e = snapshot_png(&snap(&[1.0], &[], &[])).unwrap_err();
    assert_eq!(
        e,
        VizError::LengthMismatch {
            what: "y",
            expected: 1,
            got: 0
        }
    );
    let mut bad = snap(&[], &[], &[]);
    bad.diameter = nan;
    assert!(matches!(
        snapshot_png(&bad),
        Err(VizError::InvalidValue {
            what: "diameter",
            ..
        })
    ));
    bad.diameter = 1.0;
    bad.view = (nan, 1.0, 0.0, 1.0);
    assert!(snapshot_png(&bad).is_err());
    bad.view = (0.0, 1.0, 0.0, 1.0);
    bad.width_px = 0;
    assert!(matches!(
        snapshot_png(&bad),
        Err(VizError::InvalidSize { .. })
    ));
}

#[test]
fn vtu_accepts_nan_values() {
    let bytes = vtu_bytes(&VtuParticles {
        x: &[f64::NAN],
        y: &[f64::INFINITY],
        diameter: f64::NAN,
        vx: &[0.0],
        vy: &[0.0],
        spin: &[f64::NAN],
        id: &[u64::MAX],
    })
    .unwrap();
    assert!(bytes.starts_with(b"<?xml"));
}
