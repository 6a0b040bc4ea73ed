//! Particle snapshots of a DEM run: per snapshot a PNG (every disc to scale, coloured by
//! |v₂|/v₀ on [0, 1], the target in place), a ParaView `.vtu` with the target as `.vtp`, and a
//! LAMMPS text dump, all under `DIR/snapshots/`; `DIR/snapshots.pvd` and `DIR/target.pvd` list
//! the series for ParaView.

use crate::output::write_atomic;
use anyhow::Result;
use case::spec::{Case, Height, Sides};
use case::ParticleSnapshot;
use std::path::Path;
use viz::{Colormap, DumpBox, DumpParticles, Snapshot, VtuParticles};

/// Largest side of a snapshot's particle panel [px] (viz caps it at 4096).
const PANEL_MAX_PX: f64 = 2400.0;

/// The files written so far.
#[derive(Default)]
pub struct SnapshotFiles {
    /// (t [s], `snapshots/particles.<step>.vtu`).
    pub vtu: Vec<(f64, String)>,
    /// (t [s], `snapshots/target.<step>.vtp`).
    pub vtp: Vec<(f64, String)>,
    /// (t̄, `snapshots/snapshot.<step>.png`).
    pub png: Vec<(f64, String)>,
    /// `snapshots/dump.<step>.txt`.
    pub dumps: Vec<String>,
}

/// The x1 extent to draw and record: the column width, widened to every disc for open sides.
fn x_extent(c: &Case, s: &ParticleSnapshot) -> (f64, f64) {
    let (mut lo, mut hi) = (0.0, c.width);
    if c.sides == Sides::Open {
        let d = c.diameter;
        for &x in &s.x {
            lo = f64::min(lo, x - d);
            hi = f64::max(hi, x + d);
        }
    }
    (lo, hi)
}

/// The x2 extent: from below the target to the height of the initial column above the target
/// (a frame of fixed size that follows a free target, unless rebounding sand rises above it). A
/// semi-infinite column is cut at three times the height of the compacted zone at the end
/// (ρ̄/ρ̄_max · v0 t_end) plus 50 D: above it the sand is undisturbed. Returns the extent and
/// whether it was cut.
fn y_extent(c: &Case, s: &ParticleSnapshot) -> ((f64, f64), bool) {
    let d = c.diameter;
    let base = s.target_y.min(0.0);
    let mut top = base + c.simulated_height();
    let mut cut = false;
    if c.height == Height::SemiInfinite {
        let shown = base + 3.0 * c.rel_density / 0.9 * c.v0 * c.end_time + 50.0 * d;
        if shown < top {
            top = shown;
            cut = true;
        }
    }
    let top =
        s.y.iter()
            .copied()
            .filter(|&y| !cut || y <= top)
            .fold(top, f64::max);
    ((base - 3.0 * d, top + d), cut)
}

impl SnapshotFiles {
    /// Write the files of one snapshot under `out`.
    pub fn write(&mut self, out: &Path, c: &Case, s: &ParticleSnapshot) -> Result<()> {
        let dir = out.join("snapshots");
        std::fs::create_dir_all(&dir)?;
        let d = c.diameter;
        let (x0, x1) = x_extent(c, s);
        let ((y0, y1), cut) = y_extent(c, s);
        // PNG: pixels per D such that the larger side stays within PANEL_MAX_PX, at most 8.
        let (wd, hd) = ((x1 - x0) / d, (y1 - y0) / d);
        let px_per_d = (PANEL_MAX_PX / wd.max(hd)).min(8.0);
        let width_px = (wd * px_per_d).round().max(40.0) as u32;
        let speed: Vec<f64> = s.vy.iter().map(|v| v.abs() / c.v0).collect();
        let title = if cut {
            format!(
                "t̄ = {:.1} (step {}); x₂ ≤ {:.0} D shown",
                s.t_bar,
                s.step,
                (y1 - d) / d
            )
        } else {
            format!("t̄ = {:.1}  (step {})", s.t_bar, s.step)
        };
        let png = viz::snapshot_png(&Snapshot {
            x: &s.x,
            y: &s.y,
            diameter: d,
            values: &speed,
            value_range: (0.0, 1.0),
            colormap: Colormap::Jet,
            view: (x0, x1, y0, y1),
            target_y: Some(s.target_y),
            width_px,
            title: &title,
            colorbar_label: "|v₂|/v₀",
        })?;
        let png_name = format!("snapshots/snapshot.{}.png", s.step);
        write_atomic(&out.join(&png_name), &png)?;
        self.png.push((s.t_bar, png_name));

        let vtu = viz::vtu_bytes(&VtuParticles {
            x: &s.x,
            y: &s.y,
            diameter: d,
            vx: &s.vx,
            vy: &s.vy,
            spin: &s.omega,
            id: &s.id,
        })?;
        let vtu_name = format!("snapshots/particles.{}.vtu", s.step);
        write_atomic(&out.join(&vtu_name), &vtu)?;
        self.vtu.push((s.t, vtu_name));
        let vtp = viz::vtp_target_bytes(s.target_y, x0, x1)?;
        let vtp_name = format!("snapshots/target.{}.vtp", s.step);
        write_atomic(&out.join(&vtp_name), &vtp)?;
        self.vtp.push((s.t, vtp_name));

        // LAMMPS ids start at 1.
        let ids: Vec<u64> = s.id.iter().map(|i| i + 1).collect();
        let mut bounds = DumpBox::plane((x0, x1), (y0, y1), c.thickness);
        bounds.boundary = match c.sides {
            Sides::Walls => "ff fm pp",
            Sides::Periodic => "pp fm pp",
            Sides::Open => "mm fm pp",
        }
        .into();
        let text = viz::dump_text(
            s.step,
            &bounds,
            &DumpParticles {
                ids: &ids,
                x: &s.x,
                y: &s.y,
                vx: &s.vx,
                vy: &s.vy,
                radius: 0.5 * d,
            },
        )?;
        let dump_name = format!("snapshots/dump.{}.txt", s.step);
        write_atomic(&out.join(&dump_name), text.as_bytes())?;
        self.dumps.push(dump_name);
        Ok(())
    }

    /// Write `snapshots.pvd` and `target.pvd` (after the last snapshot).
    pub fn finish(&self, out: &Path) -> Result<Vec<String>> {
        if self.vtu.is_empty() {
            return Ok(vec![]);
        }
        write_atomic(&out.join("snapshots.pvd"), &viz::pvd_bytes(&self.vtu)?)?;
        write_atomic(&out.join("target.pvd"), &viz::pvd_bytes(&self.vtp)?)?;
        Ok(vec!["snapshots.pvd".into(), "target.pvd".into()])
    }
}

/// Most snapshots in the report's strip.
const STRIP_MAX: usize = 6;
/// Height of a snapshot in the strip [px].
const STRIP_HEIGHT_PX: u32 = 900;

/// `figures/snapshots.png`: up to six snapshots (evenly chosen) side by side, each scaled to
/// 900 px high, like the paper's Fig. 6; `None` without snapshots.
pub fn strip(out: &Path, snaps: &SnapshotFiles) -> Result<Option<crate::figures::FigureFile>> {
    let n = snaps.png.len();
    if n == 0 {
        return Ok(None);
    }
    let pick: Vec<usize> = if n <= STRIP_MAX {
        (0..n).collect()
    } else {
        (0..STRIP_MAX)
            .map(|k| k * (n - 1) / (STRIP_MAX - 1))
            .collect()
    };
    let mut tiles = vec![];
    for &k in &pick {
        let path = out.join(&snaps.png[k].1);
        let img = image::load_from_memory(&std::fs::read(&path)?)
            .map_err(|e| anyhow::anyhow!("cannot read back {}: {e}", path.display()))?
            .to_rgb8();
        let (w, h) = img.dimensions();
        let h2 = STRIP_HEIGHT_PX.min(h);
        let w2 = ((w as f64 * h2 as f64 / h as f64).round() as u32).max(1);
        tiles.push(image::imageops::resize(
            &img,
            w2,
            h2,
            image::imageops::FilterType::Triangle,
        ));
    }
    let gap = 12;
    let width: u32 = tiles.iter().map(|t| t.width()).sum::<u32>() + gap * (tiles.len() as u32 - 1);
    let height = tiles.iter().map(|t| t.height()).max().unwrap_or(1);
    let mut canvas = image::RgbImage::from_pixel(width, height, image::Rgb([255, 255, 255]));
    let mut x = 0;
    for t in &tiles {
        image::imageops::replace(&mut canvas, t, x as i64, 0);
        x += t.width() + gap;
    }
    let mut png = std::io::Cursor::new(Vec::new());
    image::DynamicImage::ImageRgb8(canvas)
        .write_to(&mut png, image::ImageFormat::Png)
        .map_err(|e| anyhow::anyhow!("cannot encode the snapshot strip: {e}"))?;
    let times: Vec<String> = pick
        .iter()
        .map(|&k| format!("{:.1}", snaps.png[k].0))
        .collect();
    Ok(Some(crate::figures::FigureFile {
        file: "figures/snapshots.png".into(),
        caption: format!(
            "Particles coloured by |v₂|/v₀ at t̄ = {} (cf. Fig. 6); full-size pictures, ParaView files \
             (snapshots.pvd) and LAMMPS dumps of all {n} snapshots are in snapshots/.",
            times.join(", ")
        ),
        png: png.into_inner(),
    }))
}
