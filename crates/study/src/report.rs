//! `DIR/report.html`: the summary in the paper's symbols, the figures, the snapshots and the
//! resolved case (via `viz::report_html`).

use case::spec::{Case, Height};
use case::Summary;
use viz::{FigureRef, Report, SummaryRow};

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| num(x, digits)).unwrap_or_else(|| "—".into())
}

/// `x` to `digits` decimals, without a sign on a value that rounds to zero.
fn num(x: f64, digits: usize) -> String {
    let s = format!("{x:.digits$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

fn row(symbol: &str, description: &str, value: String, unit: &str) -> SummaryRow {
    SummaryRow {
        symbol: symbol.into(),
        description: description.into(),
        value,
        unit: unit.into(),
    }
}

/// The summary table of a run.
pub fn summary_rows(c: &Case, s: &Summary) -> Vec<SummaryRow> {
    let [a, b] = c.file.run.steady_window_t_bar;
    let mut rows = vec![
        row("model", "model run", s.model.clone(), ""),
        row(
            "N",
            if s.model == "dem" {
                "discs"
            } else {
                "finite elements (0: closed form)"
            },
            s.n_particles.to_string(),
            "–",
        ),
        row("steps", "time steps", s.steps.to_string(), "–"),
        row("Δt", "time step", format!("{:.4e}", s.dt), "s"),
        row(
            "t̄_end",
            "end of the run, t v₀/D",
            format!("{:.1}", s.end_t_bar),
            "–",
        ),
        row(
            "v̄₀",
            "normalised impact velocity (Eq. 11)",
            format!("{:.4}", s.v_bar0),
            "–",
        ),
        row(
            "ε_D",
            "densification strain (Eq. 12)",
            format!("{:.4}", s.eps_d),
            "–",
        ),
        row(
            "p̄_ss",
            &format!("steady pressure, mean p̄ over {a} ≤ t̄ ≤ {b}"),
            opt(s.p_bar_ss, 4),
            "–",
        ),
        row(
            "p̄_ss",
            "foam analogue, Eq. 15 with E of Eq. 16",
            opt(s.p_bar_ss_eq15, 4),
            "–",
        ),
    ];
    if let Height::Finite(_) = c.height {
        rows.extend([
            row(
                "Ī_t^ss",
                "momentum transferred to the target at steady state, over I₀",
                opt(s.It_ss_over_I0, 4),
                "–",
            ),
            row(
                "t̂_ss",
                "time to steady state (target momentum within 1% of its final value), t v₀/H",
                opt(s.t_hat_ss, 4),
                "–",
            ),
            row(
                "Ī_R^ss",
                "momentum of sand still moving towards the target, over I₀",
                opt(s.IR_ss_over_I0, 4),
                "–",
            ),
            row(
                "Ī_b^ss",
                "momentum of the bounced-back sand over I₀ (transferred + still incoming − 1)",
                opt(s.Ib_ss_over_I0, 4),
                "–",
            ),
            row(
                "I₀",
                "initial areal momentum of the column, Mₛ v₀",
                opt(s.I0, 4),
                "N·s/m²",
            ),
            row("M_s", "areal mass of the column", opt(s.Ms, 4), "kg/m²"),
        ]);
    }
    if s.Mt.is_some() {
        rows.extend([
            row("M̄", "mass ratio Mₜ/Mₛ (Eq. 19b)", opt(s.mass_ratio, 4), "–"),
            row("M_t", "areal mass of the target", opt(s.Mt, 4), "kg/m²"),
            row(
                "vₜ/v₀",
                "final target velocity over v₀",
                num(s.target_final_velocity_over_v0, 4),
                "–",
            ),
        ]);
    }
    rows.push(row(
        "w/D",
        "steady shock width (−0.85 to −0.15 crossings of ⟨v₂⟩/v₀ averaged in the front's frame, ± standard error)",
        match (s.shock_width_over_D, s.shock_width_se_over_D) {
            (Some(w), Some(se)) => format!("{} ± {}", num(w, 2), num(se, 2)),
            (w, _) => opt(w, 2),
        },
        "–",
    ));
    if s.max_overlap_over_D.is_some() {
        rows.push(row(
            "δ_max/D",
            "largest contact overlap in the run",
            opt(s.max_overlap_over_D, 3),
            "–",
        ));
    }
    rows.push(row(
        "wall",
        "wall-clock time of the run",
        format!("{:.2}", s.wall_seconds),
        "s",
    ));
    rows
}

/// The report page. `figures` are (file, caption) relative to the run folder (the snapshot
/// strip among them); `snapshots` lists the (t̄, file) of every snapshot taken.
pub fn report(
    c: &Case,
    s: &Summary,
    caption: &str,
    figures: &[(String, String)],
    snapshots: &[(f64, String)],
    case_text: &str,
) -> String {
    let figs: Vec<FigureRef> = figures
        .iter()
        .map(|(file, caption)| FigureRef {
            file: file.clone(),
            caption: caption.clone(),
        })
        .collect();
    let mut notes = vec![caption.to_string()];
    if !snapshots.is_empty() {
        let times: Vec<String> = snapshots.iter().map(|(t, _)| format!("{t:.1}")).collect();
        notes.push(format!(
            "{} particle snapshots at t̄ = {}: snapshots/ (PNG, .vtu listed by snapshots.pvd, \
             target .vtp listed by target.pvd, LAMMPS dumps).",
            snapshots.len(),
            times.join(", ")
        ));
    }
    viz::report_html(&Report {
        title: format!("sandslug run: {}", s.model),
        notes,
        summary: summary_rows(c, s),
        figures: figs,
        case_text: case_text.into(),
    })
}
