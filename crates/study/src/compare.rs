//! `sandslug compare`: DEM and both foam models on one case, side by side.

use crate::config::{load_case, InputError, Loaded};
use crate::driver::Observer;
use crate::execute::{execute_with, preflight, RunOptions, RunOutput};
use crate::figures::{self, Curve};
use crate::interrupt::Interrupt;
use crate::output::write_atomic;
use anyhow::{Context, Result};
use case::spec::{Case, ModelKind};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The case of `loaded` with `model.kind = model`, validated again.
pub fn with_model(loaded: &Loaded, model: ModelKind) -> Result<Loaded, InputError> {
    let mut file = loaded.case.file.clone();
    file.model.kind = model;
    Ok(Loaded {
        case: file.validate()?,
        base: loaded.base.clone(),
    })
}

fn cell(v: Option<f64>) -> String {
    v.map(|x| format!("{x}")).unwrap_or_default()
}

fn shown(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}"))
        .unwrap_or_else(|| "—".into())
}

/// Shock width of a model's summary: measured (DEM) or the value the FE viscosity is set from
/// (Eq. A6), with where it comes from.
fn shock(c: &Case, model: ModelKind, s: &case::Summary) -> (Option<f64>, &'static str) {
    match model {
        ModelKind::Dem => (s.shock_width_over_D, "measured"),
        ModelKind::FoamFe => (Some(c.file.foam.shock_width_d), "set (Eq. A6)"),
        ModelKind::FoamAnalytic => (None, ""),
    }
}

/// The sandwich keys of `compare.csv`, in order.
const SANDWICH_COLUMNS: &str = "I_front_over_I0,I_back_over_I0,front_velocity_final_over_v0,back_velocity_final_over_v0,core_compression_max_over_h,core_densified,core_energy_over_KE0";

/// A sandwich summary's cells of `compare.csv` (after a comma), or nothing.
fn sandwich_cells(s: &case::Summary) -> String {
    s.sandwich.as_ref().map_or(String::new(), |w| {
        format!(
            ",{},{},{},{},{},{},{}",
            w.i_front_over_i0,
            w.i_back_over_i0,
            w.front_velocity_final_over_v0,
            w.back_velocity_final_over_v0,
            w.core_compression_max_over_h,
            w.core_densified,
            w.core_energy_over_ke0
        )
    })
}

/// The printed table of a sandwich's keys.
fn sandwich_table(runs: &[(ModelKind, RunOutput)]) -> String {
    let mut txt = String::from(
        "model            I_front/I0  I_back/I0  v_front/v0  v_back/v0  max crush/h_c  core E/KE0\n",
    );
    for (m, r) in runs {
        if let Some(w) = &r.summary.sandwich {
            let _ = writeln!(
                txt,
                "{:<14} {:>12.4} {:>10.4} {:>11.4} {:>10.4} {:>14.4} {:>11.4}",
                m.name(),
                w.i_front_over_i0,
                w.i_back_over_i0,
                w.front_velocity_final_over_v0,
                w.back_velocity_final_over_v0,
                w.core_compression_max_over_h,
                w.core_energy_over_ke0
            );
        }
    }
    txt
}

/// `compare.csv` and the printed table.
fn table(c: &Case, runs: &[(ModelKind, RunOutput)]) -> (String, String) {
    let sandwich = matches!(c.target, case::spec::TargetSpec::Sandwich(_));
    let mut csv = String::from(
        "model,p_bar_ss,p_bar_ss_eq15,It_ss_over_I0,t_hat_ss,IR_ss_over_I0,shock_width_over_D,shock_width_source,wall_seconds",
    );
    if sandwich {
        csv.push(',');
        csv.push_str(SANDWICH_COLUMNS);
    }
    csv.push('\n');
    // Written out: the combining macrons and hats would upset the column widths.
    let mut txt =
        String::from("model              p̄_ss    Ī_t^ss     t̂_ss   Ī_R^ss        w/D  wall [s]\n");
    for (m, r) in runs {
        let s = &r.summary;
        let (w, src) = shock(c, *m, s);
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{},{}{}",
            m.name(),
            cell(s.p_bar_ss),
            cell(s.p_bar_ss_eq15),
            cell(s.It_ss_over_I0),
            cell(s.t_hat_ss),
            cell(s.IR_ss_over_I0),
            cell(w),
            src,
            s.wall_seconds,
            sandwich_cells(s)
        );
        let w_txt = match (*m, w) {
            (ModelKind::FoamFe, Some(w)) => format!("{w:.1} set"),
            _ => shown(w, 2),
        };
        let _ = writeln!(
            txt,
            "{:<14} {:>8} {:>9} {:>8} {:>8} {:>10} {:>9.2}",
            m.name(),
            shown(s.p_bar_ss, 4),
            shown(s.It_ss_over_I0, 4),
            shown(s.t_hat_ss, 3),
            shown(s.IR_ss_over_I0, 4),
            w_txt,
            s.wall_seconds
        );
    }
    if sandwich {
        txt.push_str(&sandwich_table(runs));
    }
    (csv, txt)
}

/// `sandslug compare`: the case run with each model into `out/<model>/`; the DEM run stops
/// when `interrupt` is raised and reports its progress to `observer`.
pub fn compare(
    path: &Path,
    out: Option<PathBuf>,
    sets: &[String],
    interrupt: &Interrupt,
    observer: &mut dyn Observer,
) -> Result<()> {
    let loaded = load_case(path, sets)?;
    let out = out.unwrap_or_else(|| {
        PathBuf::from("out").join(format!(
            "{}-compare",
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or("case".into())
        ))
    });
    // Every variant is checked before anything is written. No closed form covers a sandwich
    // target, so a sandwich is compared between DEM and the foam FE only.
    let sandwich = matches!(loaded.case.target, case::spec::TargetSpec::Sandwich(_));
    let models: Vec<ModelKind> = ModelKind::ALL
        .into_iter()
        .filter(|m| !(sandwich && *m == ModelKind::FoamAnalytic))
        .collect();
    let mut variants = vec![];
    for m in models {
        let l = with_model(&loaded, m)?;
        preflight(&l)?;
        variants.push((m, l));
    }
    std::fs::create_dir_all(&out)
        .with_context(|| format!("cannot create the output folder {}", out.display()))?;
    let opts = RunOptions {
        foam_overlay: false,
        resume: false,
        interrupt: interrupt.clone(),
        ..RunOptions::default()
    };
    let mut runs = vec![];
    for (m, l) in &variants {
        println!("== {} ==", m.name());
        let r = execute_with(l, &out.join(m.name()), &opts, observer)?;
        runs.push((*m, r));
    }
    let c = &variants[0].1.case;
    let (csv, txt) = table(c, &runs);
    write_atomic(&out.join("compare.csv"), csv.as_bytes())?;
    let curves: Vec<Curve> = runs
        .iter()
        .map(|(m, r)| Curve {
            model: *m,
            rows: &r.rows,
        })
        .collect();
    let fig = figures::compare_figure(c, &curves)?;
    write_atomic(&out.join(&fig.file), &fig.png)?;
    println!();
    println!("{}", figures::caption(c));
    if let Some(p) = runs[0].1.summary.p_bar_ss_eq15 {
        println!("Eq. 15: p̄_ss = {p:.4}");
    }
    print!("{txt}");
    let names: Vec<&str> = runs.iter().map(|(m, _)| m.name()).collect();
    println!(
        "wrote {0}/compare.csv, {0}/compare.png and {0}/{{{1}}}/",
        out.display(),
        names.join(",")
    );
    if sandwich {
        println!("(no closed form covers a sandwich target: foam-analytic is not run)");
    }
    Ok(())
}
