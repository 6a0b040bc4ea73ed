//! `DIR/report.html`: the summary in the paper's symbols, the figures, the snapshots and the
//! resolved case (via `viz::report_html`).

use case::spec::{Case, Height};
use case::Summary;
use viz::{FigureRef, Report, SummaryRow};

/// Most snapshot pictures shown in a report (the rest are in `snapshots/`).
const MAX_REPORT_SNAPSHOTS: usize = 8;

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}"))
        .unwrap_or_else(|| "—".into())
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
                "momentum transferred to the target, I_t^ss/I₀",
                opt(s.It_ss_over_I0, 4),
                "–",
            ),
            row(
                "t̂_ss",
                "time to steady state, t_ss v₀/H (I_t within 1% of its final value)",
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
                "bounced-back sand, Ī_t^ss + Ī_R^ss − 1",
                opt(s.Ib_ss_over_I0, 4),
                "–",
            ),
            row(
                "I₀",
                "initial areal momentum M_s v₀",
                opt(s.I0, 4),
                "N·s/m²",
            ),
            row("M_s", "areal mass of the column", opt(s.Ms, 4), "kg/m²"),
        ]);
    }
    if s.Mt.is_some() {
        rows.extend([
            row(
                "M̄",
                "mass ratio M_t/M_s (Eq. 19b)",
                opt(s.mass_ratio, 4),
                "–",
            ),
            row("M_t", "areal mass of the target", opt(s.Mt, 4), "kg/m²"),
            row(
                "v_t/v₀",
                "final target velocity over v₀",
                format!("{:.4}", s.target_final_velocity_over_v0),
                "–",
            ),
        ]);
    }
    rows.push(row(
        "w/D",
        "steady shock width (−0.85 to −0.15 crossings of ⟨v₂⟩/v₀)",
        opt(s.shock_width_over_D, 2),
        "–",
    ));
    rows.push(row(
        "wall",
        "wall-clock time of the run",
        format!("{:.2}", s.wall_seconds),
        "s",
    ));
    rows
}

/// The report page. `figures` are (file, caption) relative to the run folder; `snapshots`
/// (t̄, file) likewise.
pub fn report(
    c: &Case,
    s: &Summary,
    caption: &str,
    figures: &[(String, String)],
    snapshots: &[(f64, String)],
    case_text: &str,
) -> String {
    let mut figs: Vec<FigureRef> = figures
        .iter()
        .map(|(file, caption)| FigureRef {
            file: file.clone(),
            caption: caption.clone(),
        })
        .collect();
    let n = snapshots.len();
    let pick: Vec<usize> = if n <= MAX_REPORT_SNAPSHOTS {
        (0..n).collect()
    } else {
        (0..MAX_REPORT_SNAPSHOTS)
            .map(|k| k * (n - 1) / (MAX_REPORT_SNAPSHOTS - 1))
            .collect()
    };
    for k in pick {
        let (t_bar, file) = &snapshots[k];
        figs.push(FigureRef {
            file: file.clone(),
            caption: format!("Particles at t̄ = {t_bar:.1}, coloured by |v₂|/v₀."),
        });
    }
    let mut notes = vec![caption.to_string()];
    if n > MAX_REPORT_SNAPSHOTS {
        notes.push(format!(
            "{MAX_REPORT_SNAPSHOTS} of {n} snapshots are shown; all are in snapshots/ \
             (PNG, .vtu listed by snapshots.pvd, LAMMPS dumps)."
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
