//! LAMMPS text dumps round-trip exactly and the reader survives garbage.

use viz::{dump_text, parse_dump, DumpBox, DumpParticles};

fn frame(ts: u64, n: usize, seed: u64) -> (String, Vec<u64>, Vec<[f64; 4]>) {
    let mut s = seed;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        f64::from_bits((s >> 12) | 0x3F00_0000_0000_0000) - 0.5
    };
    let ids: Vec<u64> = (0..n as u64).map(|i| i * 3 + 1).collect();
    let vals: Vec<[f64; 4]> = (0..n)
        .map(|_| [next(), next() * 1e-7, next() * 1e9, -next()])
        .collect();
    let col = |k: usize| vals.iter().map(|v| v[k]).collect::<Vec<f64>>();
    let (x, y, vx, vy) = (col(0), col(1), col(2), col(3));
    let b = DumpBox::plane((0.0, 0.05), (-1e-3, 0.3), 1e-3);
    let text = dump_text(
        ts,
        &b,
        &DumpParticles {
            ids: &ids,
            x: &x,
            y: &y,
            vx: &vx,
            vy: &vy,
            radius: 0.5e-3,
        },
    )
    .unwrap();
    (text, ids, vals)
}

#[test]
fn dump_round_trips_exactly_over_several_frames() {
    let (a, ids_a, vals_a) = frame(0, 50, 1);
    let (b, ids_b, vals_b) = frame(1000, 3, 2);
    let (c, _, _) = frame(2000, 0, 3);
    let text = format!("{a}{b}{c}");
    assert!(
        a.starts_with("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n50\nITEM: BOX BOUNDS ff ff pp\n")
    );
    assert!(a.contains("ITEM: ATOMS id type x y z vx vy vz radius\n"));
    let frames = parse_dump(&text).unwrap();
    assert_eq!(frames.len(), 3);
    assert_eq!(frames[0].timestep, 0);
    assert_eq!(frames[1].timestep, 1000);
    assert!(frames[2].atoms.is_empty());
    assert_eq!(
        frames[0].bounds,
        DumpBox::plane((0.0, 0.05), (-1e-3, 0.3), 1e-3)
    );
    for (f, ids, vals) in [(&frames[0], ids_a, vals_a), (&frames[1], ids_b, vals_b)] {
        assert_eq!(f.atoms.len(), ids.len());
        for ((atom, id), v) in f.atoms.iter().zip(ids).zip(vals) {
            assert_eq!(atom.id, id);
            assert_eq!(atom.kind, 1);
            assert_eq!(
                [atom.x, atom.y, atom.vx, atom.vy].map(f64::to_bits),
                v.map(f64::to_bits)
            );
            assert_eq!((atom.z, atom.vz, atom.radius), (0.0, 0.0, 0.5e-3));
        }
    }
}

#[test]
fn reader_accepts_lammps_extras() {
    let text = "ITEM: UNITS\nsi\nITEM: TIME\n0.5\nITEM: TIMESTEP\n7\nITEM: NUMBER OF ATOMS\n1\n\
                ITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n-0.5 0.5\nITEM: ATOMS x y id extra\n0.25 0.75 9 foo\n";
    let f = &parse_dump(text).unwrap()[0];
    assert_eq!(f.timestep, 7);
    assert_eq!((f.atoms[0].id, f.atoms[0].x, f.atoms[0].y), (9, 0.25, 0.75));
    assert!(f.atoms[0].radius.is_nan());
    assert!(parse_dump("").unwrap().is_empty());
    assert!(parse_dump("\n  \n").unwrap().is_empty());
}

#[test]
fn reader_rejects_garbage_without_panicking() {
    let good = frame(5, 4, 9).0;
    let bad = [
        "hello".to_string(),
        "ITEM: TIMESTEP\n".to_string(),
        "ITEM: TIMESTEP\n-1\n".to_string(),
        "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n18446744073709551615\nITEM: BOX BOUNDS ff ff pp\n0 1\n0 1\n0 1\nITEM: ATOMS id x y\n1 2 3\n".to_string(),
        "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS xy xz yz ff ff pp\n0 1 0\n0 1 0\n0 1 0\nITEM: ATOMS id x y\n1 2 3\n".to_string(),
        "ITEM: ATOMS id x y\n1 2 3\n".to_string(),
        "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff pp\n0 1\n0 1\n0 1\nITEM: ATOMS type x y\n1 2 3\n".to_string(),
        good.replace("ITEM: ATOMS", "ITEM: ATOMZ"),
        good[..good.len() - 10].to_string(),
        good.replace(" 1 ", " x "),
        good.replace("\n4\n", "\n5\n"),
        format!("{good}ITEM: TIMESTEP\n3\n"),
    ];
    for (i, text) in bad.iter().enumerate() {
        assert!(parse_dump(text).is_err(), "case {i} accepted:\n{text}");
    }
    // every prefix and some byte-level corruption of a valid dump: no panic
    for cut in 0..good.len() {
        if good.is_char_boundary(cut) {
            let _ = parse_dump(&good[..cut]);
        }
    }
    let mut bytes = good.into_bytes();
    for i in (0..bytes.len()).step_by(7) {
        bytes[i] = b"0-. eE\nI:"[i % 9];
        let _ = parse_dump(&String::from_utf8_lossy(&bytes));
    }
}

#[test]
fn writer_checks_inputs() {
    let b = DumpBox::plane((0.0, 1.0), (0.0, 1.0), 1.0);
    let p = DumpParticles {
        ids: &[1, 2],
        x: &[0.0],
        y: &[0.0, 0.0],
        vx: &[0.0, 0.0],
        vy: &[0.0, 0.0],
        radius: 0.5,
    };
    assert!(dump_text(0, &b, &p).is_err());
    let bad_box = DumpBox {
        boundary: "ff ff".into(),
        ..b
    };
    let p = DumpParticles {
        x: &[0.0, 0.0],
        ..p
    };
    assert!(dump_text(0, &bad_box, &p).is_err());
}
