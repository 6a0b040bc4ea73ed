//! The dynamic state of a [`World`] as bytes, for checkpoints that resume to the same bits.
//!
//! Everything the next steps read is saved: every per-disc array in its current (cell-sorted)
//! order, the neighbour list with its contact history, the binning grid, the wall candidate lists,
//! the target, the accumulators and the counters. Model coefficients and Δt are not saved: the
//! caller rebuilds the world from the same (checked) case and then restores the state. No I/O
//! here; the caller adds the file framing (version, checksum) and writes atomically.

use crate::codec::{Reader, Writer};
use crate::error::DemError;
use crate::math::Vec2;
use crate::neighbor::{Grid, ListChunk, CHUNK};
use crate::particles::N_WALLS;
use crate::world::World;

fn bad(msg: impl Into<String>) -> DemError {
    DemError::Checkpoint(msg.into())
}

/// Append the world's dynamic state to `out`.
pub fn encode_state(w: &World, out: &mut Writer) {
    // A lagging tail is stored with its positions brought up to date, and a pending half kick
    // given (both exact at any time).
    let synced;
    let w = if w.tail_lag() > 0 || w.kick_pending() {
        let mut c = w.clone();
        c.sync();
        synced = c;
        &synced
    } else {
        w
    };
    let p = &w.particles;
    out.u64(w.step);
    out.f64(w.time);
    out.f64(w.params.dt);
    out.f64(w.out.side_force);
    out.f64(w.impulses.target);
    out.f64(w.impulses.side);
    out.f64(w.target.y);
    out.f64(w.target.v);
    out.f64(w.target.force);
    out.f64(w.target.y_ref);
    out.u32(w.out.target_contacts);
    out.u64(w.out.pair_contacts);
    out.f64(w.out.peak_overlap);
    out.f64(w.params.free_velocity.x);
    out.f64(w.params.free_velocity.y);
    out.f64(w.book.free_shift.x);
    out.f64(w.book.free_shift.y);
    out.f64(w.book.frozen_above);
    out.u8(w.options.free_flight as u8);
    out.u64(p.n_local as u64);
    out.u32s(&p.id);
    for v in [
        &p.x, &p.y, &p.vx, &p.vy, &p.omega, &p.fx, &p.fy, &p.tq, &p.x_ref, &p.y_ref,
    ] {
        out.f64s(v);
    }
    let flat: Vec<f64> = p.wall_xi.iter().flat_map(|a| a.iter().copied()).collect();
    out.f64s(&flat);
    out.bools(&p.untouched);
    out.bools(&p.frozen);
    out.bools(&p.mobile);
    let nb = &w.neighbors;
    out.f64(nb.skin);
    out.u64(nb.builds);
    out.u64(nb.frozen as u64);
    let g = nb.grid;
    for v in [g.x0, g.y0, g.cw, g.ch] {
        out.f64(v);
    }
    out.u64(g.nx as u64);
    out.u64(g.ny as u64);
    out.f64(g.period.unwrap_or(f64::NAN));
    out.u64(nb.chunks.len() as u64);
    for c in &nb.chunks {
        out.u32s(&c.start);
        out.u32s(&c.nbr);
        out.f64s(&c.xi);
    }
    for list in w.walls.candidates() {
        out.u32s(list);
    }
}

/// Overwrite the world's dynamic state from `r`. The world must have been built from the same
/// case (same discs, models and Δt); sizes and indices are checked so a damaged state is refused.
pub fn decode_state(w: &mut World, r: &mut Reader) -> Result<(), DemError> {
    let step = r.u64("step")?;
    let time = r.f64("time")?;
    let dt = r.f64("dt")?;
    if dt.to_bits() != w.params.dt.to_bits() {
        return Err(bad(format!(
            "checkpoint Δt {dt:e} s differs from the case's {:e} s",
            w.params.dt
        )));
    }
    let side_force = r.f64("side force")?;
    let imp_t = r.f64("target impulse")?;
    let imp_s = r.f64("side impulse")?;
    let (ty, tv, tf, tyr) = (
        r.f64("target")?,
        r.f64("target")?,
        r.f64("target")?,
        r.f64("target")?,
    );
    let target_contacts = r.u32("contacts")?;
    let pair_contacts = r.u64("contacts")?;
    let peak_overlap = r.f64("peak overlap")?;
    let fv = Vec2::new(r.f64("free velocity")?, r.f64("free velocity")?);
    let fs = Vec2::new(r.f64("free shift")?, r.f64("free shift")?);
    let frozen_above = r.f64("frontier")?;
    let free_flight = r.u8("flag")? != 0;
    let n = r.u64("disc count")? as usize;
    if n != w.particles.n_local {
        return Err(bad(format!(
            "checkpoint holds {n} discs, the case {}",
            w.particles.n_local
        )));
    }
    let id = r.u32s("ids")?;
    let names = [
        "x", "y", "vx", "vy", "omega", "fx", "fy", "tq", "x_ref", "y_ref",
    ];
    let mut arrays = Vec::with_capacity(names.len());
    for name in names {
        arrays.push(r.f64s(name)?);
    }
    let flat = r.f64s("wall history")?;
    let untouched = r.bools("untouched")?;
    let frozen = r.bools("frozen")?;
    let mobile = r.bools("mobile")?;
    if id.len() != n
        || arrays.iter().any(|a| a.len() != n)
        || flat.len() != N_WALLS * n
        || untouched.len() != n
        || frozen.len() != n
        || mobile.len() != n
    {
        return Err(bad("per-disc arrays of the wrong length"));
    }
    let mut seen = vec![false; n];
    for &i in &id {
        if i as usize >= n || std::mem::replace(&mut seen[i as usize], true) {
            return Err(bad(format!("disc id {i} out of range or repeated")));
        }
    }
    // Values, not only sizes: a state that frames and checksums correctly (a hand-edited or
    // foreign file) must still describe a world the engine can step.
    if time.to_bits() != (step as f64 * dt).to_bits() {
        return Err(bad(format!(
            "checkpoint time {time:e} s is not its step {step} × Δt"
        )));
    }
    let scalars = [
        ("side force", side_force),
        ("target impulse", imp_t),
        ("side impulse", imp_s),
        ("target position", ty),
        ("target velocity", tv),
        ("target force", tf),
        ("target reference position", tyr),
        ("free-stream velocity", fv.x),
        ("free-stream velocity", fv.y),
        ("free-stream shift", fs.x),
        ("free-stream shift", fs.y),
    ];
    if let Some((name, v)) = scalars.iter().find(|(_, v)| !v.is_finite()) {
        return Err(bad(format!("non-finite {name} ({v}) in the checkpoint")));
    }
    if !(peak_overlap.is_finite() && peak_overlap >= 0.0) || frozen_above.is_nan() {
        return Err(bad("bad peak overlap or frontier height in the checkpoint"));
    }
    for (name, a) in names.iter().zip(&arrays) {
        if let Some(i) = a.iter().position(|v| !v.is_finite()) {
            return Err(bad(format!(
                "non-finite {name} of disc {} ({}) in the checkpoint",
                id[i], a[i]
            )));
        }
    }
    if let Some(k) = flat.iter().position(|v| !v.is_finite()) {
        return Err(bad(format!(
            "non-finite wall history of disc {} in the checkpoint",
            id[k / N_WALLS]
        )));
    }
    let skin = r.f64("skin")?;
    if skin.to_bits() != w.neighbors.skin.to_bits() {
        return Err(bad("checkpoint skin differs from the case's"));
    }
    let builds = r.u64("builds")?;
    let nfrozen = r.u64("frozen count")? as usize;
    let (x0, y0, cw, ch) = (
        r.f64("grid")?,
        r.f64("grid")?,
        r.f64("grid")?,
        r.f64("grid")?,
    );
    let (nx, ny) = (r.u64("grid")? as usize, r.u64("grid")? as usize);
    let period = r.f64("grid")?;
    if nx == 0
        || ny == 0
        || nx.saturating_mul(ny) > 4 * n + 64
        || !(cw > 0.0 && ch > 0.0 && cw.is_finite() && ch.is_finite())
        || !(x0.is_finite() && y0.is_finite())
    {
        return Err(bad("bad neighbour grid"));
    }
    let grid = Grid {
        x0,
        y0,
        cw,
        ch,
        nx,
        ny,
        period: (!period.is_nan()).then_some(period),
    };
    let nchunks = r.u64("chunk count")? as usize;
    if nchunks != n.div_ceil(CHUNK) {
        return Err(bad("bad neighbour-list chunk count"));
    }
    let mut chunks = Vec::with_capacity(nchunks);
    for c in 0..nchunks {
        let start = r.u32s("list")?;
        let nbr = r.u32s("list")?;
        let xi = r.f64s("list")?;
        let len = CHUNK.min(n - c * CHUNK);
        let ok = start.len() == len + 1
            && start[0] == 0
            && start.windows(2).all(|s| s[0] <= s[1])
            && start[len] as usize == nbr.len()
            && xi.len() == nbr.len()
            && nbr.iter().all(|&j| (j as usize) < n)
            && xi.iter().all(|v| v.is_finite())
            && (0..len).all(|k| {
                // Each pair once, under its lower index; frozen discs (the tail among them,
                // which the pair pass does not cover) in no pair.
                let i = c * CHUNK + k;
                let row = &nbr[start[k] as usize..start[k + 1] as usize];
                (row.is_empty() || !frozen[i])
                    && row.iter().all(|&j| j as usize > i && !frozen[j as usize])
            });
        if !ok {
            return Err(bad(format!("damaged neighbour list in chunk {c}")));
        }
        let mut chunk = ListChunk {
            start,
            nbr,
            xi,
            ..ListChunk::default()
        };
        chunk.set_rows();
        chunk.measure_reach(c);
        chunks.push(chunk);
    }
    let mut cands: [Vec<u32>; 3] = Default::default();
    for c in cands.iter_mut() {
        *c = r.u32s("wall candidates")?;
        if c.iter().any(|&i| i as usize >= n) {
            return Err(bad("wall candidate out of range"));
        }
    }
    // Everything checked: commit.
    w.step = step;
    w.time = time;
    w.out.side_force = side_force;
    w.impulses.target = imp_t;
    w.impulses.side = imp_s;
    w.target.y = ty;
    w.target.v = tv;
    w.target.force = tf;
    w.target.y_ref = tyr;
    w.out.target_contacts = target_contacts;
    w.out.pair_contacts = pair_contacts;
    w.out.peak_overlap = peak_overlap;
    w.params.free_velocity = fv;
    w.book.free_shift = fs;
    w.book.frozen_above = frozen_above;
    w.options.free_flight = free_flight;
    let p = &mut w.particles;
    p.id = id;
    let mut it = arrays.into_iter();
    for dst in [
        &mut p.x,
        &mut p.y,
        &mut p.vx,
        &mut p.vy,
        &mut p.omega,
        &mut p.fx,
        &mut p.fy,
        &mut p.tq,
        &mut p.x_ref,
        &mut p.y_ref,
    ] {
        *dst = it.next().unwrap_or_default();
    }
    p.wall_xi = flat
        .chunks_exact(N_WALLS)
        .map(|c| [c[0], c[1], c[2]])
        .collect();
    p.untouched = untouched;
    p.frozen = frozen;
    let nb_mobile = mobile.iter().filter(|&&m| m).count();
    p.mobile = mobile;
    let nb = &mut w.neighbors;
    nb.mobile = nb_mobile;
    nb.builds = builds;
    nb.frozen = nfrozen;
    nb.grid = grid;
    nb.chunks = chunks;
    w.walls.set_candidates(cands);
    // The tail is a function of the stored state (tail.rs), so it is found again.
    w.book.tail = w.particles.n_local;
    w.book.tail_lag = 0;
    w.book.kick_pending = false;
    w.settle_tail(w.particles.n_local, false);
    Ok(())
}
