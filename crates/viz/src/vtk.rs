//! ParaView / VTK XML files: particles as an UnstructuredGrid (`.vtu`) of
//! vertex cells, the target as PolyData (`.vtp`), and a `.pvd` collection
//! listing a time series.
//!
//! Binary data are stored as raw appended data (`<AppendedData
//! encoding="raw">`, `header_type="UInt64"`, little endian): each array is an
//! 8-byte byte count followed by the values. All lengths are metres,
//! velocities m/s, spin rad/s, times seconds (SI, as in the simulation). The
//! plane of motion is x₁–x₂, written as VTK x–y with z = 0.

use crate::util::escape_xml;
use crate::VizError;

/// VTK cell type of a single point.
const VTK_VERTEX: u8 = 1;
/// VTK cell type of a straight line segment.
const VTK_LINE: u8 = 3;

/// Particle data for one `.vtu` file. All slices must have the same length.
#[derive(Debug, Clone, Copy)]
pub struct VtuParticles<'a> {
    /// Centre x₁ (m).
    pub x: &'a [f64],
    /// Centre x₂ (m).
    pub y: &'a [f64],
    /// Disc diameter D (m), written as the per-point array `diameter`.
    pub diameter: f64,
    /// Velocity v₁ (m/s).
    pub vx: &'a [f64],
    /// Velocity v₂ (m/s).
    pub vy: &'a [f64],
    /// Spin ω about x₃ (rad/s), array `spin`.
    pub spin: &'a [f64],
    /// Particle id, array `id` (UInt64).
    pub id: &'a [u64],
}

/// Collects appended arrays and the XML elements that point into them.
struct Appended {
    data: Vec<u8>,
}

impl Appended {
    fn new() -> Self {
        Appended { data: Vec::new() }
    }

    /// Appends one array block (UInt64 byte count + raw little-endian values)
    /// and returns its `<DataArray …/>` element.
    fn array(&mut self, ty: &str, name: Option<&str>, comps: usize, bytes: Vec<u8>) -> String {
        let offset = self.data.len();
        self.data
            .extend_from_slice(&(bytes.len() as u64).to_le_bytes());
        self.data.extend_from_slice(&bytes);
        let name = name
            .map(|n| format!(r#" Name="{}""#, escape_xml(n)))
            .unwrap_or_default();
        let comps = if comps > 1 {
            format!(r#" NumberOfComponents="{comps}""#)
        } else {
            String::new()
        };
        format!(r#"<DataArray type="{ty}"{name}{comps} format="appended" offset="{offset}"/>"#)
    }

    /// Assembles the whole file around the `body` XML of one dataset element.
    fn finish(self, kind: &str, body: &str) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.data.len() + body.len() + 512);
        out.extend_from_slice(
            format!(
                "<?xml version=\"1.0\"?>\n<VTKFile type=\"{kind}\" version=\"1.0\" \
                 byte_order=\"LittleEndian\" header_type=\"UInt64\">\n{body}\
                 <AppendedData encoding=\"raw\">\n_"
            )
            .as_bytes(),
        );
        out.extend_from_slice(&self.data);
        out.extend_from_slice(b"\n</AppendedData>\n</VTKFile>\n");
        out
    }
}

fn f64_bytes(it: impl Iterator<Item = f64>) -> Vec<u8> {
    it.flat_map(f64::to_le_bytes).collect()
}

fn i64_bytes(it: impl Iterator<Item = i64>) -> Vec<u8> {
    it.flat_map(i64::to_le_bytes).collect()
}

fn check_len(what: &'static str, expected: usize, got: usize) -> Result<(), VizError> {
    if expected == got {
        Ok(())
    } else {
        Err(VizError::LengthMismatch {
            what,
            expected,
            got,
        })
    }
}

/// The `.vtu` file image of one particle snapshot: N points (x₁, x₂, 0), N
/// vertex cells, point arrays `diameter` (m), `velocity` (m/s, 3 components,
/// v₃ = 0), `spin` (rad/s) and `id`. Values are written bit-exactly (NaN too).
pub fn vtu_bytes(p: &VtuParticles) -> Result<Vec<u8>, VizError> {
    let n = p.x.len();
    check_len("y", n, p.y.len())?;
    check_len("vx", n, p.vx.len())?;
    check_len("vy", n, p.vy.len())?;
    check_len("spin", n, p.spin.len())?;
    check_len("id", n, p.id.len())?;

    let mut app = Appended::new();
    let points = (0..n).flat_map(|i| [p.x[i], p.y[i], 0.0]);
    let velocity = (0..n).flat_map(|i| [p.vx[i], p.vy[i], 0.0]);
    let a_diam = app.array(
        "Float64",
        Some("diameter"),
        1,
        f64_bytes((0..n).map(|_| p.diameter)),
    );
    let a_vel = app.array("Float64", Some("velocity"), 3, f64_bytes(velocity));
    let a_spin = app.array(
        "Float64",
        Some("spin"),
        1,
        f64_bytes(p.spin.iter().copied()),
    );
    let a_id = app.array(
        "UInt64",
        Some("id"),
        1,
        p.id.iter().flat_map(|v| v.to_le_bytes()).collect(),
    );
    let a_pts = app.array("Float64", Some("Points"), 3, f64_bytes(points));
    let a_conn = app.array("Int64", Some("connectivity"), 1, i64_bytes(0..n as i64));
    let a_off = app.array("Int64", Some("offsets"), 1, i64_bytes(1..=n as i64));
    let a_types = app.array("UInt8", Some("types"), 1, vec![VTK_VERTEX; n]);

    let body = format!(
        "<UnstructuredGrid>\n<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">\n\
         <PointData Scalars=\"diameter\" Vectors=\"velocity\">\n{a_diam}\n{a_vel}\n{a_spin}\n{a_id}\n</PointData>\n\
         <CellData>\n</CellData>\n\
         <Points>\n{a_pts}\n</Points>\n\
         <Cells>\n{a_conn}\n{a_off}\n{a_types}\n</Cells>\n\
         </Piece>\n</UnstructuredGrid>\n"
    );
    Ok(app.finish("UnstructuredGrid", &body))
}

/// The `.vtp` file image of the target surface x₂ = `y_t` (m) as one line
/// segment from x₁ = `x_min` to `x_max` (m). Errors on non-finite input.
pub fn vtp_target_bytes(y_t: f64, x_min: f64, x_max: f64) -> Result<Vec<u8>, VizError> {
    for (what, value) in [("y_t", y_t), ("x_min", x_min), ("x_max", x_max)] {
        if !value.is_finite() {
            return Err(VizError::InvalidValue { what, value });
        }
    }
    let mut app = Appended::new();
    let a_pts = app.array(
        "Float64",
        Some("Points"),
        3,
        f64_bytes([x_min, y_t, 0.0, x_max, y_t, 0.0].into_iter()),
    );
    let a_conn = app.array(
        "Int64",
        Some("connectivity"),
        1,
        i64_bytes([0, 1].into_iter()),
    );
    let a_off = app.array("Int64", Some("offsets"), 1, i64_bytes([2].into_iter()));
    let a_type = app.array("UInt8", Some("cell_type"), 1, vec![VTK_LINE]);
    let body = format!(
        "<PolyData>\n<Piece NumberOfPoints=\"2\" NumberOfVerts=\"0\" NumberOfLines=\"1\" \
         NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n\
         <CellData>\n{a_type}\n</CellData>\n\
         <Points>\n{a_pts}\n</Points>\n\
         <Lines>\n{a_conn}\n{a_off}\n</Lines>\n\
         </Piece>\n</PolyData>\n"
    );
    Ok(app.finish("PolyData", &body))
}

/// The `.pvd` collection listing `(time, file)` entries in the given order:
/// time in seconds (written shortest-round-trip), file a path relative to
/// the `.pvd` (XML-escaped). Errors on a non-finite time.
pub fn pvd_bytes<S: AsRef<str>>(entries: &[(f64, S)]) -> Result<Vec<u8>, VizError> {
    let mut out = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n",
    );
    for (t, file) in entries {
        if !t.is_finite() {
            return Err(VizError::InvalidValue {
                what: "pvd time",
                value: *t,
            });
        }
        out.push_str(&format!(
            "<DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
            escape_xml(file.as_ref())
        ));
    }
    out.push_str("</Collection>\n</VTKFile>\n");
    Ok(out.into_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn appended_blocks_have_u64_headers() {
        let bytes = vtu_bytes(&VtuParticles {
            x: &[1.0],
            y: &[2.0],
            diameter: 0.5,
            vx: &[3.0],
            vy: &[4.0],
            spin: &[5.0],
            id: &[7],
        })
        .unwrap();
        let start = bytes.windows(2).position(|w| w == b"\n_").unwrap() + 2;
        let header = u64::from_le_bytes(bytes[start..start + 8].try_into().unwrap());
        assert_eq!(header, 8); // one f64 diameter
        assert_eq!(
            f64::from_le_bytes(bytes[start + 8..start + 16].try_into().unwrap()),
            0.5
        );
    }

    #[test]
    fn mismatched_lengths_are_errors() {
        let e = vtu_bytes(&VtuParticles {
            x: &[1.0, 2.0],
            y: &[2.0],
            diameter: 0.5,
            vx: &[],
            vy: &[],
            spin: &[],
            id: &[],
        })
        .unwrap_err();
        assert_eq!(
            e,
            VizError::LengthMismatch {
                what: "y",
                expected: 2,
                got: 1
            }
        );
        assert!(pvd_bytes(&[(f64::NAN, "a.vtu")]).is_err());
        assert!(vtp_target_bytes(0.0, f64::INFINITY, 1.0).is_err());
    }
}
