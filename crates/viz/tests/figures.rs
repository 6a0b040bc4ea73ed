//! PNG figures and snapshots decode with the expected size and show the data
//! where the coordinate mapping says.

use image::RgbImage;
use viz::colormap::{Colormap, NAN_COLOUR};
use viz::plot::{Marker, PALETTE};
use viz::snapshot::{render_snapshot, BACKGROUND, TARGET_COLOUR};
use viz::{
    render_figure, snapshot_png, ColourBar, Figure, LegendPosition, Series, Snapshot, Style,
};

fn decode(png: &[u8]) -> RgbImage {
    image::load_from_memory_with_format(png, image::ImageFormat::Png)
        .expect("valid PNG")
        .to_rgb8()
}

fn near(img: &RgbImage, (c, r): (i32, i32), radius: i32, colour: [u8; 3]) -> bool {
    (-radius..=radius).any(|dy| {
        (-radius..=radius).any(|dx| {
            let (x, y) = (c + dx, r + dy);
            x >= 0
                && y >= 0
                && (x as u32) < img.width()
                && (y as u32) < img.height()
                && img.get_pixel(x as u32, y as u32).0 == colour
        })
    })
}

fn pressure_figure() -> Figure {
    let mut fig = Figure::new("Problem A: p̄ vs t̄", "t̄", "p̄");
    fig.width_px = 640;
    fig.height_px = 420;
    // foam as a line, DEM as markers (the paper's Fig. 5b style)
    let foam: Vec<(f64, f64)> = (0..=40).map(|k| (k as f64 * 100.0, 1.2)).collect();
    let dem = vec![(1000.0, 2.0), (2000.0, 1.3), (3000.0, 1.25)];
    fig.series.push(Series::line("foam FE", foam));
    fig.series.push(Series {
        style: Style::Markers {
            shape: Marker::Dot,
            size_px: 4,
        },
        ..Series::markers("DEM", dem)
    });
    fig.series
        .push(Series::dashed("", vec![(0.0, 0.5), (4000.0, 0.5)]));
    fig.y_range = Some((0.0, 3.0));
    fig.caption = Some("quick scale: W = 100 D".into());
    fig
}

#[test]
fn figure_png_has_size_and_curves_where_mapped() {
    let fig = pressure_figure();
    let out = render_figure(&fig).unwrap();
    let img = decode(&out.png);
    assert_eq!((img.width(), img.height()), (640, 420));

    // the solid line (palette 0) at a few of its data points
    for t in [500.0, 2000.0, 3500.0] {
        let p = out.map.to_pixel(t, 1.2);
        assert!(
            near(&img, p, 1, PALETTE[0]),
            "line missing at t̄ = {t}, pixel {p:?}"
        );
    }
    // filled DEM markers (palette 1) are centred on their data points
    for (t, p) in [(1000.0, 2.0), (2000.0, 1.3)] {
        let px = out.map.to_pixel(t, p);
        assert_eq!(
            img.get_pixel(px.0 as u32, px.1 as u32).0,
            PALETTE[1],
            "marker at {t}"
        );
    }
    // the dashed line (palette 2) appears somewhere along y = 0.5
    let y = out.map.to_pixel(0.0, 0.5).1;
    let (x0, _, x1, _) = out.map.plot_area_px;
    let hits = (x0..x1)
        .filter(|&x| near(&img, (x, y), 1, PALETTE[2]))
        .count();
    let span = (x1 - x0) as usize;
    assert!(
        hits > span / 4 && hits < span * 19 / 20,
        "dashed: {hits} of {span}"
    );
    // and nowhere else than on its line: far above it there is no palette-2 pixel
    let above = out.map.to_pixel(2000.0, 2.8);
    assert!(!near(&img, above, 3, PALETTE[2]));
}

#[test]
fn a_colour_bar_shows_the_colours_of_its_range_beside_the_plot() {
    // Forty lines coloured by a value in [60, 600], no legend: the bar at the right runs from
    // the colour of 60 at the bottom to that of 600 at the top, outside the plot area.
    let bar = ColourBar {
        span: (0.0, 0.85),
        ..ColourBar::new("t̄", (60.0, 600.0), Colormap::Viridis)
    };
    let mut fig = Figure::new("profiles", "x", "v");
    for k in 0..40 {
        let t = 60.0 + 540.0 * k as f64 / 39.0;
        let x = k as f64;
        fig.series
            .push(Series::line("", vec![(x, 0.0), (x + 5.0, -1.0)]).with_colour(bar.rgb(t)));
    }
    fig.legend = LegendPosition::Hidden;
    fig.colour_bar = Some(bar.clone());
    let out = render_figure(&fig).unwrap();
    let img = decode(&out.png);
    let (_, y0, x1, y1) = out.map.plot_area_px;
    // The bar's column: right of the plot area, the first pixels carrying the bottom colour.
    let bottom = bar.rgb(60.0);
    let top = bar.rgb(600.0);
    let close = |a: [u8; 3], b: [u8; 3]| (0..3).all(|i| a[i].abs_diff(b[i]) <= 8);
    let col = (x1 as u32..img.width())
        .find(|&x| close(img.get_pixel(x, (y1 - 3) as u32).0, bottom))
        .expect("the bar's bottom colour right of the plot");
    let got = img.get_pixel(col + 2, (y0 + 3) as u32).0;
    assert!(close(got, top), "top colour {got:?}, want {top:?}");
    assert_eq!(bar.rgb(f64::NAN), NAN_COLOUR);
    assert_eq!(bar.rgb(1e9), top, "clamped to the range");
    // Without the bar the plot area is wider.
    let mut plain = fig.clone();
    plain.colour_bar = None;
    assert!(render_figure(&plain).unwrap().map.plot_area_px.2 > x1 + 50);
}

#[test]
fn figure_text_is_rendered_with_the_embedded_font() {
    // The same figure with and without labels: text pixels must differ in the
    // title strip, the axis label strip and the caption strip.
    let fig = pressure_figure();
    let mut bare = fig.clone();
    bare.title.clear();
    bare.x_label.clear();
    bare.y_label = String::new();
    bare.caption = Some(String::new());
    let a = decode(&render_figure(&fig).unwrap().png);
    let b = decode(&render_figure(&bare).unwrap().png);
    let differs = |rows: std::ops::Range<u32>, cols: std::ops::Range<u32>| {
        rows.clone()
            .any(|y| cols.clone().any(|x| a.get_pixel(x, y) != b.get_pixel(x, y)))
    };
    assert!(differs(0..40, 0..640), "title not drawn");
    assert!(differs(390..420, 0..640), "caption not drawn");
    assert!(differs(40..380, 0..40), "y label not drawn");
}

#[test]
fn snapshot_disc_colours_and_white_background() {
    let x = [0.010, 0.030, 0.050];
    let y = [0.020, 0.020, 0.040];
    let values = [0.0, 0.5, f64::NAN];
    let s = Snapshot {
        x: &x,
        y: &y,
        diameter: 0.004,
        values: &values,
        value_range: (0.0, 1.0),
        colormap: Colormap::Viridis,
        view: (0.0, 0.06, 0.0, 0.06),
        target_y: Some(0.005),
        width_px: 300,
        title: "t̄ = 2000",
        colorbar_label: "|v₂|/v₀",
    };
    let out = render_snapshot(&s).unwrap();
    let img = decode(&out.png);
    assert_eq!((img.width(), img.height()), out.layout.image_px);
    assert_eq!(out.layout.panel_px.2, 300);
    assert_eq!(out.layout.panel_px.3, 300, "aspect ratio kept");

    let at = |x: f64, y: f64| {
        let (c, r) = out.layout.to_pixel(x, y);
        img.get_pixel(c as u32, r as u32).0
    };
    assert_eq!(at(0.010, 0.020), Colormap::Viridis.rgb(0.0));
    assert_eq!(at(0.030, 0.020), Colormap::Viridis.rgb(0.5));
    assert_eq!(at(0.050, 0.040), NAN_COLOUR);
    // just inside / outside a disc edge (radius 10 px)
    assert_eq!(at(0.030 + 0.0018, 0.020), Colormap::Viridis.rgb(0.5));
    assert_eq!(at(0.030 + 0.0023, 0.020), BACKGROUND);
    // background away from discs, target band below x_t
    assert_eq!(at(0.045, 0.015), BACKGROUND);
    assert_eq!(at(0.030, 0.002), TARGET_COLOUR);
    // the colour bar shows the map's ends
    let (bx, by, bw, bh) = out.layout.colorbar_px;
    assert_eq!(
        img.get_pixel(bx + bw / 2, by).0,
        Colormap::Viridis.rgb(1.0 - 0.5 / bh as f64)
    );
    assert_eq!(
        img.get_pixel(bx + bw / 2, by + bh - 1).0,
        Colormap::Viridis.rgb(0.5 / bh as f64)
    );
    // tick labels and title text were drawn (dark pixels right of the bar / above the panel)
    let dark = |xs: std::ops::Range<u32>, ys: std::ops::Range<u32>| {
        ys.clone().any(|yy| {
            xs.clone()
                .any(|xx| img.get_pixel(xx, yy).0.iter().all(|&c| c < 100))
        })
    };
    assert!(dark(bx + bw + 8..img.width(), by..by + bh), "tick labels");
    assert!(dark(0..img.width(), 0..out.layout.panel_px.1 - 2), "title");
}

#[test]
fn snapshot_png_is_deterministic() {
    let x: Vec<f64> = (0..1000).map(|i| (i % 40) as f64).collect();
    let y: Vec<f64> = (0..1000).map(|i| (i / 40) as f64).collect();
    let v: Vec<f64> = (0..1000).map(|i| i as f64 / 1000.0).collect();
    let s = Snapshot {
        x: &x,
        y: &y,
        diameter: 1.0,
        values: &v,
        value_range: (0.0, 1.0),
        colormap: Colormap::Jet,
        view: (-1.0, 40.0, -1.0, 25.0),
        target_y: Some(-0.5),
        width_px: 400,
        title: "",
        colorbar_label: "",
    };
    assert_eq!(snapshot_png(&s).unwrap(), snapshot_png(&s).unwrap());
}

#[test]
fn snapshot_title_fits_a_narrow_panel() {
    let s = Snapshot {
        x: &[],
        y: &[],
        diameter: 1.0,
        values: &[],
        value_range: (0.0, 1.0),
        colormap: Colormap::Jet,
        view: (0.0, 1.0, 0.0, 100.0),
        target_y: None,
        width_px: 10,
        title: "a rather long title for a very narrow column snapshot",
        colorbar_label: "|v₂|/v₀",
    };
    let out = render_snapshot(&s).unwrap();
    let img = decode(&out.png);
    // no title ink touches the left or right image edge
    let top = out.layout.panel_px.1;
    for y in 0..top {
        for x in [0, 1, img.width() - 2, img.width() - 1] {
            assert_eq!(
                img.get_pixel(x, y).0,
                BACKGROUND,
                "title clipped at ({x}, {y})"
            );
        }
    }
}
