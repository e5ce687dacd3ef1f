//! The Rerun logger: turns the experiment's events into one recording (maze geometry, Pareto fronts, trajectories, metrics, quality-diversity archives, robustness), saved to `.rrd` or streamed to a viewer.
//!
//! Frames: Rerun's 2-D views draw y downwards, so every 2-D position is logged in the *view
//! frame* `(x_view, y_view) = (x, −y)` of the maze frame (metres) or of the Pareto plane
//! `(hidden neurons, F1)`; labels carry the true values. The entity layout is in ARCHITECTURE.md.

use std::path::Path;

use rerun::{Color, RecordingStream};

use crate::experiment::generation::GenerationRecord;
use crate::experiment::mazes::NamedMaze;
use crate::experiment::records::{FrontController, Score};
use crate::experiment::robustness::{RobustnessResults, TrialOutcome};
use crate::experiment::runner::{Event, Outcome, ValidatedFront};
use crate::model::evo::archive::ArchiveReport;
use crate::model::maze::Maze;
use crate::model::sim::Pose2;
use crate::output::qd_figures::archive_pixels;
use crate::output::style::{outcome_color, run_color};

/// The recording's application id.
pub const APPLICATION_ID: &str = "rf-homing";
/// The timeline of generations.
pub const GENERATION_TIMELINE: &str = "generation";

/// How a maze part's outline is drawn in the maze views.
struct Outline {
    /// Its colour.
    color: [u8; 3],
    /// Its line's radius, metres.
    radius_m: f32,
}

/// The walls' outline.
const WALL_OUTLINE: Outline = Outline {
    color: [90, 90, 90],
    radius_m: 0.005,
};

/// The obstacles' outline.
const OBSTACLE_OUTLINE: Outline = Outline {
    color: [120, 72, 40],
    radius_m: 0.004,
};

/// Where the recording goes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Destination {
    /// An `.rrd` file.
    Save(std::path::PathBuf),
    /// Spawn (or reuse) a local viewer.
    Spawn,
    /// Connect to a viewer's gRPC proxy (`None`: the default local one).
    Connect(Option<String>),
}

/// The logger: one recording fed by the experiment's events.
pub struct RerunLogger {
    rec: RecordingStream,
}

fn view(x: f64, y: f64) -> [f32; 2] {
    [x as f32, -y as f32]
}

/// A score in the Pareto plane's view frame: (hidden neurons, −F1).
fn pareto_view(score: &Score) -> [f32; 2] {
    view(score.hidden_neurons as f64, score.f1)
}

/// A front controller's label: which it is and its score.
fn controller_label(c: &FrontController) -> String {
    let kind = c.network.kind();
    format!(
        "{}: F1 {:.1}, {} hidden{}{}",
        c.key,
        c.score.f1,
        c.score.hidden_neurons,
        match (kind.is_feed_forward(), c.network.has_direct_links()) {
            (true, _) => String::new(),
            (false, false) => format!(" ({})", kind.name()),
            (false, true) => format!(" ({}, direct links)", kind.name()),
        },
        c.validation.map_or_else(String::new, |v| format!(
            ", validation {:.0} % (F1 {:.1})",
            v.success_pct, v.f1
        ))
    )
}

fn rgb([r, g, b]: [u8; 3]) -> Color {
    Color::from_rgb(r, g, b)
}

fn strip(path: &[Pose2]) -> Vec<[f32; 2]> {
    path.iter().map(|p| view(p.x_m, p.y_m)).collect()
}

impl RerunLogger {
    /// Opens the recording, with a recording id when given (an experiment's identity: the
    /// recordings of its shards, or of a run and its resumption, then open as one). For
    /// `Spawn` and `Connect` a missing viewer is the caller's warning.
    ///
    /// # Errors
    /// When the file cannot be created or the viewer not reached.
    pub fn new(destination: &Destination, recording_id: Option<&str>) -> anyhow::Result<Self> {
        let mut builder = rerun::RecordingStreamBuilder::new(APPLICATION_ID);
        if let Some(id) = recording_id {
            builder = builder.recording_id(id.to_owned());
        }
        let rec = match destination {
            Destination::Save(path) => builder.save(path)?,
            Destination::Spawn => builder.spawn()?,
            Destination::Connect(None) => builder.connect_grpc()?,
            Destination::Connect(Some(url)) => builder.connect_grpc_opts(url.clone())?,
        };
        Ok(Self { rec })
    }

    /// Logs the static geometry of every maze under `maze/<stem>/`.
    ///
    /// # Errors
    /// Rerun's logging errors.
    pub fn log_mazes(&self, mazes: &[NamedMaze]) -> anyhow::Result<()> {
        for m in mazes {
            self.log_maze(&m.stem, &m.maze)?;
        }
        Ok(())
    }

    fn log_maze(&self, stem: &str, maze: &Maze) -> anyhow::Result<()> {
        let base = format!("maze/{stem}");
        let (w, h) = (maze.arena.width_m, maze.arena.height_m);
        let walls = vec![
            view(0.0, 0.0),
            view(w, 0.0),
            view(w, h),
            view(0.0, h),
            view(0.0, 0.0),
        ];
        // The boundary, then each wall of no thickness.
        let strips = std::iter::once(walls).chain(
            maze.walls
                .iter()
                .map(|w| vec![view(w.from_m[0], w.from_m[1]), view(w.to_m[0], w.to_m[1])]),
        );
        self.log_outlines(&format!("{base}/walls"), strips, WALL_OUTLINE)?;
        if !maze.obstacles.is_empty() {
            let polys: Vec<Vec<[f32; 2]>> = maze
                .obstacles
                .iter()
                .map(|o| {
                    let c = o.corners_m();
                    let mut p: Vec<[f32; 2]> = c.iter().map(|q| view(q[0], q[1])).collect();
                    p.push(view(c[0][0], c[0][1]));
                    p
                })
                .collect();
            self.log_outlines(&format!("{base}/obstacles"), polys, OBSTACLE_OUTLINE)?;
        }
        let e = maze.emitter;
        self.rec.log_static(
            format!("{base}/emitter"),
            &rerun::Points2D::new([view(e.position_m[0], e.position_m[1])])
                .with_radii([0.015])
                .with_colors([Color::from_rgb(220, 40, 40)])
                .with_labels(["emitter"]),
        )?;
        self.rec.log_static(
            format!("{base}/emitter_range"),
            &rerun::Ellipses2D::from_centers_and_half_sizes(
                [view(e.position_m[0], e.position_m[1])],
                [[e.range_m as f32, e.range_m as f32]],
            )
            .with_colors([Color::from_rgb(220, 40, 40)]),
        )?;
        let s = maze.robot_start;
        let heading = s.heading_deg.to_radians();
        let arrow_m = 0.08;
        self.rec.log_static(
            format!("{base}/start"),
            &rerun::Arrows2D::from_vectors([[
                (arrow_m * heading.cos()) as f32,
                -(arrow_m * heading.sin()) as f32,
            ]])
            .with_origins([view(s.position_m[0], s.position_m[1])])
            .with_colors([Color::from_rgb(30, 30, 200)])
            .with_labels(["start"]),
        )?;
        Ok(())
    }

    /// Closed or open outlines of a maze's parts (metres, the view's frame), static.
    fn log_outlines(
        &self,
        path: &str,
        strips: impl IntoIterator<Item = Vec<[f32; 2]>>,
        outline: Outline,
    ) -> anyhow::Result<()> {
        let [r, g, b] = outline.color;
        self.rec.log_static(
            path,
            &rerun::LineStrips2D::new(strips)
                .with_colors([Color::from_rgb(r, g, b)])
                .with_radii([outline.radius_m]),
        )?;
        Ok(())
    }

    /// Logs one event.
    ///
    /// # Errors
    /// Rerun's logging errors.
    pub fn log_event(&self, event: &Event, evolution_maze: &str) -> anyhow::Result<()> {
        match event {
            Event::Generation(record) => self.log_generation(record, evolution_maze),
            Event::Robustness(results) => self.log_robustness(results),
            Event::Validated(v) => self.log_validated(v),
            Event::RunStarted { .. } | Event::RunFinished { .. } => Ok(()),
        }
    }

    /// A run's front chosen on the validation mazes, at its last generation, beside the
    /// training front (at their evolved F1; the labels give validation success).
    fn log_validated(&self, v: &ValidatedFront) -> anyhow::Result<()> {
        let rec = &self.rec;
        let run = v.run;
        rec.set_time_sequence(GENERATION_TIMELINE, v.generation as i64);
        self.log_front(
            &format!("pareto/run_{run}/validated_front"),
            run,
            &v.front,
            0.2,
        )?;
        let best = v
            .front
            .iter()
            .filter_map(|c| c.validation.map(|s| s.success_pct))
            .fold(0.0, f64::max);
        rec.log(
            format!("metrics/validated_success_pct/run_{run}"),
            &rerun::Scalars::single(best),
        )?;
        Ok(())
    }

    /// A front as points in the Pareto plane, in its run's colour; returns their labels.
    fn log_front(
        &self,
        entity: &str,
        run: usize,
        front: &[FrontController],
        radius: f32,
    ) -> anyhow::Result<Vec<String>> {
        let [r, g, b] = run_color(run);
        let points: Vec<[f32; 2]> = front.iter().map(|c| pareto_view(&c.score)).collect();
        let labels: Vec<String> = front.iter().map(controller_label).collect();
        self.rec.log(
            entity,
            &rerun::Points2D::new(points)
                .with_radii([radius])
                .with_colors([Color::from_rgb(r, g, b)])
                .with_labels(labels.clone()),
        )?;
        Ok(labels)
    }

    fn log_generation(
        &self,
        record: &GenerationRecord,
        evolution_maze: &str,
    ) -> anyhow::Result<()> {
        let rec = &self.rec;
        let run = record.run;
        rec.set_time_sequence(GENERATION_TIMELINE, record.generation as i64);
        let [r, g, b] = run_color(run);
        let pop: Vec<[f32; 2]> = record
            .population
            .iter()
            .map(|i| pareto_view(&i.score))
            .collect();
        let pop_labels: Vec<String> = record
            .population
            .iter()
            .map(|i| format!("id {}", i.id))
            .collect();
        rec.log(
            format!("pareto/run_{run}/population"),
            &rerun::Points2D::new(pop)
                .with_radii([0.08])
                .with_colors([Color::from_unmultiplied_rgba(r, g, b, 90)])
                .with_labels(pop_labels),
        )?;
        let labels =
            self.log_front(&format!("pareto/run_{run}/front"), run, &record.front, 0.15)?;
        let strips: Vec<Vec<[f32; 2]>> = record
            .front
            .iter()
            .filter_map(|c| c.episodes.episodes.first().map(|e| strip(&e.trajectory)))
            .collect();
        rec.log(
            format!("trajectories/{evolution_maze}/run_{run}"),
            &rerun::LineStrips2D::new(strips)
                .with_colors([Color::from_rgb(r, g, b)])
                .with_radii([0.002])
                .with_labels(labels),
        )?;
        for (name, v) in [
            ("best_f1", record.best_f1()),
            ("front_size", record.front.len() as f64),
            ("hypervolume", record.hypervolume),
            ("evaluations", record.evaluations as f64),
        ] {
            rec.log(
                format!("metrics/{name}/run_{run}"),
                &rerun::Scalars::single(v),
            )?;
        }
        if let Some(archive) = &record.archive {
            self.log_archive(run, &archive.report)?;
        }
        Ok(())
    }

    /// A quality-diversity archive at this generation: its metrics as scalars and, for a 2-D
    /// grid, the grid as an image (a pixel per cell, coloured by its value as in the report).
    fn log_archive(&self, run: usize, report: &ArchiveReport) -> anyhow::Result<()> {
        let m = &report.metrics;
        let scalars = [
            ("coverage_pct", Some(m.coverage_pct)),
            ("qd_score", Some(m.qd_score)),
            ("max_fitness", Some(m.max_fitness)),
            ("moqd_score", m.moqd_score),
            ("global_hypervolume", m.global_hypervolume),
        ];
        for (name, v) in scalars {
            if let Some(v) = v {
                self.rec.log(
                    format!("metrics/{name}/run_{run}"),
                    &rerun::Scalars::single(v),
                )?;
            }
        }
        if let Some((resolution, rgba)) = archive_pixels(report) {
            self.rec.log(
                format!("archive/run_{run}"),
                &rerun::Image::from_rgba32(rgba, resolution),
            )?;
        }
        Ok(())
    }

    fn log_robustness(&self, results: &RobustnessResults) -> anyhow::Result<()> {
        let rec = &self.rec;
        rec.disable_timeline(GENERATION_TIMELINE);
        for summary in &results.per_maze {
            let of: Vec<_> = results
                .trials
                .iter()
                .filter(|t| t.maze == summary.maze)
                .collect();
            // Within the limit; only within 3× the limit; not at all.
            let kinds = [
                (
                    TrialOutcome::Success,
                    "success",
                    rgb(outcome_color(TrialOutcome::Success)),
                ),
                (
                    TrialOutcome::LateSuccess,
                    "late_success",
                    rgb(outcome_color(TrialOutcome::LateSuccess)),
                ),
                (TrialOutcome::Failure, "failure", {
                    let [r, g, b] = outcome_color(TrialOutcome::Failure);
                    // Faint, so that the successes drawn over them show.
                    Color::from_unmultiplied_rgba(r, g, b, 140)
                }),
            ];
            for (kind, name, color) in kinds {
                let chosen: Vec<_> = of.iter().filter(|t| t.outcome() == kind).collect();
                let strips: Vec<Vec<[f32; 2]>> =
                    chosen.iter().map(|t| strip(&t.trajectory)).collect();
                let labels: Vec<String> = chosen
                    .iter()
                    .map(|t| {
                        format!(
                            "{} trial {}: {}",
                            t.controller,
                            t.trial,
                            t.extended_time_secs
                                .map_or("not reached".into(), |s| format!("{s:.1} s"))
                        )
                    })
                    .collect();
                rec.log_static(
                    format!("robustness/{}/{name}", summary.maze),
                    &rerun::LineStrips2D::new(strips)
                        .with_colors([color])
                        .with_radii([0.002])
                        .with_labels(labels),
                )?;
            }
        }
        let rates: Vec<f64> = results.per_maze.iter().map(|m| m.success_rate).collect();
        rec.log_static("robustness/success_rate", &rerun::BarChart::new(rates))?;
        rec.log_static(
            "robustness/table",
            &rerun::TextDocument::from_markdown(crate::output::report::robustness_markdown(
                results,
            )),
        )?;
        Ok(())
    }

    /// Logs the global front at the end of the experiment.
    ///
    /// # Errors
    /// Rerun's logging errors.
    pub fn log_outcome(&self, outcome: &Outcome) -> anyhow::Result<()> {
        let front = &outcome.global_front;
        self.rec.log_static(
            "pareto/global",
            &rerun::Points2D::new(front.iter().map(|c| pareto_view(&c.score)))
                .with_radii([0.22])
                .with_colors([Color::from_rgb(0, 0, 0)])
                .with_labels(front.iter().map(controller_label)),
        )?;
        Ok(())
    }

    /// Flushes everything and closes the recording (an `.rrd` gets its footer); it is closed
    /// even when the flush fails.
    ///
    /// # Errors
    /// The flush's error, for the caller's warning.
    pub fn finish(self) -> anyhow::Result<()> {
        let flushed = self.rec.flush_blocking();
        self.rec.disconnect();
        flushed.map_err(|e| anyhow::anyhow!("flushing the recording failed: {e}"))
    }
}

/// Checks that a path can take an `.rrd` before anything starts (and before any results
/// folder is cleared): its folder exists, and it names no folder, FIFO or device (opening a
/// FIFO for writing blocks until a reader comes).
///
/// # Errors
/// What is wrong with the path, naming it and the flag.
pub fn check_save_path(path: &Path) -> anyhow::Result<()> {
    let bad = |problem: String| anyhow::anyhow!("--rerun-save '{}': {problem}", path.display());
    if let Some(parent) = path.parent()
        && !parent.as_os_str().is_empty()
        && !parent.is_dir()
    {
        return Err(bad(format!(
            "the folder '{}' does not exist",
            parent.display()
        )));
    }
    if path.file_name().is_none() {
        return Err(bad("it names no file".to_owned()));
    }
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(bad(
            "it is a folder; name the recording's file (run.rrd)".to_owned()
        )),
        Ok(m) if !m.is_file() => Err(bad(
            "it is not a regular file (a FIFO or a device); a recording is saved to a file"
                .to_owned(),
        )),
        _ => Ok(()),
    }
}
