//! Claims P1–P13 (docs/physics.md §7), the checks that bear on them and their verdicts.
//!
//! A check compares measured values (from this invocation's runs, never from the paper) with a
//! stated criterion; the paper's own number, where it gives one, is shown in its own
//! "paper says" column.

use std::fmt::Write as _;

/// Text of a claim (docs/physics.md §7).
pub fn statement(id: &str) -> &'static str {
    match id {
        "P1" => "ρ̄=0.2, v̄0=0.304, fixed target: p̄ falls through an initial transient, then is steady at ≈1.2 for t̄ ≥ 2000",
        "P2" => "p̄_ss ε_D ≈ 1, decreasing slightly with ρ̄ and with v̄0; foam analytic and FE within 5% of the discrete values",
        "P3" => "e and μ have a negligible effect on p̄_ss",
        "P4" => "w decreases as e decreases (≈ 1 D for e ≤ 0.5) and as ρ̄ and v̄0 increase; w is at most ≈ 10 D",
        "P5" => "M̄ = 1: the target ends near 0.5 v0; p̄ ≈ 1.5 at t̂ = 0 for every M̄; p̄ stays ≈ constant for the fixed target and falls with t̂ for a free one",
        "P6" => "Ī_t^ss rises with M̄ and with ρ̄; Eq. 20 fits with e_eff between 0 and 0.35 depending on ρ̄",
        "P7" => "fixed target: Ī_t^ss rises with ρ̄ to ≈ 1.35 at ρ̄ = 0.5",
        "P8" => "small M̄: I_t + I_R ≈ I_0 (no bounce-back); large M̄: I_R ≈ 0 and I_t > I_0",
        "P9" => "t̂_ss follows Eq. 23 closely, including its ρ̄ dependence through ε_D",
        "P10" => "ρ̄ = 0.1: Ī_t^ss independent of v̄0; ρ̄ = 0.4: rises slightly with v̄0 for M̄ ≥ 8",
        "P11" => "e, μ and D/b change Ī_t^ss by less than 1%",
        "P12" => "unconstrained, ρ̄ = 0.4: H/W = 4 gives Ī_t^ss ≈ 1 (no bounce), the constrained limit ≈ 1.2; the transition H/W falls as μ falls; constrained and unconstrained differ by ≤ 30%",
        "P13" => "foam FE: an initial peak, then the steady pressure of Eq. 15; foam FE reproduces Ī_t^ss(M̄, ρ̄, v̄0) and t̂_ss of the discrete runs",
        _ => "",
    }
}

/// One check of a claim.
#[derive(Clone, Debug)]
pub struct Claim {
    /// P1 … P13.
    pub id: &'static str,
    /// Figure it was checked on.
    pub figure: String,
    /// What it rests on: scale, width and side walls of the figure's runs.
    pub basis: String,
    /// What is checked, in words.
    pub check: String,
    /// What the runs gave.
    pub measured: String,
    /// What the paper says (its number or wording), or "—".
    pub paper: String,
    /// The criterion.
    pub tolerance: String,
    /// Where the tolerance comes from: the paper's words or figure, its own model, or measured
    /// scatter.
    pub reason: String,
    /// The run that sets the measured maximum or minimum (`<sweep>/<point folder>` under
    /// `runs/`), or empty when no single run decides.
    pub decided_by: String,
    /// Holds, does not hold, or could not be evaluated (`None`: a run is missing).
    pub holds: Option<bool>,
}

impl Claim {
    /// A check; `holds` None when the inputs were missing.
    pub fn new(
        id: &'static str,
        check: impl Into<String>,
        measured: impl Into<String>,
        paper: impl Into<String>,
        tolerance: impl Into<String>,
        holds: Option<bool>,
    ) -> Claim {
        Claim {
            id,
            figure: String::new(),
            basis: String::new(),
            check: check.into(),
            measured: measured.into(),
            paper: paper.into(),
            tolerance: tolerance.into(),
            reason: String::new(),
            decided_by: String::new(),
            holds,
        }
    }

    /// The same check with the run that sets its maximum or minimum.
    pub fn by(mut self, run: impl Into<String>) -> Claim {
        self.decided_by = run.into();
        self
    }

    /// What the runs gave, with the deciding run where there is one.
    pub fn measured_text(&self) -> String {
        if self.decided_by.is_empty() {
            self.measured.clone()
        } else {
            format!("{} (set by `{}`)", self.measured, self.decided_by)
        }
    }

    /// The same check with the reason for its tolerance.
    pub fn because(mut self, reason: impl Into<String>) -> Claim {
        self.reason = reason.into();
        self
    }

    /// "holds", "does not hold" or "not evaluated".
    pub fn verdict(&self) -> &'static str {
        match self.holds {
            Some(true) => "holds",
            Some(false) => "does not hold",
            None => "not evaluated",
        }
    }
}

/// A number with 3 significant digits (— for NaN).
pub fn g(x: f64) -> String {
    if !x.is_finite() {
        return if x.is_nan() {
            "—".into()
        } else {
            format!("{x}")
        };
    }
    if x == 0.0 {
        return "0".into();
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-3..5).contains(&mag) {
        return format!("{x:.2e}");
    }
    let dec = (2 - mag).max(0) as usize;
    format!("{x:.dec$}")
}

/// A percentage with one decimal.
pub fn pct(x: f64) -> String {
    if x.is_finite() {
        format!("{:+.1}%", 100.0 * x)
    } else {
        "—".into()
    }
}

/// Relative deviation a/b − 1.
pub fn rel(a: f64, b: f64) -> f64 {
    a / b - 1.0
}

/// Least-squares slope of y on x (NaN with fewer than two distinct x).
pub fn slope(pts: &[(f64, f64)]) -> f64 {
    let n = pts.len() as f64;
    if pts.len() < 2 {
        return f64::NAN;
    }
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx == 0.0 {
        f64::NAN
    } else {
        sxy / sxx
    }
}

fn ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
            j += 1;
        }
        let avg = (i + j) as f64 / 2.0 + 1.0;
        for k in i..=j {
            r[idx[k]] = avg;
        }
        i = j + 1;
    }
    r
}

/// Spearman rank correlation of the pairs (NaN with fewer than 3).
pub fn spearman(pts: &[(f64, f64)]) -> f64 {
    if pts.len() < 3 {
        return f64::NAN;
    }
    let rx = ranks(&pts.iter().map(|p| p.0).collect::<Vec<_>>());
    let ry = ranks(&pts.iter().map(|p| p.1).collect::<Vec<_>>());
    let p: Vec<(f64, f64)> = rx.into_iter().zip(ry).collect();
    let n = p.len() as f64;
    let mx = p.iter().map(|q| q.0).sum::<f64>() / n;
    let my = p.iter().map(|q| q.1).sum::<f64>() / n;
    let sxy: f64 = p.iter().map(|q| (q.0 - mx) * (q.1 - my)).sum();
    let sxx: f64 = p.iter().map(|q| (q.0 - mx).powi(2)).sum();
    let syy: f64 = p.iter().map(|q| (q.1 - my).powi(2)).sum();
    sxy / (sxx * syy).sqrt()
}

/// `a ∧ b` over optional verdicts: None if any is None.
pub fn all(v: &[Option<bool>]) -> Option<bool> {
    let mut out = true;
    for x in v {
        out &= (*x)?;
    }
    Some(out)
}

/// Escape a table cell for Markdown.
fn md(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

/// The claims table as Markdown rows (with a header).
pub fn table_md(claims: &[Claim], with_figure: bool) -> String {
    let mut s = String::new();
    if with_figure {
        s.push_str("| claim | figure | runs | check | measured (this run) | paper says | tolerance | why this tolerance | verdict |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    } else {
        s.push_str("| claim | check | measured (this run) | paper says | tolerance | why this tolerance | verdict |\n| --- | --- | --- | --- | --- | --- | --- |\n");
    }
    for c in claims {
        let fig = if with_figure {
            format!(" {} | {} |", md(&c.figure), md(&c.basis))
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "| {} |{fig} {} | {} | {} | {} | {} | **{}** |",
            c.id,
            md(&c.check),
            md(&c.measured_text()),
            md(&c.paper),
            md(&c.tolerance),
            if c.reason.is_empty() {
                "—".to_string()
            } else {
                md(&c.reason)
            },
            c.verdict()
        );
    }
    s
}

/// `claims.md` of one figure.
pub fn claims_md(
    fig: &str,
    title: &str,
    scale: &str,
    caption: &str,
    runs: &[String],
    files: &[String],
    claims: &[Claim],
) -> String {
    let mut s = format!("# Fig. {fig}: {title}\n\nScale: **{scale}**. {caption}\n\n");
    for f in files {
        let _ = writeln!(s, "![{f}]({f})\n");
    }
    s.push_str("Every measured value comes from the runs listed below; the \"paper says\" column is the paper's own statement, for comparison only.\n\n");
    let mut ids: Vec<&str> = claims.iter().map(|c| c.id).collect();
    ids.dedup();
    s.push_str("## Claims this figure bears on (docs/physics.md §7)\n\n");
    for id in &ids {
        let _ = writeln!(s, "- **{id}**: {}", statement(id));
    }
    s.push_str("\n## Checks\n\n");
    s.push_str(&table_md(claims, false));
    s.push_str("\n## Runs\n\n");
    for r in runs {
        let _ = writeln!(s, "- `{r}`");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rank_statistics() {
        assert!((spearman(&[(1.0, 2.0), (2.0, 3.0), (3.0, 10.0)]) - 1.0).abs() < 1e-12);
        assert!((spearman(&[(1.0, 3.0), (2.0, 2.0), (3.0, 1.0)]) + 1.0).abs() < 1e-12);
        assert!((slope(&[(0.0, 1.0), (1.0, 3.0)]) - 2.0).abs() < 1e-12);
        assert_eq!(g(1.23456), "1.23");
        assert_eq!(g(0.0123456), "0.0123");
        assert_eq!(g(123.456), "123");
    }
}
