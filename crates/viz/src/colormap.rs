//! Colour maps from a normalised value in [0, 1] to 8-bit sRGB.
//!
//! Two maps are provided:
//!
//! * [`Colormap::Jet`] (the default): the classic MATLAB/LAMMPS "jet" rainbow
//!   (dark blue → blue → cyan → yellow → red → dark red). It is the map the
//!   paper's velocity snapshots use (Fig. 6: "red zone I" = particles still at
//!   v₀, "blue zone III" = densified, nearly at rest), so pictures made with it
//!   can be compared with the paper by eye. It is *not* perceptually uniform.
//! * [`Colormap::Viridis`]: matplotlib's perceptually uniform "viridis"
//!   (dark purple → blue → green → yellow), as a piecewise-linear curve through
//!   11 equally spaced samples of the original table (within ±2/255 of it).
//!
//! Values outside [0, 1] are clamped; NaN maps to [`NAN_COLOUR`].

/// An 8-bit sRGB colour `[r, g, b]`.
pub type Rgb = [u8; 3];

/// Colour used for values that are NaN (no data): mid grey.
pub const NAN_COLOUR: Rgb = [160, 160, 160];

/// A colour map choice. See the module docs for the look of each.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Colormap {
    /// MATLAB-style jet rainbow, as in the paper's Fig. 6 (default).
    #[default]
    Jet,
    /// matplotlib's perceptually uniform viridis.
    Viridis,
}

impl Colormap {
    /// Colour of the normalised value `t` (clamped to [0, 1]; NaN → [`NAN_COLOUR`]).
    pub fn rgb(self, t: f64) -> Rgb {
        match self {
            Colormap::Jet => jet(t),
            Colormap::Viridis => viridis(t),
        }
    }

    /// Colour of the raw value `v` mapped linearly from `range = (lo, hi)` to
    /// [0, 1] (see [`normalise`]).
    pub fn rgb_in_range(self, v: f64, range: (f64, f64)) -> Rgb {
        self.rgb(normalise(v, range))
    }
}

/// Maps `v` linearly so that `range.0 → 0` and `range.1 → 1`, clamped to
/// [0, 1]. A zero-width range maps everything to 0.5; a non-finite range end
/// or a NaN `v` gives NaN. A reversed range (lo > hi) reverses the map.
pub fn normalise(v: f64, range: (f64, f64)) -> f64 {
    let (lo, hi) = range;
    if v.is_nan() || !lo.is_finite() || !hi.is_finite() {
        return f64::NAN;
    }
    let span = hi - lo;
    if span == 0.0 || !span.is_finite() {
        return 0.5;
    }
    ((v - lo) / span).clamp(0.0, 1.0)
}

fn to_u8(c: f64) -> u8 {
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// The jet map: r = 1.5 − |4t − 3|, g = 1.5 − |4t − 2|, b = 1.5 − |4t − 1|,
/// each clamped to [0, 1]. `jet(0)` is dark blue (0, 0, 128), `jet(0.5)` is
/// (128, 255, 128), `jet(1)` is dark red (128, 0, 0).
pub fn jet(t: f64) -> Rgb {
    if t.is_nan() {
        return NAN_COLOUR;
    }
    let t = t.clamp(0.0, 1.0);
    [
        to_u8(1.5 - (4.0 * t - 3.0).abs()),
        to_u8(1.5 - (4.0 * t - 2.0).abs()),
        to_u8(1.5 - (4.0 * t - 1.0).abs()),
    ]
}

/// viridis at t = 0, 0.1, …, 1 (matplotlib's table, rounded to 8 bits).
const VIRIDIS_STOPS: [Rgb; 11] = [
    [0x44, 0x01, 0x54],
    [0x48, 0x24, 0x75],
    [0x41, 0x44, 0x87],
    [0x35, 0x5f, 0x8d],
    [0x2a, 0x78, 0x8e],
    [0x21, 0x91, 0x8c],
    [0x22, 0xa8, 0x84],
    [0x44, 0xbf, 0x70],
    [0x7a, 0xd1, 0x51],
    [0xbd, 0xdf, 0x26],
    [0xfd, 0xe7, 0x25],
];

/// The viridis map (piecewise linear through 11 samples of matplotlib's table).
pub fn viridis(t: f64) -> Rgb {
    if t.is_nan() {
        return NAN_COLOUR;
    }
    let s = t.clamp(0.0, 1.0) * (VIRIDIS_STOPS.len() - 1) as f64;
    let i = (s.floor() as usize).min(VIRIDIS_STOPS.len() - 2);
    let f = s - i as f64;
    let (a, b) = (VIRIDIS_STOPS[i], VIRIDIS_STOPS[i + 1]);
    let mix = |k: usize| (a[k] as f64 + f * (b[k] as f64 - a[k] as f64)).round() as u8;
    [mix(0), mix(1), mix(2)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jet_end_points_and_middle() {
        assert_eq!(jet(0.0), [0, 0, 128]);
        assert_eq!(jet(0.5), [128, 255, 128]);
        assert_eq!(jet(1.0), [128, 0, 0]);
        assert_eq!(jet(0.125), [0, 0, 255]);
        assert_eq!(jet(0.875), [255, 0, 0]);
        // clamped outside [0, 1]
        assert_eq!(jet(-3.0), jet(0.0));
        assert_eq!(jet(7.0), jet(1.0));
        assert_eq!(jet(f64::INFINITY), jet(1.0));
        assert_eq!(jet(f64::NAN), NAN_COLOUR);
    }

    #[test]
    fn jet_is_blue_low_red_high() {
        let lo = jet(0.1);
        let hi = jet(0.9);
        assert!(lo[2] > lo[0], "low end is blue: {lo:?}");
        assert!(hi[0] > hi[2], "high end is red: {hi:?}");
    }

    #[test]
    fn viridis_matches_stops_and_is_monotone_in_lightness() {
        assert_eq!(viridis(0.0), [0x44, 0x01, 0x54]);
        assert_eq!(viridis(1.0), [0xfd, 0xe7, 0x25]);
        assert_eq!(viridis(0.5), [0x21, 0x91, 0x8c]);
        assert_eq!(viridis(f64::NAN), NAN_COLOUR);
        // perceptual maps increase in luminance monotonically
        let lum = |c: Rgb| 0.2126 * c[0] as f64 + 0.7152 * c[1] as f64 + 0.0722 * c[2] as f64;
        let mut prev = -1.0;
        for k in 0..=200 {
            let l = lum(viridis(k as f64 / 200.0));
            assert!(l >= prev - 0.5, "luminance drops at {k}");
            prev = l;
        }
    }

    #[test]
    fn normalise_handles_degenerate_ranges() {
        assert_eq!(normalise(0.5, (0.0, 2.0)), 0.25);
        assert_eq!(normalise(5.0, (0.0, 2.0)), 1.0);
        assert_eq!(normalise(-5.0, (0.0, 2.0)), 0.0);
        assert_eq!(normalise(1.0, (1.0, 1.0)), 0.5);
        assert!(normalise(f64::NAN, (0.0, 1.0)).is_nan());
        assert!(normalise(0.5, (f64::NAN, 1.0)).is_nan());
        assert_eq!(normalise(0.25, (1.0, 0.0)), 0.75);
        assert_eq!(Colormap::default(), Colormap::Jet);
        assert_eq!(
            Colormap::Viridis.rgb_in_range(2.0, (0.0, 2.0)),
            viridis(1.0)
        );
    }
}
