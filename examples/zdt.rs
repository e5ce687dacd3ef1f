//! Runs PDE or NSGA-II on a ZDT problem and writes the final non-dominated set as a JSON array of `[f1, f2]` pairs.
//!
//! `cargo run --release --example zdt -- --problem zdt1 --evaluations 25000 --seed 1 --out front.json`

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test or a benchmark reports failure

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::Context;
use clap::Parser;
use rf_homing::experiment::config::AlgorithmName;
use rf_homing::model::evo::nsga2::Nsga2Params;
use rf_homing::model::evo::pde::PdeParams;
use rf_homing::model::evo::zdt::{Zdt, ZdtKind};
use rf_homing::model::evo::{AlgorithmConfig, Engine};

/// PDE / NSGA-II on ZDT1, ZDT2 or ZDT3 (30 variables).
#[derive(Parser, Debug)]
struct Args {
    /// Which problem.
    #[arg(long, value_enum, default_value = "zdt1")]
    problem: ZdtKind,
    /// Which optimiser.
    #[arg(long, value_enum, default_value = "pde")]
    algorithm: AlgorithmName,
    /// Evaluation budget: the result is the last generation that fits in it.
    #[arg(long, default_value_t = 25_000)]
    evaluations: u64,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Population (PDE's ZDT default: 100; NSGA-II's: 100).
    #[arg(long, default_value_t = 100)]
    population: usize,
    /// PDE crossover rate.
    #[arg(long, default_value_t = PdeParams::zdt().crossover_rate)]
    crossover: f64,
    /// PDE mutation rate.
    #[arg(long, default_value_t = PdeParams::zdt().mutation_rate)]
    mutation: f64,
    /// PDE children tried per empty slot.
    #[arg(long, default_value_t = PdeParams::zdt().max_child_attempts)]
    attempts: u32,
    /// PDE: draw the DE step afresh for every gene (`false`: once per child).
    #[arg(long, default_value_t = PdeParams::zdt().step_per_gene, action = clap::ArgAction::Set)]
    step_per_gene: bool,
    /// PDE survivor cap (0: half the population).
    #[arg(long, default_value_t = PdeParams::zdt().max_survivors)]
    max_survivors: usize,
    /// Print hypervolume against evaluations, one line per generation, to stderr.
    #[arg(long)]
    trace: bool,
    /// Where to write the JSON front.
    #[arg(long)]
    out: PathBuf,
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let problem = Arc::new(Zdt::new(args.problem));
    let algorithm = match args.algorithm {
        AlgorithmName::Pde => AlgorithmConfig::Pde(PdeParams {
            population: args.population,
            crossover_rate: args.crossover,
            mutation_rate: args.mutation,
            max_child_attempts: args.attempts,
            step_per_gene: args.step_per_gene,
            max_survivors: args.max_survivors,
            ..PdeParams::zdt()
        }),
        AlgorithmName::Nsga2 => AlgorithmConfig::Nsga2(Nsga2Params {
            population: args.population,
            ..Nsga2Params::default()
        }),
        qd @ (AlgorithmName::MapElites | AlgorithmName::Mome) => {
            anyhow::bail!(
                "{} needs a behaviour descriptor, which the ZDT problems have none of",
                qd.label()
            )
        }
    };
    let mut engine = Engine::new(problem, algorithm, args.seed, 0)?;
    let mut last = engine.step()?;
    loop {
        let next = engine.step()?;
        if next.evaluations > args.evaluations {
            break;
        }
        if args.trace {
            eprintln!("{} {:.5}", next.evaluations, next.hypervolume);
        }
        last = next;
    }
    let mut front: Vec<[f64; 2]> = last
        .front
        .iter()
        .map(|m| [m.objectives[0], m.objectives[1]])
        .collect();
    front.sort_by(|a, b| a[0].total_cmp(&b[0]));
    std::fs::write(&args.out, serde_json::to_string(&front)? + "\n")
        .with_context(|| format!("writing {}", args.out.display()))?;
    println!(
        "{:?} {:?} seed {}: {} evaluations, {} generations, {} points, hypervolume (1, 1) = {:.4}",
        args.problem,
        args.algorithm,
        args.seed,
        last.evaluations,
        last.generation,
        front.len(),
        last.hypervolume
    );
    Ok(())
}
