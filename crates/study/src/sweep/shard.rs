//! Shards: one sweep spread over independent processes (a Slurm array, the tasks of an MPI
//! launch, or jobs started by hand), each running only its share of the points into the shared
//! output folder. Nothing passes between the shards: each computes the same deal from the
//! points alone, and a plain run on the folder afterwards, finding every point finished,
//! writes the tables, fits, figures and claims (the merge).
//!
//! The deal: the points ordered by estimated cost, longest first (ties by index), each given
//! to the shard with the least cost so far (ties to the lowest shard). The largest shard then
//! exceeds the mean by at most the longest single point.

use crate::config::InputError;

/// Shard `index` of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 0 ≤ index < count.
    pub index: usize,
    /// Number of shards, at least 1.
    pub count: usize,
}

/// The scheduler variables `--shard auto` reads, in order: (where it comes from, the index
/// variable, the count variable). A Slurm array's index is its task id less its first id.
const SOURCES: [(&str, &str, &str); 4] = [
    (
        "a Slurm array",
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_COUNT",
    ),
    ("a Slurm step", "SLURM_PROCID", "SLURM_NTASKS"),
    ("Open MPI", "OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"),
    ("PMI", "PMI_RANK", "PMI_SIZE"),
];

fn bad(arg: &str, message: String) -> InputError {
    InputError::Set {
        arg: format!("--shard {arg}"),
        message,
    }
}

impl Shard {
    /// `--shard I/N` or `--shard auto`; `env` gives the process's environment (the caller's:
    /// `|k| std::env::var(k).ok()`).
    pub fn parse(arg: &str, env: &dyn Fn(&str) -> Option<String>) -> Result<Shard, InputError> {
        if arg == "auto" {
            return Shard::from_env(env);
        }
        let Some((i, n)) = arg.split_once('/') else {
            return Err(bad(arg, "expected I/N (e.g. 0/4) or auto".into()));
        };
        let num = |s: &str| s.trim().parse::<usize>().ok();
        match (num(i), num(n)) {
            (Some(index), Some(count)) => Shard::new(index, count).map_err(|m| bad(arg, m)),
            _ => Err(bad(arg, "I and N must be whole numbers, as in 0/4".into())),
        }
    }

    fn new(index: usize, count: usize) -> Result<Shard, String> {
        if count == 0 {
            return Err("N must be at least 1".into());
        }
        if index >= count {
            return Err(format!(
                "I = {index} must be below N = {count} (shards 0 … {})",
                count - 1
            ));
        }
        Ok(Shard { index, count })
    }

    /// The shard a scheduler gives this process (see [`SOURCES`]).
    pub fn from_env(env: &dyn Fn(&str) -> Option<String>) -> Result<Shard, InputError> {
        for (what, iv, nv) in SOURCES {
            let (Some(i), Some(n)) = (env(iv), env(nv)) else {
                continue;
            };
            let read = |name: &str, v: &str| {
                v.trim().parse::<usize>().map_err(|_| {
                    bad(
                        "auto",
                        format!("{what}: {name}={v:?} is not a whole number"),
                    )
                })
            };
            let (mut index, count) = (read(iv, &i)?, read(nv, &n)?);
            if iv == "SLURM_ARRAY_TASK_ID" {
                let min = env("SLURM_ARRAY_TASK_MIN").unwrap_or_else(|| "0".into());
                let min = read("SLURM_ARRAY_TASK_MIN", &min)?;
                index = index.checked_sub(min).ok_or_else(|| {
                    bad(
                        "auto",
                        format!(
                            "{what}: SLURM_ARRAY_TASK_ID={i} is below SLURM_ARRAY_TASK_MIN={min}"
                        ),
                    )
                })?;
            }
            return Shard::new(index, count)
                .map_err(|m| bad("auto", format!("{what} gives {iv}={i}, {nv}={n}: {m}")));
        }
        let names: Vec<String> = SOURCES.iter().map(|s| format!("{}/{}", s.1, s.2)).collect();
        Err(bad(
            "auto",
            format!(
                "no scheduler in sight: none of {} is set; give --shard I/N",
                names.join(", ")
            ),
        ))
    }

    /// `I/N`, as the lines and the log name show it.
    pub fn label(&self) -> String {
        format!("{}/{}", self.index, self.count)
    }
}

/// The shard of each point: longest first (ties by index), each to the least loaded shard so
/// far (ties to the lowest).
pub fn deal(costs: &[f64], count: usize) -> Vec<usize> {
    deal_onto(costs, &mut vec![0.0; count.max(1)])
}

/// [`deal`] onto shards that already carry `load` (one entry per shard, updated): `paper`
/// deals its sweeps one after another onto the same loads, so the shards balance over the
/// whole paper, not sweep by sweep.
pub fn deal_onto(costs: &[f64], load: &mut [f64]) -> Vec<usize> {
    let count = load.len().max(1);
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(a.cmp(&b)));
    let mut owner = vec![0; costs.len()];
    for k in order {
        let s = (0..count)
            .min_by(|&a, &b| load[a].total_cmp(&load[b]).then(a.cmp(&b)))
            .unwrap_or(0);
        owner[k] = s;
        load[s] += costs[k].max(0.0);
    }
    owner
}

/// The dry run's table of a deal over `count` shards: points and cost of each shard, and the
/// longest single point (how far the largest shard may exceed the mean).
pub fn plan_md(costs: &[f64], owner: &[usize], count: usize) -> String {
    let mut rows = vec![(0usize, 0.0f64); count.max(1)];
    for (&c, &o) in costs.iter().zip(owner) {
        rows[o].0 += 1;
        rows[o].1 += c;
    }
    let mut s = String::from("| shard | points | DEM discs × steps |\n| --- | --- | --- |\n");
    for (i, (n, c)) in rows.iter().enumerate() {
        s.push_str(&format!("| {i}/{count} | {n} | {c:.2e} |\n"));
    }
    let longest = costs.iter().copied().fold(0.0, f64::max);
    s.push_str(&format!(
        "longest single point: {longest:.2e} discs × steps\n"
    ));
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashMap;

    fn env(vars: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let m: HashMap<String, String> = vars
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        move |k| m.get(k).cloned()
    }

    #[test]
    fn every_point_goes_to_one_shard_and_the_shards_balance() {
        // Costs spread over four decades, as a paper-scale plan's are.
        let costs: Vec<f64> = (0..37)
            .map(|k| 10f64.powf(((k * 7919) % 97) as f64 / 24.0))
            .collect();
        let longest = costs.iter().copied().fold(0.0, f64::max);
        for n in 1..=8 {
            let owner = deal(&costs, n);
            assert_eq!(owner.len(), costs.len());
            assert!(owner.iter().all(|&s| s < n));
            let mut load = vec![0.0; n];
            for (k, &s) in owner.iter().enumerate() {
                load[s] += costs[k];
            }
            let mean = costs.iter().sum::<f64>() / n as f64;
            let max = load.iter().copied().fold(0.0, f64::max);
            assert!(max <= mean + longest, "N = {n}: {max} > {mean} + {longest}");
            // Every shard computes the same deal.
            assert_eq!(owner, deal(&costs, n));
        }
    }

    #[test]
    fn explicit_shards_and_their_errors() {
        let none = env(&[]);
        assert_eq!(
            Shard::parse("1/3", &none).unwrap(),
            Shard { index: 1, count: 3 }
        );
        for (arg, says) in [
            ("3/3", "must be below N = 3"),
            ("0/0", "N must be at least 1"),
            ("a/2", "whole numbers"),
            ("2", "expected I/N"),
        ] {
            let e = Shard::parse(arg, &none).unwrap_err().to_string();
            assert!(e.contains(says) && e.contains(arg), "{arg}: {e}");
        }
    }

    #[test]
    fn auto_reads_each_scheduler_in_order() {
        let cases: [(&[(&str, &str)], Shard); 5] = [
            (
                &[
                    ("SLURM_ARRAY_TASK_ID", "12"),
                    ("SLURM_ARRAY_TASK_MIN", "10"),
                    ("SLURM_ARRAY_TASK_COUNT", "4"),
                    ("SLURM_PROCID", "0"),
                    ("SLURM_NTASKS", "1"),
                ],
                Shard { index: 2, count: 4 },
            ),
            (
                &[("SLURM_PROCID", "3"), ("SLURM_NTASKS", "8")],
                Shard { index: 3, count: 8 },
            ),
            (
                &[("OMPI_COMM_WORLD_RANK", "1"), ("OMPI_COMM_WORLD_SIZE", "2")],
                Shard { index: 1, count: 2 },
            ),
            (
                &[("PMI_RANK", "0"), ("PMI_SIZE", "5")],
                Shard { index: 0, count: 5 },
            ),
            // A Slurm array wins over the MPI variables of a step inside it.
            (
                &[
                    ("SLURM_ARRAY_TASK_ID", "0"),
                    ("SLURM_ARRAY_TASK_COUNT", "2"),
                    ("PMI_RANK", "1"),
                    ("PMI_SIZE", "3"),
                ],
                Shard { index: 0, count: 2 },
            ),
        ];
        for (vars, want) in cases {
            assert_eq!(Shard::parse("auto", &env(vars)).unwrap(), want, "{vars:?}");
        }
        for (vars, says) in [
            (&[][..], "no scheduler in sight"),
            (
                &[("OMPI_COMM_WORLD_RANK", "2"), ("OMPI_COMM_WORLD_SIZE", "2")][..],
                "OMPI_COMM_WORLD_RANK=2",
            ),
            (
                &[("PMI_RANK", "x"), ("PMI_SIZE", "2")][..],
                "PMI_RANK=\"x\" is not a whole number",
            ),
            (
                &[("SLURM_NTASKS", "0"), ("SLURM_PROCID", "0")][..],
                "N must be at least 1",
            ),
            (
                &[
                    ("SLURM_ARRAY_TASK_ID", "1"),
                    ("SLURM_ARRAY_TASK_MIN", "4"),
                    ("SLURM_ARRAY_TASK_COUNT", "2"),
                ][..],
                "below SLURM_ARRAY_TASK_MIN=4",
            ),
        ] {
            let e = Shard::parse("auto", &env(vars)).unwrap_err().to_string();
            assert!(e.contains(says), "{vars:?}: {e}");
        }
    }
}
