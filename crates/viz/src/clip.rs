//! Clipping of polylines (data units) to a plot's axis box.

/// Splits a polyline at non-finite points and clips it to the rectangle
/// `(x0, x1, y0, y1)`, returning the visible pieces (each ≥ 2 points).
pub(crate) fn clip_polyline(
    points: &[(f64, f64)],
    rect: (f64, f64, f64, f64),
) -> Vec<Vec<(f64, f64)>> {
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    let flush = |current: &mut Vec<(f64, f64)>, pieces: &mut Vec<Vec<(f64, f64)>>| {
        if current.len() >= 2 {
            pieces.push(std::mem::take(current));
        } else {
            current.clear();
        }
    };
    for pair in points.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        if !(finite(&a) && finite(&b)) {
            flush(&mut current, &mut pieces);
            continue;
        }
        match clip_segment(a, b, rect) {
            Some((p, q)) => {
                if current.last() != Some(&p) {
                    flush(&mut current, &mut pieces);
                    current.push(p);
                }
                current.push(q);
                if q != b {
                    flush(&mut current, &mut pieces);
                }
            }
            None => flush(&mut current, &mut pieces),
        }
    }
    flush(&mut current, &mut pieces);
    // A single finite point inside the box still deserves to be visible.
    if pieces.is_empty() {
        let inside: Vec<_> = points
            .iter()
            .copied()
            .filter(|p| {
                finite(p) && p.0 >= rect.0 && p.0 <= rect.1 && p.1 >= rect.2 && p.1 <= rect.3
            })
            .collect();
        if inside.len() == 1 {
            pieces.push(vec![inside[0], inside[0]]);
        }
    }
    pieces
}

/// Liang–Barsky clipping of segment a→b to `(x0, x1, y0, y1)`.
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    (x0, x1, y0, y1): (f64, f64, f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - x0),
        (dx, x1 - a.0),
        (-dy, a.1 - y0),
        (dy, y1 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if !r.is_finite() {
                return None;
            }
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            (a.0 + t * dx, a.1 + t * dy)
        }
    };
    Some((at(t0), at(t1)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_breaks_at_nan_and_box() {
        let rect = (0.0, 1.0, 0.0, 1.0);
        let pts = vec![
            (0.1, 0.1),
            (0.5, 0.5),
            (f64::NAN, 0.0),
            (0.2, 0.2),
            (0.3, 0.3),
            (2.0, 0.3),
        ];
        let p = clip_polyline(&pts, rect);
        assert_eq!(p.len(), 2);
        assert_eq!(p[0], vec![(0.1, 0.1), (0.5, 0.5)]);
        assert_eq!(p[1], vec![(0.2, 0.2), (0.3, 0.3), (1.0, 0.3)]);
        assert!(clip_polyline(&[], rect).is_empty());
        assert!(clip_polyline(&[(5.0, 5.0), (6.0, 6.0)], rect).is_empty());
        assert_eq!(clip_polyline(&[(0.5, 0.5)], rect).len(), 1);
    }
}
