//! `.vtu` / `.vtp` written here read back with the `vtkio` crate exactly;
//! `.pvd` lists every entry.

use vtkio::model::{Attribute, DataSet, ElementType, IOBuffer, Piece, VertexNumbers};
use vtkio::Vtk;

use viz::{pvd_bytes, vtp_target_bytes, vtu_bytes, VtuParticles};

fn parse(bytes: &[u8]) -> Vtk {
    Vtk::parse_xml(bytes).expect("vtkio parses the file")
}

fn point_arrays(data: &vtkio::model::Attributes) -> Vec<(String, usize, IOBuffer)> {
    data.point
        .iter()
        .map(|a| match a {
            Attribute::DataArray(d) => {
                let comps = match d.elem {
                    ElementType::Scalars { num_comp, .. } => num_comp as usize,
                    ElementType::Vectors => 3,
                    ElementType::Generic(n) => n as usize,
                    _ => 0,
                };
                (d.name.clone(), comps, d.data.clone())
            }
            Attribute::Field { name, .. } => (name.clone(), 0, IOBuffer::U8(vec![])),
        })
        .collect()
}

/// vtkio (0.6) parses the appended section as XML text, so it cannot read raw
/// bytes `<` (0x3C) or `&` (0x26) although the VTK format (and ParaView)
/// allows any byte there. The vtkio test therefore uses values free of those
/// bytes, and fewer than 38 points (the connectivity array holds 0..n, and 38
/// is `&`); `raw_bytes_round_trip_with_minimal_reader` covers arbitrary bytes
/// and sizes.
fn xml_safe(v: f64) -> bool {
    !v.to_le_bytes().iter().any(|b| *b == b'<' || *b == b'&')
}

fn safe_series(n: usize, f: impl Fn(usize) -> f64) -> Vec<f64> {
    (0..).map(&f).filter(|v| xml_safe(*v)).take(n).collect()
}

#[test]
fn vtu_round_trips_through_vtkio() {
    let n = 30;
    let x = safe_series(n, |i| 1e-3 * (i % 6) as f64 + 3.7e-4);
    let y = safe_series(n, |i| 1e-3 * (i / 6) as f64 - 2.5e-4);
    let vx = safe_series(n, |i| ((i * 7919) % 1000) as f64 * 0.37 - 150.0);
    let vy = safe_series(n, |i| -500.0 + i as f64 * 0.125);
    let spin = safe_series(n, |i| 1e5 * (i as f64).sin());
    let id: Vec<u64> = (0..)
        .filter(|i: &u64| !i.to_le_bytes().contains(&b'<') && !i.to_le_bytes().contains(&b'&'))
        .take(n)
        .collect();
    let bytes = vtu_bytes(&VtuParticles {
        x: &x,
        y: &y,
        diameter: 1e-3,
        vx: &vx,
        vy: &vy,
        spin: &spin,
        id: &id,
    })
    .unwrap();
    let vtk = parse(&bytes);
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("not an UnstructuredGrid");
    };
    assert_eq!(pieces.len(), 1);
    let Piece::Inline(piece) = &pieces[0] else {
        panic!("piece not inline");
    };
    // points
    let want_pts: Vec<f64> = (0..n).flat_map(|i| [x[i], y[i], 0.0]).collect();
    match &piece.points {
        IOBuffer::F64(p) => assert_eq!(
            p.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            want_pts.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        ),
        other => panic!("points read as {:?}", other.scalar_type()),
    }
    // cells: one vertex per point
    assert_eq!(piece.cells.types, vec![vtkio::model::CellType::Vertex; n]);
    let (conn, offs) = match &piece.cells.cell_verts {
        VertexNumbers::XML {
            connectivity,
            offsets,
        } => (connectivity.clone(), offsets.clone()),
        VertexNumbers::Legacy { .. } => panic!("legacy cells"),
    };
    assert_eq!(conn, (0..n as u64).collect::<Vec<_>>());
    assert_eq!(offs, (1..=n as u64).collect::<Vec<_>>());
    // arrays
    let arrays = point_arrays(&piece.data);
    let names: Vec<&str> = arrays.iter().map(|a| a.0.as_str()).collect();
    assert_eq!(names, ["diameter", "velocity", "spin", "id"]);
    let want_vel: Vec<f64> = (0..n).flat_map(|i| [vx[i], vy[i], 0.0]).collect();
    for (name, comps, data) in &arrays {
        match (name.as_str(), data) {
            ("diameter", IOBuffer::F64(d)) => {
                assert_eq!(*comps, 1);
                assert_eq!(d, &vec![1e-3; n]);
            }
            ("velocity", IOBuffer::F64(d)) => {
                assert_eq!(*comps, 3);
                assert_eq!(d, &want_vel);
            }
            ("spin", IOBuffer::F64(d)) => assert_eq!(d, &spin),
            ("id", IOBuffer::U64(d)) => assert_eq!(d, &id),
            (name, d) => panic!("{name} read as {:?}", d.scalar_type()),
        }
    }
}

#[test]
fn empty_vtu_is_valid() {
    let bytes = vtu_bytes(&VtuParticles {
        x: &[],
        y: &[],
        diameter: 1e-3,
        vx: &[],
        vy: &[],
        spin: &[],
        id: &[],
    })
    .unwrap();
    let vtk = parse(&bytes);
    assert!(matches!(vtk.data, DataSet::UnstructuredGrid { .. }));
}

#[test]
fn target_vtp_round_trips() {
    let vtk = parse(&vtp_target_bytes(-0.25e-3, 0.0, 0.05).unwrap());
    let DataSet::PolyData { pieces, .. } = vtk.data else {
        panic!("not PolyData");
    };
    let Piece::Inline(piece) = &pieces[0] else {
        panic!("piece not inline");
    };
    assert_eq!(
        piece.points,
        IOBuffer::F64(vec![0.0, -0.25e-3, 0.0, 0.05, -0.25e-3, 0.0])
    );
    match &piece.lines {
        Some(VertexNumbers::XML {
            connectivity,
            offsets,
        }) => {
            assert_eq!(connectivity, &vec![0, 1]);
            assert_eq!(offsets, &vec![2]);
        }
        other => panic!("lines: {other:?}"),
    }
}

#[test]
fn pvd_lists_every_snapshot_in_order() {
    let entries: Vec<(f64, String)> = (0..25)
        .map(|k| {
            (
                k as f64 * 1.0e-6 / 3.0,
                format!("snapshots/particles_{k:06}.vtu"),
            )
        })
        .collect();
    let text = String::from_utf8(pvd_bytes(&entries).unwrap()).unwrap();
    assert!(text.starts_with("<?xml"));
    assert!(text.contains(r#"<VTKFile type="Collection""#));
    let listed: Vec<(f64, String)> = text
        .lines()
        .filter(|l| l.starts_with("<DataSet"))
        .map(|l| {
            let attr = |name: &str| {
                let start = l.find(&format!("{name}=\"")).unwrap() + name.len() + 2;
                let len = l[start..].find('"').unwrap();
                l[start..start + len].to_string()
            };
            (attr("timestep").parse().unwrap(), attr("file"))
        })
        .collect();
    assert_eq!(
        listed, entries,
        "times round-trip exactly and every file is listed"
    );
    // file names are escaped
    let text = String::from_utf8(pvd_bytes(&[(0.0, "a&b\".vtu")]).unwrap()).unwrap();
    assert!(text.contains(r#"file="a&amp;b&quot;.vtu""#));
    assert!(String::from_utf8(pvd_bytes::<&str>(&[]).unwrap())
        .unwrap()
        .contains("<Collection>"));
}

/// A minimal reader of raw appended VTK XML: DataArray attributes from the
/// header, then each block (UInt64 byte count + bytes) at its offset after `_`.
fn read_raw_appended(file: &[u8]) -> Vec<(String, String, usize, Vec<u8>)> {
    let tag = b"<AppendedData encoding=\"raw\">";
    let at = file
        .windows(tag.len())
        .position(|w| w == tag)
        .expect("AppendedData");
    let header = std::str::from_utf8(&file[..at]).expect("header is text");
    assert!(
        header.contains(r#"header_type="UInt64""#)
            && header.contains(r#"byte_order="LittleEndian""#)
    );
    let underscore = at
        + tag.len()
        + file[at + tag.len()..]
            .iter()
            .position(|b| *b == b'_')
            .unwrap();
    let data = &file[underscore + 1..];
    let attr = |el: &str, name: &str| {
        let key = format!(" {name}=\"");
        el.find(&key).map(|s| {
            let rest = &el[s + key.len()..];
            rest[..rest.find('"').unwrap()].to_string()
        })
    };
    let mut out = Vec::new();
    let mut end_of_data = 0;
    for el in header.split("<DataArray").skip(1) {
        let el = &el[..el.find("/>").unwrap()];
        assert_eq!(attr(el, "format").as_deref(), Some("appended"));
        let offset: usize = attr(el, "offset").unwrap().parse().unwrap();
        let len = u64::from_le_bytes(data[offset..offset + 8].try_into().unwrap()) as usize;
        out.push((
            attr(el, "Name").unwrap_or_default(),
            attr(el, "type").unwrap(),
            attr(el, "NumberOfComponents").map_or(1, |c| c.parse().unwrap()),
            data[offset + 8..offset + 8 + len].to_vec(),
        ));
        end_of_data = end_of_data.max(offset + 8 + len);
    }
    assert_eq!(&data[end_of_data..], b"\n</AppendedData>\n</VTKFile>\n");
    out
}

fn f64s(b: &[u8]) -> Vec<u64> {
    b.chunks_exact(8)
        .map(|c| u64::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

#[test]
fn raw_bytes_round_trip_with_minimal_reader() {
    // bit patterns full of '<', '&', '_', '\n' and NaN payloads
    let n = 300;
    let bits = |k: u64| (0..n as u64).map(move |i| f64::from_bits(0x3C26_5F0A_3C26_0000 ^ (i * k)));
    let x: Vec<f64> = bits(1).collect();
    let y: Vec<f64> = bits(3).collect();
    let vx: Vec<f64> = bits(5).collect();
    let vy: Vec<f64> = (0..n)
        .map(|i| if i % 2 == 0 { f64::NAN } else { -0.0 })
        .collect();
    let spin: Vec<f64> = bits(7).collect();
    let id: Vec<u64> = (0..n as u64).map(|i| 0x3C3C_2626_0000_0000 + i).collect();
    let d = f64::from_bits(0x3F3C_2600_0000_0000);
    let file = vtu_bytes(&VtuParticles {
        x: &x,
        y: &y,
        diameter: d,
        vx: &vx,
        vy: &vy,
        spin: &spin,
        id: &id,
    })
    .unwrap();
    let arrays = read_raw_appended(&file);
    let names: Vec<&str> = arrays.iter().map(|a| a.0.as_str()).collect();
    assert_eq!(
        names,
        [
            "diameter",
            "velocity",
            "spin",
            "id",
            "Points",
            "connectivity",
            "offsets",
            "types"
        ]
    );
    let bits_of = |v: &[f64]| v.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    let interleave =
        |a: &[f64], b: &[f64]| (0..n).flat_map(|i| [a[i], b[i], 0.0]).collect::<Vec<f64>>();
    for (name, ty, comps, bytes) in &arrays {
        match name.as_str() {
            "diameter" => assert_eq!(
                (ty.as_str(), *comps, f64s(bytes)),
                ("Float64", 1, vec![d.to_bits(); n])
            ),
            "velocity" => assert_eq!(
                (ty.as_str(), *comps, f64s(bytes)),
                ("Float64", 3, bits_of(&interleave(&vx, &vy)))
            ),
            "spin" => assert_eq!((ty.as_str(), f64s(bytes)), ("Float64", bits_of(&spin))),
            "id" => assert_eq!((ty.as_str(), f64s(bytes)), ("UInt64", id.clone())),
            "Points" => assert_eq!(
                (ty.as_str(), *comps, f64s(bytes)),
                ("Float64", 3, bits_of(&interleave(&x, &y)))
            ),
            "connectivity" => assert_eq!(
                (ty.as_str(), f64s(bytes)),
                ("Int64", (0..n as u64).collect())
            ),
            "offsets" => assert_eq!(
                (ty.as_str(), f64s(bytes)),
                ("Int64", (1..=n as u64).collect())
            ),
            "types" => assert_eq!((ty.as_str(), bytes.clone()), ("UInt8", vec![1u8; n])),
            other => panic!("unexpected array {other}"),
        }
    }
    let header = String::from_utf8_lossy(&file[..200]);
    assert!(header.contains(&format!(r#"NumberOfPoints="{n}" NumberOfCells="{n}""#)));
}
