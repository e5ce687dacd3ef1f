//! Where an experiment evolved in the window is written: the results folder chosen at Start (as headless mode's `--out`), or a temporary folder until *Save results* moves it — the same `summary.json`, controllers, history and checkpoint either way, so it loads again and resumes headless; and what closing the window asks meanwhile.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::output::files::holds_files;

use crate::frontend::gui::settings::Settings;

use super::EvolutionController;

/// The folder an experiment evolved in the window is written to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ResultsHome {
    /// The folder.
    pub dir: PathBuf,
    /// Chosen by the user (at Start, or with Save results); `false`: a temporary folder, kept
    /// only until the experiment is discarded or the window closes.
    pub saved: bool,
}

/// The command that continues an interrupted experiment in `dir`.
pub fn resume_command(dir: &Path) -> String {
    format!("rf-homing --headless --resume {}", dir.display())
}

/// A temporary folder of its own for an experiment not yet saved.
fn temporary_folder() -> PathBuf {
    static NEXT: AtomicU64 = AtomicU64::new(0);
    std::env::temp_dir().join(format!(
        "rf-homing-unsaved-{}-{}",
        std::process::id(),
        NEXT.fetch_add(1, Ordering::Relaxed)
    ))
}

/// The first of `dir-2`, `dir-3`, … that holds nothing: a name to suggest.
fn free_name_beside(dir: &Path) -> PathBuf {
    let name = dir
        .file_name()
        .map_or_else(|| "results".into(), |n| n.to_string_lossy().into_owned());
    (2..1000)
        .map(|k| dir.with_file_name(format!("{name}-{k}")))
        .find(|d| !holds_files(d))
        .unwrap_or_else(|| dir.to_owned())
}

/// Where a new experiment goes: the results folder the settings name, which must be new or
/// empty, or a temporary folder when they name none.
///
/// # Errors
/// A folder that already holds files, with a free name to use instead.
pub fn home_for_start(settings: &Settings) -> Result<ResultsHome, String> {
    let named = settings.results_path.trim();
    if named.is_empty() {
        return Ok(ResultsHome {
            dir: temporary_folder(),
            saved: false,
        });
    }
    let dir = PathBuf::from(named);
    if holds_files(&dir) {
        return Err(format!(
            "the results folder '{}' already holds results: type another folder (e.g. {}), \
             or empty the field to keep the experiment in the window until Save results",
            dir.display(),
            free_name_beside(&dir).display()
        ));
    }
    Ok(ResultsHome { dir, saved: true })
}

/// What closing the window would lose or cut short, and what the dialog offers.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CloseQuestion {
    /// Evolution runs into a folder of the user's: it stops after the current generation,
    /// checkpointed there.
    StopRunning {
        /// The folder.
        dir: PathBuf,
    },
    /// The experiment is in a temporary folder only (running or not).
    NotSaved {
        /// Evolution is still running.
        running: bool,
    },
}

impl CloseQuestion {
    /// What the dialog says.
    pub fn text(&self) -> String {
        match self {
            Self::StopRunning { dir } => format!(
                "Evolution is running. Closing stops it after the current generation; its \
                 results folder {} keeps it, checkpointed: {} goes on from there, and Load \
                 results shows it.",
                dir.display(),
                resume_command(dir)
            ),
            Self::NotSaved { running } => format!(
                "The experiment evolved here{} is not saved: it is in a temporary folder that \
                 goes when the window closes. Type a results folder to save it to, or close \
                 without it.",
                if *running { " (still running)" } else { "" }
            ),
        }
    }
}

impl EvolutionController {
    /// Whether an experiment evolved here exists nowhere but in a temporary folder: replacing
    /// it, or closing the window, loses it.
    pub fn holds_unsaved_result(&self) -> bool {
        self.view.holds_unsaved_result() && self.home.as_ref().is_none_or(|h| !h.saved)
    }

    /// Where the experiment evolved here is written, if one was started.
    pub fn home(&self) -> Option<&ResultsHome> {
        self.home.as_ref()
    }

    /// What closing the window now would need to ask; `None`: nothing is lost by closing.
    pub fn close_question(&self) -> Option<CloseQuestion> {
        let running = self.is_running();
        match &self.home {
            Some(h) if h.saved && running => {
                Some(CloseQuestion::StopRunning { dir: h.dir.clone() })
            }
            Some(h) if !h.saved && (running || self.holds_unsaved_result()) => {
                Some(CloseQuestion::NotSaved { running })
            }
            _ => None,
        }
    }

    /// Asks the experiment running to stop after the current generation (its results and
    /// checkpoint are written then).
    pub fn request_stop(&self) {
        if let Some(w) = &self.worker {
            w.control().stop();
        }
    }

    /// Forgets the temporary folder of an experiment not saved (it is being discarded).
    pub(super) fn discard_home(&mut self) {
        if let Some(h) = self.home.take()
            && !h.saved
        {
            let _ = std::fs::remove_dir_all(&h.dir);
        }
    }

    /// Moves the experiment kept in a temporary folder to the results folder the settings
    /// name; from then on it is that folder's.
    ///
    /// # Errors
    /// Nothing to save, an experiment still running, no folder named, a folder that holds
    /// files, or what failed while moving.
    pub fn save_results(&mut self, settings: &mut Settings) -> Result<(), String> {
        let Some(home) = self.home.clone() else {
            return Err("no experiment evolved here to save: press Start first".to_owned());
        };
        if home.saved {
            return Err(format!(
                "the experiment is already saved in {}",
                home.dir.display()
            ));
        }
        if self.is_running() {
            return Err(
                "the experiment is still running: Stop it (or let it finish) first".to_owned(),
            );
        }
        let named = settings.results_path.trim();
        if named.is_empty() {
            return Err("type the results folder to save the experiment to first".to_owned());
        }
        let to = PathBuf::from(named);
        crate::frontend::gui::files::move_folder(&home.dir, &to)?;
        self.home = Some(ResultsHome {
            dir: to.clone(),
            saved: true,
        });
        settings.results_path.clear();
        self.status = format!(
            "Saved the experiment to {} (summary.json, controllers, history, checkpoint).",
            to.display()
        );
        Ok(())
    }

    /// What the panel says under the results folder's field.
    pub fn results_note(&self) -> Option<String> {
        let h = self.home.as_ref()?;
        Some(if h.saved {
            format!("written to {}", h.dir.display())
        } else {
            "not saved: kept in a temporary folder until Save results".to_owned()
        })
    }
}
