//! The homing task as an optimisation problem: a genome becomes an ANN controller, an episode in the maze scores it (F1, maximised) and its switched-on hidden neurons count (F2, minimised).

use std::sync::Arc;

use super::config::{
    Aggregate, Descriptor, Experiment, KheperaxSettings, ProgressMeasure, TaskSettings,
    position_descriptor,
};
use super::mazes::NamedMaze;
use super::records::{HomingArtifact, Objective, Objectives, Score};
use crate::model::ann::{MAX_HIDDEN, NUM_OUTPUTS};
use crate::model::brain::{Brain, BrainController, BrainShapeError, NetworkKind};
use crate::model::evo::novelty::NoveltySettings;
use crate::model::evo::{Evaluation, EvaluationError, Genome, Problem, Sense};
use crate::model::kheperax::{KheperaxWorld, Pose32};
use crate::model::maze::Maze;
use crate::model::maze::geodesic::DistanceField;
use crate::model::rng::SimRng;
use crate::model::robot::{NoiseConfig, RobotModel};
use crate::model::sim::{EpisodeOutcome, Pose2, run_episode};

/// Real genes are clamped to ±this (our choice: wide enough for the sigmoids to saturate,
/// and the range NSGA-II draws its initial weights from).
pub const WEIGHT_LIMIT: f64 = 5.0;

/// The homing problem: one or more mazes (the paper: one, the arena), one episode in each.
#[derive(Clone, Debug)]
pub struct HomingTask {
    /// Where the robot is evaluated.
    pub mazes: Vec<Arc<Maze>>,
    /// The robot.
    pub model: RobotModel,
    /// Trajectory down-sampling, control steps per kept pose.
    pub trajectory_stride_steps: usize,
    /// How several episodes' F1 combine.
    pub aggregate: Aggregate,
    /// Episodes per maze in each evaluation (`evolution.episodes_per_maze`; the paper: 1).
    pub episodes_per_maze: usize,
    /// The optional progress bonus (`None`: the paper's F1).
    pub progress: Option<ProgressShaping>,
    /// The objectives, in the engine's order.
    pub objectives: Objectives,
    /// The kind of network a genome encodes.
    pub kind: NetworkKind,
    /// Its genomes end with direct input → output links (`controller.direct_links`).
    pub direct_links: bool,
    /// The fewest switched-on hidden neurons a genome may have (`controller.min_hidden_neurons`).
    pub min_hidden_neurons: usize,
    /// Novelty search's settings, when novelty is a third objective.
    pub novelty: Option<NoveltySettings>,
    /// Each maze's size, to put behaviours of every maze on one scale.
    pub arena_m: Vec<[f64; 2]>,
    /// What describes a behaviour (novelty's and the QD archive's).
    pub descriptor: Descriptor,
    /// Kheperax's robot and episode instead of the Khepera's (`task.kind = "kheperax"`).
    pub kheperax: Option<KheperaxTask>,
}

/// Kheperax's task in the workbench's mazes: its robot's world in each, and its episode.
#[derive(Clone, Debug)]
pub struct KheperaxTask {
    /// One per maze, in the task's order.
    pub worlds: Vec<Arc<KheperaxWorld>>,
    /// Its episode.
    pub settings: KheperaxSettings,
}

/// Kheperax's policy parameters are kept within ±this: far beyond any its example's
/// σ = 0.2 reaches in 10⁶ evaluations (a walk of 488 steps spreads about 4.4), so that PDE's
/// and NSGA-II's bounded operators can run on it and MAP-Elites never meets the bound.
pub const KHEPERAX_PARAM_LIMIT: f64 = 20.0;

/// The progress bonus: each episode scores F1 + `weight` × the share of the shortest way to
/// the emitter it covered (see `evolution.progress_bonus` in the config).
#[derive(Clone, Debug)]
pub struct ProgressShaping {
    /// Points for covering the whole way.
    pub weight: f64,
    /// At the end, or averaged over the episode.
    pub measure: ProgressMeasure,
    /// One distance field per maze, in the task's order.
    pub fields: Vec<Arc<DistanceField>>,
}

/// The robot model of an experiment's noise settings: the one place it is built.
pub fn robot_model(noise: NoiseConfig) -> RobotModel {
    RobotModel {
        noise,
        ..RobotModel::default()
    }
}

/// The homing task an experiment evolves on (its named evolution mazes).
pub fn homing_task(experiment: &Experiment) -> HomingTask {
    homing_task_in(experiment, experiment.evolution_mazes.clone())
}

/// The homing task of an experiment's settings, evaluated in `mazes`.
pub fn homing_task_in(experiment: &Experiment, mazes: Vec<NamedMaze>) -> HomingTask {
    let model = robot_model(experiment.config.noise);
    let novelty = experiment.config.novelty;
    let arena_m = mazes
        .iter()
        .map(|m| [m.maze.arena.width_m, m.maze.arena.height_m])
        .collect();
    let kheperax = match &experiment.config.task {
        TaskSettings::Kheperax(settings) => Some(KheperaxTask {
            worlds: mazes
                .iter()
                .map(|m| Arc::new(KheperaxWorld::from_maze(&m.maze)))
                .collect(),
            settings: *settings,
        }),
        TaskSettings::Homing => None,
    };
    let weight = experiment.config.evolution.progress_bonus;
    let progress = (weight > 0.0).then(|| ProgressShaping {
        weight,
        measure: experiment.config.evolution.progress_measure,
        fields: mazes
            .iter()
            .map(|m| Arc::new(DistanceField::new(&m.maze, model.geometry.body_radius_m)))
            .collect(),
    });
    HomingTask {
        mazes: mazes.into_iter().map(|m| m.maze).collect(),
        model,
        trajectory_stride_steps: experiment.config.episode.trajectory_stride_steps,
        aggregate: experiment.config.evolution.aggregate,
        episodes_per_maze: experiment.config.evolution.episodes_per_maze.max(1),
        progress,
        objectives: experiment.config.objectives(),
        kind: experiment.config.controller.kind,
        direct_links: experiment.config.controller.direct_links,
        min_hidden_neurons: experiment.config.controller.min_hidden_neurons,
        novelty,
        arena_m,
        descriptor: experiment.config.descriptor(),
        kheperax,
    }
}

/// The controller a network drives with on a robot of this model, its state fresh.
pub fn ann_controller(network: &Brain, model: &RobotModel) -> BrainController {
    network.controller(model.geometry.wheel_speed_limit_rad_per_s)
}

impl HomingTask {
    /// The network a genome encodes.
    ///
    /// # Errors
    /// When the genome does not fit the network's layout.
    pub fn network(&self, genome: &Genome) -> Result<Brain, BrainShapeError> {
        let expected = self.kind.num_reals_with(self.direct_links);
        if genome.reals.len() != expected {
            return Err(BrainShapeError {
                kind: self.kind,
                expected,
                or_with_direct_links: None,
                reals: genome.reals.len(),
                bits: genome.bits.len(),
            });
        }
        Brain::from_genome(self.kind, &genome.reals, &genome.bits)
    }
}

impl Problem for HomingTask {
    type Artifact = HomingArtifact;
    fn num_reals(&self) -> usize {
        self.kind.num_reals_with(self.direct_links)
    }
    fn num_bits(&self) -> usize {
        match &self.kheperax {
            Some(k) if k.settings.hidden_neuron_genes => crate::model::kheperax::NUM_HIDDEN,
            Some(_) => 0,
            None => MAX_HIDDEN,
        }
    }
    fn real_bounds(&self) -> (f64, f64) {
        if self.kheperax.is_some() {
            (-KHEPERAX_PARAM_LIMIT, KHEPERAX_PARAM_LIMIT)
        } else {
            (-WEIGHT_LIMIT, WEIGHT_LIMIT)
        }
    }
    fn senses(&self) -> Vec<Sense> {
        self.objectives.senses()
    }
    fn objective_names(&self) -> Vec<String> {
        self.objectives.labels()
    }
    fn reference_point(&self) -> Vec<f64> {
        self.objectives.reference_point()
    }
    /// Switches on hidden neurons until `min_hidden_neurons` are on: the switched-off ones
    /// whose output weights are largest in magnitude (summed over both outputs; ties to the
    /// lower index), a deterministic rule, so results stay the same for any thread count.
    fn repair(&self, genome: &mut Genome) {
        let on = genome.bits.iter().filter(|&&b| b).count();
        if on >= self.min_hidden_neurons {
            return;
        }
        let Ok(net) = self.network(genome) else {
            return; // the evaluation reports the shape
        };
        let mut off: Vec<(usize, f64)> = (0..genome.bits.len().min(MAX_HIDDEN))
            .filter(|&h| !genome.bits[h])
            .map(|h| {
                let w: f64 = (0..NUM_OUTPUTS).map(|o| net.weight_out(o, h).abs()).sum();
                (h, w)
            })
            .collect();
        off.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        for (h, _) in off.into_iter().take(self.min_hidden_neurons - on) {
            genome.bits[h] = true;
        }
    }
    fn novelty(&self) -> Option<(usize, NoveltySettings)> {
        let index = self.objectives.index_of(Objective::Novelty)?;
        self.novelty.map(|n| (index, n))
    }

    /// The behaviour by the task's descriptor ([`Descriptor`]), every coordinate a fraction:
    /// positions of the maze's size, steps of the episode's.
    fn behaviour(&self, artifact: &HomingArtifact) -> Vec<f64> {
        behaviour(self.descriptor, artifact, &self.arena_m)
    }

    fn behaviour_dims(&self) -> usize {
        self.descriptor.dims(self.mazes.len())
    }

    fn reported_objectives(&self) -> usize {
        // The front and hypervolume stay on the task's own objectives (F1, F2), so runs with
        // novelty compare with others.
        self.objectives
            .as_slice()
            .iter()
            .filter(|&&o| o != Objective::Novelty)
            .count()
    }

    /// Kheperax's policies start as its example draws them; the homing task's networks as
    /// each algorithm draws them.
    fn initial_genome(&self, rng: &mut SimRng) -> Option<Genome> {
        self.kheperax.as_ref().map(|_| Genome {
            reals: crate::model::kheperax::initial_params(rng),
            bits: vec![true; self.num_bits()],
        })
    }

    fn evaluate(
        &self,
        genome: &Genome,
        seed: u64,
    ) -> Result<Evaluation<HomingArtifact>, EvaluationError> {
        let (score, artifact) = self.score(genome, seed)?;
        Ok(Evaluation {
            objectives: self.objectives.values(&score),
            artifact,
        })
    }
}

impl HomingTask {
    /// A genome's score and episodes: one episode per maze and repeat, F1 aggregated over
    /// them (the progress bonus added), F2 its switched-on hidden neurons; with novelty, 0
    /// (the engine measures it against the generation's reference set). What
    /// [`Problem::evaluate`] gives the engine as a vector.
    ///
    /// # Errors
    /// A genome that does not fit the task's network.
    pub fn score(
        &self,
        genome: &Genome,
        seed: u64,
    ) -> Result<(Score, HomingArtifact), EvaluationError> {
        let network = self
            .network(genome)
            .map_err(|e| EvaluationError(e.to_string()))?;
        if let Some(k) = &self.kheperax {
            return kheperax_score(k, &network, self.aggregate, self.trajectory_stride_steps).map(
                |(mut score, artifact)| {
                    score.novelty = self.novelty.map(|_| 0.0);
                    (score, artifact)
                },
            );
        }
        let hidden = network.active_hidden();
        // One episode per maze and repeat; the first repeat keeps the seeds of the paper's
        // single episode.
        let run = |k: usize, maze: &Arc<Maze>, repeat: usize| {
            let s = if repeat == 0 {
                crate::model::rng::derive_seed(seed, &[k as u64])
            } else {
                crate::model::rng::derive_seed(seed, &[k as u64, repeat as u64])
            };
            // A fresh controller per episode: a recurrent one starts from rest each time.
            let mut controller = ann_controller(&network, &self.model);
            run_episode(
                maze,
                &self.model,
                &mut controller,
                s,
                self.trajectory_stride_steps,
            )
        };
        let score_of = |k: usize, e: &EpisodeOutcome| {
            let bonus = self.progress.as_ref().map_or(0.0, |p| {
                p.fields.get(k).map_or(0.0, |f| {
                    let path = e.trajectory.iter().map(|q| [q.x_m, q.y_m]);
                    p.weight
                        * match p.measure {
                            ProgressMeasure::Furthest => f.progress(path),
                            ProgressMeasure::OverTime => f.progress_over_time(path),
                        }
                })
            });
            e.fitness_f1 + bonus
        };
        let mut episodes = Vec::with_capacity(self.mazes.len());
        let mut scores = Vec::with_capacity(self.mazes.len() * self.episodes_per_maze);
        for (k, maze) in self.mazes.iter().enumerate() {
            let first = run(k, maze, 0);
            scores.push(score_of(k, &first));
            for repeat in 1..self.episodes_per_maze {
                scores.push(score_of(k, &run(k, maze, repeat)));
            }
            // The artifact keeps the first episode of each maze (trajectories, behaviour).
            episodes.push(first);
        }
        let f1 = match self.aggregate {
            Aggregate::Mean => scores.iter().sum::<f64>() / scores.len().max(1) as f64,
            Aggregate::Min => scores.iter().copied().fold(f64::INFINITY, f64::min),
        };
        let score = Score {
            f1,
            hidden_neurons: hidden,
            // The engine measures novelty against the generation's reference set.
            novelty: self.novelty.map(|_| 0.0),
        };
        Ok((score, HomingArtifact { episodes }))
    }
}

/// A pose of Kheperax's robot in `world` as the workbench keeps it: in the maze's frame,
/// metres.
pub fn kheperax_pose_m(world: &KheperaxWorld, p: &Pose32) -> Pose2 {
    let [x_m, y_m] = world.to_maze_m(p.x, p.y);
    Pose2 {
        x_m,
        y_m,
        heading_rad: f64::from(p.angle),
    }
}

/// The final-position descriptor of a Kheperax episode in `world` (drawn from a maze of
/// `arena_m` metres) whose last step began at `before_last` — Kheperax's descriptor, the pose
/// before the last step — as [`behaviour`] gives it and the quality-diversity archive takes
/// it: a fraction of the maze's size on each axis, not clipped.
pub fn kheperax_final_position(
    world: &KheperaxWorld,
    arena_m: [f64; 2],
    before_last: &Pose32,
) -> [f64; 2] {
    let p = kheperax_pose_m(world, before_last);
    position_descriptor([p.x_m, p.y_m], arena_m)
}

/// A behaviour by `descriptor` from an evaluation's episodes in mazes of `arena_m` sizes.
pub fn behaviour(
    descriptor: Descriptor,
    artifact: &HomingArtifact,
    arena_m: &[[f64; 2]],
) -> Vec<f64> {
    let at = |p: &Pose2, size: &[f64; 2]| position_descriptor([p.x_m, p.y_m], *size);
    match descriptor {
        Descriptor::FinalPosition => {
            let first = artifact.episodes.first().zip(arena_m.first());
            first
                .and_then(|(e, size)| e.trajectory.last().map(|p| at(p, size).to_vec()))
                .unwrap_or_else(|| vec![0.0, 0.0])
        }
        Descriptor::Positions { samples } => {
            let mut out = Vec::with_capacity(2 * samples * artifact.episodes.len());
            for (e, size) in artifact.episodes.iter().zip(arena_m) {
                let path = &e.trajectory;
                if path.is_empty() {
                    out.extend(std::iter::repeat_n(0.0, 2 * samples));
                    continue;
                }
                for j in 1..=samples {
                    out.extend(at(&path[(j * (path.len() - 1)) / samples], size));
                }
            }
            out
        }
        Descriptor::WallsAndSignal => {
            let (mut near, mut heard, mut steps) = (0u64, 0u64, 0u64);
            for e in &artifact.episodes {
                near += u64::from(e.steps_near_wall);
                heard += u64::from(e.steps_heard);
                steps += u64::from(e.steps);
            }
            let of = |n: u64| n as f64 / steps.max(1) as f64;
            vec![of(near), of(heard)]
        }
    }
}

/// A Kheperax policy's score and episodes in the task's mazes: its fitness (over the mazes by
/// `aggregate`), its switched-on hidden neurons; each episode as the workbench keeps one, its
/// trajectory ending where Kheperax's descriptor is taken (the pose before the last step),
/// one step counted as a second.
fn kheperax_score(
    task: &KheperaxTask,
    network: &Brain,
    aggregate: Aggregate,
    stride: usize,
) -> Result<(Score, HomingArtifact), EvaluationError> {
    let policy = network.kheperax().ok_or_else(|| {
        EvaluationError(format!(
            "a {} network cannot drive Kheperax's robot",
            network.kind().name()
        ))
    })?;
    let s = task.settings;
    let episodes: Vec<EpisodeOutcome> = task
        .worlds
        .iter()
        .map(|w| {
            let out =
                crate::model::kheperax::run_episode(w, policy, s.episode_steps, s.contact, stride);
            let pose = |p: &Pose32| kheperax_pose_m(w, p);
            let mut trajectory: Vec<Pose2> = out.trajectory
                [..out.trajectory.len().saturating_sub(1)]
                .iter()
                .map(pose)
                .collect();
            let end = pose(&out.before_last);
            if trajectory.last() != Some(&end) {
                trajectory.push(end);
            }
            EpisodeOutcome {
                trajectory,
                fitness_f1: f64::from(out.fitness),
                reached_at_secs: None,
                collisions: u32::from(out.first_contact_step.is_some()),
                steps_in_contact: out.blocked_steps,
                steps_near_wall: 0,
                steps_heard: 0,
                steps: s.episode_steps as u32,
                duration_secs: s.episode_steps as f64,
            }
        })
        .collect();
    let fitness = episodes.iter().map(|e| e.fitness_f1);
    let f1 = match aggregate {
        Aggregate::Mean => fitness.sum::<f64>() / episodes.len().max(1) as f64,
        Aggregate::Min => fitness.fold(f64::INFINITY, f64::min),
    };
    Ok((
        Score {
            f1,
            hidden_neurons: network.active_hidden(),
            novelty: None,
        },
        HomingArtifact { episodes },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::config::Overrides;
    use crate::model::ann::NUM_INPUTS;

    #[test]
    fn repair_switches_on_the_neurons_with_the_largest_output_weights() {
        let experiment = Experiment::load(None, &Overrides::default()).expect("paper");
        let mut task = homing_task(&experiment);
        let w_out = |o: usize, h: usize| MAX_HIDDEN * NUM_INPUTS + MAX_HIDDEN + o * MAX_HIDDEN + h;
        let mut reals = vec![0.0; task.num_reals()];
        reals[w_out(0, 7)] = 3.0;
        reals[w_out(1, 4)] = -2.5;
        reals[w_out(0, 4)] = 0.2; // neuron 4: 2.7 in all
        reals[w_out(1, 11)] = 2.6;
        let mut genome = Genome {
            reals,
            bits: vec![false; MAX_HIDDEN],
        };
        let net = task.network(&genome).expect("net");
        assert_eq!((net.weight_out(0, 7), net.weight_out(1, 4)), (3.0, -2.5));

        let paper = genome.clone();
        task.repair(&mut genome);
        assert_eq!(
            genome, paper,
            "the paper's setting leaves genomes as they are"
        );

        task.min_hidden_neurons = 2;
        task.repair(&mut genome);
        let on: Vec<usize> = (0..MAX_HIDDEN).filter(|&h| genome.bits[h]).collect();
        assert_eq!(
            on,
            [4, 7],
            "the two largest |w_out| sums: 3.0 and 2.7, not 2.6"
        );
        assert_eq!(genome.reals, paper.reals, "only bits change");
        // One already on counts; enough on: untouched.
        let mut g = paper.clone();
        g.bits[0] = true;
        task.repair(&mut g);
        assert_eq!(g.bits.iter().filter(|&&b| b).count(), 2);
        assert!(g.bits[0] && g.bits[7]);
        let before = g.clone();
        task.repair(&mut g);
        assert_eq!(g, before);
    }

    #[test]
    fn time_constant_genes_span_the_genes_bounds() {
        assert_eq!(
            crate::model::recurrent::TIME_CONSTANT_GENE_RANGE,
            (-WEIGHT_LIMIT, WEIGHT_LIMIT),
            "a time-constant gene reaches both ends of its range"
        );
    }
}
