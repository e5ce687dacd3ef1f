//! The settings of the task and of the quality-diversity algorithms: the task (the paper's homing or Kheperax's maze benchmark, switched with Kheperax's policy, mazes and episode from `kheperax-me.toml`), the behaviour descriptor, the archive (a grid's bins or a CVT's centroids), the batch, iso+line's σs and MOME's front — each bounded as the validation bounds it.

use crate::experiment::config::{
    Descriptor, ExperimentConfig, KheperaxSettings, MazeFamilies, TaskSettings, task_bounds,
};
use crate::frontend::gui::fields::{FieldNotes, bounded};
use crate::frontend::gui::panels::choice_combo;
use crate::model::evo::AlgorithmName;
use crate::model::evo::qd::bounds as qd_bounds;
use crate::model::evo::qd::tessellation::{CVT_ITERATIONS, bounds as cells};
use crate::model::evo::qd::{QdParams, TessellationSpec};
use crate::model::kheperax::Contact;

use super::{bounded_row, hint_row, row};

const HINT_TASK: &str = "homing: the paper's Khepera homing in on the RF emitter (F1, F2); Kheperax: QDax's \
     maze benchmark — its robot (three lasers, two bumpers), its policy (an MLP of 8 hidden \
     neurons), fitness minus the squared wheel moves (switching takes its policy, mazes and \
     episode from kheperax-me.toml)";
const HINT_STEPS: &str =
    "steps of a Kheperax episode (its MAP-Elites example: 250; its own default: 1000)";
const HINT_CONTACT: &str = "Kheperax's own: a robot that touches a wall stays there (parity with Kheperax); \
     sliding: a move into a wall slides along it";
const HINT_GENES: &str = "an on/off gene per hidden neuron, the switched-on ones a second objective (MOME's \
     trade-off between fitness and network size)";
const HINT_DESCRIPTOR: &str = "what describes a behaviour, for the archive's cells (and novelty): the final position, \
     the positions at fixed times, or the shares of steps near a wall and hearing the emitter \
     (homing only)";
const HINT_BATCH: &str = "children made and evaluated each generation (Kheperax's example: 2048)";
const HINT_INITIAL: &str = "random controllers evaluated before the first batch (0: as many as the batch; Kheperax's example: 2048)";
const HINT_ARCHIVE: &str = "how the descriptor space is cut into cells: a regular grid, or the centroids of a \
     centroidal Voronoi tessellation (CVT)";
const HINT_BINS: &str = "cells along each descriptor coordinate (Kheperax's example: 50 × 50)";
const HINT_CENTROIDS: &str = "the CVT's cells";
const HINT_SAMPLES: &str =
    "uniform samples k-means places the centroids on (at least the centroids)";
const HINT_ISO: &str =
    "iso+line variation: the isotropic Gaussian step's σ (Kheperax's example: 0.2)";
const HINT_LINE: &str = "iso+line variation: the σ of the step along the line between two elites (Kheperax's example: 0)";
const HINT_MAX_FRONT: &str =
    "the most elites a MOME cell's front keeps (MOME's paper: 50; QDax's examples: 10)";

/// What an algorithm choice brings with it: MOME on Kheperax's task needs the hidden neurons'
/// genes (its second objective); a QD algorithm keeps diversity by cell, so novelty goes.
pub fn after_algorithm_change(cfg: &mut ExperimentConfig) {
    if cfg.algorithm.is_qd() {
        cfg.novelty = None;
    }
    if cfg.algorithm == AlgorithmName::Mome
        && let TaskSettings::Kheperax(k) = &mut cfg.task
    {
        k.hidden_neuron_genes = true;
    }
    fit_bins(cfg);
}

/// Switches the task: Kheperax's policy, mazes, episode and tests from `kheperax-me.toml`, or
/// the paper's from `paper.toml`; the algorithm and its settings stay.
pub fn switch_task(cfg: &mut ExperimentConfig, kheperax: bool) {
    let from = if kheperax {
        ExperimentConfig::kheperax_me()
    } else {
        ExperimentConfig::paper()
    };
    cfg.task = match from.task {
        TaskSettings::Kheperax(k) => TaskSettings::Kheperax(KheperaxSettings {
            hidden_neuron_genes: cfg.algorithm == AlgorithmName::Mome || k.hidden_neuron_genes,
            ..k
        }),
        TaskSettings::Homing => TaskSettings::Homing,
    };
    cfg.controller = from.controller;
    cfg.evolution.mazes = from.evolution.mazes;
    cfg.evolution.progress_bonus = from.evolution.progress_bonus;
    cfg.evolution.generated = from.evolution.generated;
    cfg.robustness = from.robustness;
    cfg.noise = from.noise;
    cfg.episode = from.episode;
    if kheperax && cfg.descriptor == Some(Descriptor::WallsAndSignal) {
        cfg.descriptor = None;
    }
    fit_bins(cfg);
}

/// The evolution mazes' count, as the descriptor's dimensions count them.
fn descriptor_mazes(cfg: &ExperimentConfig) -> usize {
    cfg.evolution.mazes.len()
        + cfg
            .evolution
            .generated
            .as_ref()
            .map_or(0, |g| g.total_count())
}

/// The most bins along each of `dims` dimensions that keep a grid within its cells' bound.
pub fn most_bins(dims: usize) -> usize {
    let most = (*cells::CELLS.end() as f64)
        .powf(1.0 / dims.max(1) as f64)
        .floor() as usize;
    most.clamp(*cells::GRID_BINS.start(), *cells::GRID_BINS.end())
}

/// Gives each QD table's grid as many bins' entries as the descriptor has dimensions (the
/// first's count, within the bound), so that a descriptor change leaves a grid that fits.
pub fn fit_bins(cfg: &mut ExperimentConfig) {
    let dims = cfg.descriptor().dims(descriptor_mazes(cfg)).max(1);
    for qd in [&mut cfg.map_elites, &mut cfg.mome] {
        if let TessellationSpec::Grid { bins } = &mut qd.archive
            && bins.len() != dims
        {
            let b = bins.first().copied().unwrap_or(10).min(most_bins(dims));
            *bins = vec![b; dims];
        }
    }
}

fn descriptor_label(d: Descriptor) -> &'static str {
    match d {
        Descriptor::FinalPosition => "final position",
        Descriptor::Positions { .. } => "positions",
        Descriptor::WallsAndSignal => "walls and signal",
    }
}

/// A combo box between two options (listed in the order given), labelled `l` and hinted: the
/// option the user chose, when it is not `now`.
fn either_combo(
    ui: &mut egui::Ui,
    id_salt: &str,
    l: egui::Id,
    hint: &str,
    now: bool,
    options: [(bool, &'static str); 2],
) -> Option<bool> {
    let mut chosen = now;
    let name = |v: bool| {
        if v == options[0].0 {
            options[0].1
        } else {
            options[1].1
        }
    };
    let combo = egui::ComboBox::from_id_salt(id_salt);
    choice_combo(ui, combo, &mut chosen, options.map(|(v, _)| v), name)
        .labelled_by(l)
        .on_hover_text(hint);
    (chosen != now).then_some(chosen)
}

/// The task's rows: its kind and, for Kheperax's, its episode.
pub(super) fn task_rows_ui(ui: &mut egui::Ui, cfg: &mut ExperimentConfig, notes: &FieldNotes) {
    hint_row(ui, "task", HINT_TASK, |ui, l, hint| {
        let kheperax = matches!(cfg.task, TaskSettings::Kheperax(_));
        let options = [(false, "homing"), (true, "Kheperax")];
        if let Some(kheperax) = either_combo(ui, "task-kind", l, hint, kheperax, options) {
            switch_task(cfg, kheperax);
        }
    });
    let TaskSettings::Kheperax(k) = &mut cfg.task else {
        return;
    };
    bounded_row(
        ui,
        "episode steps",
        Some(HINT_STEPS),
        &mut k.episode_steps,
        task_bounds::KHEPERAX_EPISODE_STEPS,
        notes,
    );
    hint_row(ui, "contact", HINT_CONTACT, |ui, l, hint| {
        let contacts = [Contact::KheperaxExact, Contact::Sliding];
        let combo = egui::ComboBox::from_id_salt("kheperax-contact");
        choice_combo(ui, combo, &mut k.contact, contacts, contact_label)
            .labelled_by(l)
            .on_hover_text(hint);
    });
    hint_row(ui, "neuron genes", HINT_GENES, |ui, l, hint| {
        ui.checkbox(&mut k.hidden_neuron_genes, "on")
            .labelled_by(l)
            .on_hover_text(hint);
    });
}

fn contact_label(c: Contact) -> &'static str {
    match c {
        Contact::KheperaxExact => "Kheperax's own",
        Contact::Sliding => "sliding",
    }
}

/// The descriptor's row (and its samples, for positions at fixed times).
pub(super) fn descriptor_rows_ui(
    ui: &mut egui::Ui,
    cfg: &mut ExperimentConfig,
    notes: &FieldNotes,
) {
    let homing = cfg.task.is_homing();
    let before = cfg.descriptor();
    hint_row(ui, "descriptor", HINT_DESCRIPTOR, |ui, l, hint| {
        let mut d = before;
        let samples = match before {
            Descriptor::Positions { samples } => samples,
            _ => cfg.novelty.map_or(4, |n| n.samples_per_episode),
        };
        let mut kinds = vec![Descriptor::FinalPosition, Descriptor::Positions { samples }];
        if homing {
            kinds.push(Descriptor::WallsAndSignal);
        }
        let combo = egui::ComboBox::from_id_salt("descriptor");
        choice_combo(ui, combo, &mut d, kinds, descriptor_label)
            .labelled_by(l)
            .on_hover_text(hint);
        if d != before {
            cfg.descriptor = Some(d);
        }
    });
    if let Some(Descriptor::Positions { samples }) = &mut cfg.descriptor {
        bounded_row(
            ui,
            "samples",
            Some("positions per episode in the descriptor (each two coordinates)"),
            samples,
            task_bounds::DESCRIPTOR_SAMPLES,
            notes,
        );
    }
    if cfg.descriptor() != before {
        fit_bins(cfg);
    }
}

/// The QD algorithm's rows: batch, archive, variation's σs and (MOME) its front's size.
pub(super) fn qd_rows_ui(ui: &mut egui::Ui, cfg: &mut ExperimentConfig, notes: &FieldNotes) {
    let dims = cfg.descriptor().dims(descriptor_mazes(cfg)).max(1);
    let mome = cfg.algorithm == AlgorithmName::Mome;
    let qd: &mut QdParams = if mome {
        &mut cfg.mome
    } else {
        &mut cfg.map_elites
    };
    bounded_row(
        ui,
        "batch",
        Some(HINT_BATCH),
        &mut qd.batch_size,
        qd_bounds::BATCH_SIZE,
        notes,
    );
    bounded_row(
        ui,
        "initial population",
        Some(HINT_INITIAL),
        &mut qd.initial_population,
        qd_bounds::INITIAL_POPULATION,
        notes,
    );
    hint_row(ui, "archive", HINT_ARCHIVE, |ui, l, hint| {
        let grid = matches!(qd.archive, TessellationSpec::Grid { .. });
        let options = [(true, "grid"), (false, "CVT")];
        if let Some(want_grid) = either_combo(ui, "archive-kind", l, hint, grid, options) {
            qd.archive = if want_grid {
                TessellationSpec::Grid {
                    bins: vec![most_bins(dims).min(50); dims],
                }
            } else {
                let centroids = 1000;
                TessellationSpec::Cvt {
                    centroids,
                    samples: 25 * centroids,
                    seed: 0,
                }
            };
        }
    });
    match &mut qd.archive {
        TessellationSpec::Grid { bins } => {
            let most = most_bins(bins.len());
            if bins.len() == 2 {
                bounded_row(ui, "bins x", Some(HINT_BINS), &mut bins[0], 1..=most, notes);
                bounded_row(ui, "bins y", Some(HINT_BINS), &mut bins[1], 1..=most, notes);
            } else {
                let mut b = bins.first().copied().unwrap_or(1);
                row(ui, "bins each", |ui, l| {
                    if ui
                        .add(bounded(&mut b, 1..=most, "bins each", notes))
                        .labelled_by(l)
                        .on_hover_text(HINT_BINS)
                        .changed()
                    {
                        bins.iter_mut().for_each(|x| *x = b);
                    }
                });
            }
        }
        TessellationSpec::Cvt {
            centroids, samples, ..
        } => {
            bounded_row(
                ui,
                "centroids",
                Some(HINT_CENTROIDS),
                centroids,
                cells::CVT_CENTROIDS,
                notes,
            );
            // k-means' work (samples × centroids × iterations) within its bound.
            let by_work =
                (cells::CVT_WORK / (*centroids as f64 * CVT_ITERATIONS as f64)).floor() as usize;
            let most = by_work.min(*cells::CVT_SAMPLES.end()).max(*centroids);
            bounded_row(
                ui,
                "CVT samples",
                Some(HINT_SAMPLES),
                samples,
                *centroids..=most,
                notes,
            );
        }
    }
    for (label, hint, sigma) in [
        ("iso σ", HINT_ISO, &mut qd.iso_sigma),
        ("line σ", HINT_LINE, &mut qd.line_sigma),
    ] {
        hint_row(ui, label, hint, |ui, l, hint| {
            ui.add(bounded(sigma, qd_bounds::SIGMA, label, notes).speed(0.01))
                .labelled_by(l)
                .on_hover_text(hint);
        });
    }
    if mome {
        bounded_row(
            ui,
            "max front",
            Some(HINT_MAX_FRONT),
            &mut qd.max_front,
            qd_bounds::MAX_FRONT,
            notes,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn switching_the_task_and_the_algorithm_leaves_a_config_that_validates() {
        let mut cfg = ExperimentConfig::paper();
        cfg.algorithm = AlgorithmName::Mome;
        after_algorithm_change(&mut cfg);
        switch_task(&mut cfg, true);
        assert!(matches!(
            cfg.task,
            TaskSettings::Kheperax(KheperaxSettings {
                hidden_neuron_genes: true,
                ..
            })
        ));
        assert!(cfg.controller.kind.is_kheperax());
        assert_eq!(cfg.evolution.mazes, ["kheperax-standard"]);
        assert!(cfg.problems().is_empty(), "{:?}", cfg.problems());
        cfg.descriptor = Some(Descriptor::WallsAndSignal);
        switch_task(&mut cfg, false);
        assert!(cfg.task.is_homing() && !cfg.controller.kind.is_kheperax());
        assert!(cfg.problems().is_empty(), "{:?}", cfg.problems());
        switch_task(&mut cfg, true);
        assert_ne!(
            cfg.descriptor,
            Some(Descriptor::WallsAndSignal),
            "Kheperax's robot hears no emitter"
        );
        assert!(cfg.problems().is_empty(), "{:?}", cfg.problems());
    }

    #[test]
    fn a_grid_keeps_as_many_bins_as_the_descriptor_has_dimensions_within_the_cells_bound() {
        let mut cfg = ExperimentConfig::kheperax_me();
        cfg.descriptor = Some(Descriptor::Positions { samples: 3 });
        fit_bins(&mut cfg);
        let TessellationSpec::Grid { bins } = &cfg.map_elites.archive else {
            panic!("a grid");
        };
        assert_eq!(bins.len(), 6);
        assert!(bins.iter().all(|&b| b <= most_bins(6)));
        assert!(cfg.problems().is_empty(), "{:?}", cfg.problems());
    }
}
