//! The built-in sweeps of `sandslug paper`: the base case of each problem at a scale and the
//! axes of every sweep the figures use (`A_*`, `B_*`, `C_*`).

use super::data::{self, f, fs, s, ss, table};
use super::Sizes;
use crate::sweep::file::{apply_axis_value, Mode, Sweep};

impl Sizes {
    fn foam(&self, elements: i64) -> Vec<(&'static str, toml::Value)> {
        vec![
            ("foam.elements", toml::Value::Integer(elements)),
            ("foam.shock_width_D", f(self.foam_w)),
        ]
    }

    /// Base case of problem A.
    pub fn a_base(&self, end: f64, window: [f64; 2], interval: f64) -> toml::Table {
        let mut pairs = vec![
            ("column.relative_density", f(0.2)),
            ("column.normalised_velocity", f(0.304)),
            ("column.width", f(self.a_width)),
            ("column.height", s("semi-infinite")),
            ("side_walls.friction", f(self.walls_mu)),
            ("run.end_t_bar", f(end)),
            ("run.steady_window_t_bar", toml::Value::Array(fs(&window))),
            ("run.output_interval_t_bar", f(interval)),
        ];
        pairs.extend(self.foam(self.foam_el_a));
        table(&pairs)
    }

    /// Base case of problem B (free target set by the mass-ratio axis).
    pub fn b_base(&self) -> toml::Table {
        let mut pairs = vec![
            ("column.relative_density", f(0.2)),
            ("column.normalised_velocity", f(0.304)),
            ("column.width", f(self.b_width)),
            ("column.areal_mass", f(self.b_ms)),
            ("side_walls.friction", f(self.walls_mu)),
            ("run.end", s("steady")),
            ("run.end_t_hat", f(self.b_end_t_hat)),
            ("run.output_interval_t_bar", f(self.b_interval)),
        ];
        pairs.extend(self.foam(self.foam_el_b));
        table(&pairs)
    }

    /// Base case of problem C with friction μ.
    pub fn c_base(&self, sides: &str) -> toml::Table {
        table(&[
            ("column.relative_density", f(0.4)),
            ("column.normalised_velocity", f(0.304)),
            ("column.sides", s(sides)),
            ("side_walls.friction", f(self.walls_mu)),
            ("run.end_t_hat", f(self.c_end_t_hat)),
            ("run.output_interval_t_bar", f(self.c_interval)),
        ])
    }

    /// A built-in sweep by name.
    pub fn sweep(&self, name: &str) -> Option<Sweep> {
        let models3 = ss(&["dem", "foam-fe", "foam-analytic"]);
        let models2 = ss(&["dem", "foam-fe"]);
        // Problem A's runs for Figs. 7–9 (Fig. 5b has its own end, window and interval).
        let a_main = || self.a_base(self.a_end, self.a_window, self.a_interval);
        // Figs. 7, 8a–c where their runs differ from the pressure runs (Sizes::shock_sweep).
        let a_shock = || self.a_base(self.w_end, self.w_window, self.w_interval);
        // The axes of Figs. 7–9's sweeps: v̄0 pair × e, v̄0 pair × ρ̄, v̄0.
        let e_axes = || {
            vec![
                ("column.normalised_velocity", fs(&self.a_v_pair)),
                ("particles.restitution", fs(&self.a_e)),
            ]
        };
        let rho_axes = || {
            vec![
                ("column.normalised_velocity", fs(&self.a_v_pair)),
                ("column.relative_density", fs(&self.a_rho)),
            ]
        };
        let v_axes = || vec![("column.normalised_velocity", fs(&self.a_v))];
        let sw = match name {
            "A_e_w" => data::sweep(name, a_shock(), Mode::Grid, e_axes()),
            "A_rho_w" => data::sweep(name, a_shock(), Mode::Grid, rho_axes()),
            "A_v_w" => data::sweep(name, a_shock(), Mode::Grid, v_axes()),
            "A_5b" => data::sweep(
                name,
                self.a_base(self.a5_end, self.a5_window, self.a5_interval),
                Mode::Grid,
                vec![("model.kind", models3)],
            ),
            "A_e" => data::sweep(name, a_main(), Mode::Grid, e_axes()),
            "A_mu" => data::sweep(
                name,
                a_main(),
                Mode::Grid,
                vec![("particles.friction", fs(&self.a_mu))],
            ),
            "A_rho" => {
                let mut axes = rho_axes();
                axes.push(("model.kind", models3));
                data::sweep(name, a_main(), Mode::Grid, axes)
            }
            "A_v" => data::sweep(name, a_main(), Mode::Grid, v_axes()),
            "B_M" => data::sweep(
                name,
                self.b_base(),
                Mode::Grid,
                vec![
                    ("column.relative_density", fs(&self.b_rho)),
                    ("target.mass_ratio", fs(&self.b_mbar)),
                    ("model.kind", models2.clone()),
                ],
            ),
            "B_fixed" => data::sweep(
                name,
                self.b_base(),
                Mode::Grid,
                vec![
                    ("column.relative_density", fs(&self.b_rho_fixed)),
                    ("target.mass_ratio", fs(&[f64::INFINITY])),
                    ("model.kind", models2),
                ],
            ),
            "B_v" => data::sweep(
                name,
                self.b_base(),
                Mode::Grid,
                vec![
                    ("column.relative_density", fs(&[0.1, 0.4])),
                    ("target.mass_ratio", fs(&self.b_v_mbar)),
                    ("column.normalised_velocity", fs(&self.b_v)),
                    ("model.kind", models2),
                ],
            ),
            "B_props" => data::sweep(
                name,
                with(self.b_base(), &[("target.mass_ratio", f(4.0))])?,
                Mode::Zip,
                vec![
                    ("column.seed", ints(&[1, 2, 3, 1, 1, 1, 1, 1])),
                    (
                        "particles.restitution",
                        fs(&[0.8, 0.8, 0.8, 0.5, 0.99, 0.8, 0.8, 0.8]),
                    ),
                    (
                        "particles.friction",
                        fs(&[0.7, 0.7, 0.7, 0.7, 0.7, 0.1, 0.7, 0.7]),
                    ),
                    (
                        "particles.thickness",
                        fs(&[1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 0.5e-3, 2e-3]),
                    ),
                ],
            ),
            "C_walls" => {
                let (w, h) = self.c_dims(1.0);
                data::sweep(
                    name,
                    with(
                        self.c_base("walls"),
                        &[("column.width", f(w)), ("column.height", f(h))],
                    )?,
                    Mode::Grid,
                    vec![("particles.friction", fs(&self.c_mu))],
                )
            }
            _ => {
                let mu: f64 = name.strip_prefix("C_open_mu")?.parse().ok()?;
                let dims: Vec<(f64, f64)> = self.c_hw.iter().map(|&r| self.c_dims(r)).collect();
                data::sweep(
                    name,
                    with(self.c_base("open"), &[("particles.friction", f(mu))])?,
                    Mode::Zip,
                    vec![
                        (
                            "column.width",
                            fs(&dims.iter().map(|d| d.0).collect::<Vec<_>>()),
                        ),
                        (
                            "column.height",
                            fs(&dims.iter().map(|d| d.1).collect::<Vec<_>>()),
                        ),
                    ],
                )
            }
        };
        Some(sw)
    }
}

/// A base case with further `(dotted key, value)` pairs applied like axis values (None if one
/// is refused).
fn with(mut base: toml::Table, pairs: &[(&str, toml::Value)]) -> Option<toml::Table> {
    for (k, v) in pairs {
        apply_axis_value(&mut base, k, v).ok()?;
    }
    Some(base)
}

fn ints(xs: &[i64]) -> Vec<toml::Value> {
    xs.iter().map(|&x| toml::Value::Integer(x)).collect()
}
