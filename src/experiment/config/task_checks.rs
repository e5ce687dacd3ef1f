//! The checks of the task, the behaviour descriptor and the quality-diversity settings: Kheperax's task with Kheperax's policy only, a descriptor that fits the archive, novelty and QD not both.

use super::schema::{ExperimentConfig, MazeFamilies};
use super::task::{Descriptor, TaskSettings, bounds};
use crate::model::bounds::check_count;
use crate::model::evo::AlgorithmName;

impl ExperimentConfig {
    /// Every problem with the task, the descriptor and the QD settings, naming their keys.
    pub(super) fn task_problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        let kheperax = matches!(self.task, TaskSettings::Kheperax(_));
        if kheperax != self.controller.kind.is_kheperax() {
            out.push(if kheperax {
                format!(
                    "task kind = \"kheperax\" needs Kheperax's policy: controller.kind = \"kheperax-mlp\", not \"{}\"",
                    self.controller.kind.name()
                )
            } else {
                "controller.kind = \"kheperax-mlp\" drives Kheperax's robot only: set [task] kind = \"kheperax\"".to_owned()
            });
        }
        if let TaskSettings::Kheperax(k) = &self.task {
            check_count(
                &mut out,
                "task.episode_steps",
                k.episode_steps,
                bounds::KHEPERAX_EPISODE_STEPS,
            );
            if self.controller.min_hidden_neurons > 0 && !k.hidden_neuron_genes {
                out.push("controller.min_hidden_neurons needs task.hidden_neuron_genes = true (without genes every neuron is on)".to_owned());
            }
            if self.evolution.progress_bonus > 0.0 || self.evolution.generated.is_some() {
                out.push("Kheperax's task takes neither evolution.progress_bonus nor evolution.generated (its fitness is its own, its mazes its six)".to_owned());
            }
            if self.descriptor == Some(Descriptor::WallsAndSignal) {
                out.push("descriptor kind = \"walls_and_signal\" needs the homing task's sensors (Kheperax's robot hears no emitter)".to_owned());
            }
        }
        if let Some(Descriptor::Positions { samples }) = self.descriptor {
            check_count(
                &mut out,
                "descriptor.samples",
                samples,
                bounds::DESCRIPTOR_SAMPLES,
            );
        }
        if let Some(q) = self.qd_params() {
            let key = if self.algorithm == AlgorithmName::Mome {
                "mome"
            } else {
                "map_elites"
            };
            if self.novelty.is_some() {
                out.push(format!(
                    "novelty and {} are alternatives: novelty search scores diversity as an objective, the archive keeps it by cell; drop [novelty]",
                    self.algorithm.label()
                ));
            }
            let mazes = self.evolution.mazes.len()
                + self
                    .evolution
                    .generated
                    .as_ref()
                    .map_or(0, |g| g.total_count());
            out.extend(
                q.archive
                    .problems(&format!("{key}.archive"), self.descriptor().dims(mazes)),
            );
            let objectives = if kheperax {
                if matches!(&self.task, TaskSettings::Kheperax(k) if k.hidden_neuron_genes) {
                    2
                } else {
                    1
                }
            } else {
                2
            };
            if self.algorithm == AlgorithmName::Mome && objectives < 2 {
                out.push("MOME needs two objectives: with Kheperax's task, set task.hidden_neuron_genes = true (the switched-on neurons become the second)".to_owned());
            }
        }
        out
    }
}
