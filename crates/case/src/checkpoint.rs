//! Checkpoints of a DEM run: everything needed to continue it to the same bits — the engine state
//! (`dem::checkpoint`), the recorded rows and profiles, the output cursors, the steady-state
//! detector and an opaque block of the caller's own (e.g. the snapshot files written so far) —
//! framed with a magic, a format version, the resolved case text and a CRC-32.
//!
//! Layout: `SANDSLUG-CKPT\0` · u32 version · bytes case_toml · bytes caller · bytes body ·
//! u32 crc32(everything before). No I/O here; the CLI writes the bytes atomically.

use crate::error::CaseError;
use crate::profile::{Profile, Strip};
use crate::run::Run;
use crate::series::Row;
use dem::codec::{crc32, Reader, Writer};

/// First bytes of every checkpoint.
pub const MAGIC: &[u8; 14] = b"SANDSLUG-CKPT\0";
/// Format version; a checkpoint of another version is refused (6: a sandwich's state holds
/// its work and support loss).
pub const VERSION: u32 = 6;

fn bad(msg: impl Into<String>) -> CaseError {
    CaseError::Checkpoint(msg.into())
}

fn de(e: dem::DemError) -> CaseError {
    bad(e.to_string())
}

fn opt(w: &mut Writer, v: Option<f64>) {
    w.u8(v.is_some() as u8);
    w.f64(v.unwrap_or(0.0));
}

fn read_opt(r: &mut Reader, what: &str) -> Result<Option<f64>, CaseError> {
    let flag = r.u8(what).map_err(de)?;
    let v = r.f64(what).map_err(de)?;
    Ok((flag != 0).then_some(v))
}

/// The parts of a checkpoint before the run state is applied.
#[derive(Clone, Debug)]
pub struct Parsed<'a> {
    /// The resolved case the checkpoint was taken with.
    pub case_toml: &'a str,
    /// The caller's block.
    pub caller: &'a [u8],
    body: &'a [u8],
}

impl Run {
    /// Encode the run's state. `caller` is stored verbatim and given back by [`parse`].
    pub fn checkpoint(&self, case_toml: &str, caller: &[u8]) -> Vec<u8> {
        let mut b = Writer::new();
        let rows = &self.rows;
        b.u64(rows.len() as u64);
        for r in rows {
            for v in [
                r.t,
                r.t_bar,
                r.p,
                r.p_bar,
                r.it,
                r.ke,
                r.ke_rot,
                r.target_velocity,
                r.target_position,
                r.i_r,
                r.sand_momentum,
            ] {
                b.f64(v);
            }
            opt(&mut b, r.t_hat);
            opt(&mut b, r.it_over_i0);
            b.u32(r.target_contacts);
            match &r.structure {
                Some(s) => {
                    b.u8(1);
                    for v in [
                        s.front_velocity,
                        s.back_velocity,
                        s.core_compression,
                        s.i_front,
                        s.i_back,
                        s.core_energy,
                    ] {
                        b.f64(v);
                    }
                }
                None => b.u8(0),
            }
        }
        b.u64(self.profiles.len() as u64);
        for p in &self.profiles {
            b.f64(p.t_bar);
            b.u64(p.strips.len() as u64);
            for s in &p.strips {
                b.f64(s.x2_over_d);
                b.f64(s.v2_over_v0);
                b.u32(s.count);
            }
        }
        let c = self.cursors();
        b.u64(c.next_profile as u64);
        b.u64(c.next_snapshot as u64);
        b.f64(c.last_impulse);
        b.f64(c.initial_energy);
        b.u8(c.done as u8);
        match c.steady_anchor {
            Some((t, i, m)) => {
                b.u8(1);
                b.f64(t);
                b.f64(i);
                b.f64(m);
            }
            None => b.u8(0),
        }
        opt(&mut b, c.steady_tol);
        dem::checkpoint::encode_state(&self.world, &mut b);
        match &self.structure {
            Some(s) => {
                let data = s.encode();
                b.u64(data.len() as u64);
                for v in data {
                    b.f64(v);
                }
            }
            None => b.u64(0),
        }
        let mut out = Writer::new();
        out.buf.extend_from_slice(MAGIC);
        out.u32(VERSION);
        out.bytes(case_toml.as_bytes());
        out.bytes(caller);
        out.bytes(&b.buf);
        let crc = crc32(&out.buf);
        out.u32(crc);
        out.buf
    }

    /// Continue this freshly built run (same case) from a parsed checkpoint.
    pub fn restore(&mut self, parsed: &Parsed) -> Result<(), CaseError> {
        let mut r = Reader::new(parsed.body);
        let n = r.u64("rows").map_err(de)? as usize;
        let mut rows = Vec::with_capacity(n.min(parsed.body.len() / 100));
        for _ in 0..n {
            let mut f = [0.0; 11];
            for v in f.iter_mut() {
                *v = r.f64("row").map_err(de)?;
            }
            let t_hat = read_opt(&mut r, "row")?;
            let it_over_i0 = read_opt(&mut r, "row")?;
            let target_contacts = r.u32("row").map_err(de)?;
            let structure = match r.u8("row").map_err(de)? {
                0 => None,
                _ => {
                    let mut s = [0.0; 6];
                    for v in s.iter_mut() {
                        *v = r.f64("row").map_err(de)?;
                    }
                    let [front_velocity, back_velocity, core_compression, i_front, i_back, core_energy] =
                        s;
                    Some(crate::series::StructureRow {
                        front_velocity,
                        back_velocity,
                        core_compression,
                        i_front,
                        i_back,
                        core_energy,
                    })
                }
            };
            let [t, t_bar, p, p_bar, it, ke, ke_rot, target_velocity, target_position, i_r, sand_momentum] =
                f;
            rows.push(Row {
                t,
                t_bar,
                t_hat,
                p,
                p_bar,
                it,
                it_over_i0,
                ke,
                ke_rot,
                target_velocity,
                target_position,
                i_r,
                sand_momentum,
                target_contacts,
                structure,
            });
        }
        let np = r.u64("profiles").map_err(de)? as usize;
        let mut profiles = Vec::with_capacity(np.min(parsed.body.len() / 16));
        for _ in 0..np {
            let t_bar = r.f64("profile").map_err(de)?;
            let ns = r.u64("profile").map_err(de)? as usize;
            if ns > r.remaining() / 20 {
                return Err(bad("truncated checkpoint while reading a profile"));
            }
            let mut strips = Vec::with_capacity(ns);
            for _ in 0..ns {
                strips.push(Strip {
                    x2_over_d: r.f64("strip").map_err(de)?,
                    v2_over_v0: r.f64("strip").map_err(de)?,
                    count: r.u32("strip").map_err(de)?,
                });
            }
            profiles.push(Profile { t_bar, strips });
        }
        let next_profile = r.u64("cursor").map_err(de)? as usize;
        let next_snapshot = r.u64("cursor").map_err(de)? as usize;
        let last_impulse = r.f64("cursor").map_err(de)?;
        let initial_energy = r.f64("cursor").map_err(de)?;
        let done = r.u8("cursor").map_err(de)? != 0;
        let steady_anchor = match r.u8("steady").map_err(de)? {
            0 => None,
            _ => Some((
                r.f64("steady").map_err(de)?,
                r.f64("steady").map_err(de)?,
                r.f64("steady").map_err(de)?,
            )),
        };
        let steady_tol = read_opt(&mut r, "steady")?;
        if !(last_impulse.is_finite() && initial_energy.is_finite()) {
            return Err(bad("non-finite impulse or energy cursor in the checkpoint"));
        }
        if next_profile > self.case.profile_times.len()
            || next_snapshot > self.case.snapshot_times.len()
        {
            return Err(bad(
                "output cursors beyond the case's profile or snapshot times",
            ));
        }
        dem::checkpoint::decode_state(&mut self.world, &mut r).map_err(de)?;
        let ns = r.u64("structure").map_err(de)? as usize;
        if ns > r.remaining() / 8 {
            return Err(bad(
                "truncated checkpoint while reading the sandwich's state",
            ));
        }
        let data = (0..ns)
            .map(|_| r.f64("structure").map_err(de))
            .collect::<Result<Vec<f64>, _>>()?;
        match (&mut self.structure, ns) {
            (None, 0) => {}
            (Some(s), _) if ns > 0 => {
                *s = foam::sandwich::Sandwich::decode(s.spec(), &data)
                    .map_err(|e| bad(format!("the sandwich's state does not fit its case: {e}")))?;
            }
            _ => {
                return Err(bad(
                    "the checkpoint's target is not this case's (sandwich or not)",
                ))
            }
        }
        if r.remaining() != 0 {
            return Err(bad("trailing bytes in the checkpoint body"));
        }
        self.set_restored(
            rows,
            profiles,
            crate::run::Cursors {
                next_profile,
                next_snapshot,
                last_impulse,
                initial_energy,
                done,
                steady_anchor,
                steady_tol,
            },
        );
        Ok(())
    }
}

/// Check the framing (magic, version, CRC) and split a checkpoint into its parts.
pub fn parse(bytes: &[u8]) -> Result<Parsed<'_>, CaseError> {
    if bytes.len() < MAGIC.len() + 8 || &bytes[..MAGIC.len()] != MAGIC {
        return Err(bad("not a sandslug checkpoint (bad magic bytes)"));
    }
    let (data, tail) = bytes.split_at(bytes.len() - 4);
    let stored = u32::from_le_bytes([tail[0], tail[1], tail[2], tail[3]]);
    if crc32(data) != stored {
        return Err(bad("the checkpoint is corrupt (checksum mismatch): it was not used; delete it and run again without --resume"));
    }
    let mut r = Reader::new(&data[MAGIC.len()..]);
    let version = r.u32("version").map_err(de)?;
    if version != VERSION {
        return Err(bad(format!(
            "checkpoint format version {version}, this sandslug reads version {VERSION}"
        )));
    }
    let case = r.bytes("case").map_err(de)?;
    let case_toml =
        std::str::from_utf8(case).map_err(|_| bad("the checkpoint's case text is not UTF-8"))?;
    let caller = r.bytes("caller block").map_err(de)?;
    let body = r.bytes("body").map_err(de)?;
    if r.remaining() != 0 {
        return Err(bad("trailing bytes after the checkpoint body"));
    }
    Ok(Parsed {
        case_toml,
        caller,
        body,
    })
}
