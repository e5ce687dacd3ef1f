//! The window's rules for writing files: what counts as one of the workbench's bundled files (never written by default), a TOML file the window loaded saved again as an edit of its own text (its comments kept), and a folder moved or copied whole.

use std::path::{Path, PathBuf};

use crate::experiment::bundled;
use crate::experiment::config::{ConfigSource, ExperimentConfig};

/// Whether `path` is one of the workbench's bundled files: an experiment in the checkout's
/// `assets/experiments/`, or one of its bundled mazes in `mazes/` (a copy elsewhere is the
/// user's own).
pub fn is_bundled(path: &Path) -> bool {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let in_folder = |folder: &str| {
        let (Ok(dir), Some(parent)) = (
            root.join(folder).canonicalize(),
            path.canonicalize()
                .ok()
                .and_then(|p| p.parent().map(Path::to_owned)),
        ) else {
            return false;
        };
        dir == parent
    };
    let bundled_maze = path
        .file_stem()
        .and_then(|s| s.to_str())
        .is_some_and(|stem| bundled::maze_json(stem).is_some());
    in_folder("assets/experiments") || (in_folder("mazes") && bundled_maze)
}

/// A TOML file as the window loaded it (or last saved it).
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedToml {
    /// The file.
    pub path: PathBuf,
    /// Its text then.
    pub text: String,
}

impl LoadedToml {
    /// Reads `path`'s text now.
    pub fn read(path: &Path) -> Option<Self> {
        std::fs::read_to_string(path).ok().map(|text| Self {
            path: path.to_owned(),
            text,
        })
    }

    /// Whether `path` is this file and it still holds what it held then.
    pub fn is_unchanged_at(&self, path: &Path) -> bool {
        self.path == path && std::fs::read_to_string(path).ok().as_deref() == Some(&self.text)
    }
}

/// How Save TOML writes to a path.
#[derive(Clone, Debug, PartialEq)]
pub enum TomlSave {
    /// A new file: the settings written plain.
    New(String),
    /// The file the window loaded, unchanged since: its own text with the changed values
    /// edited in, its comments and layout kept.
    Edit(String),
    /// Not without asking: why, in words (a bundled file; a file the window did not load,
    /// whose comments would go).
    Ask(String),
}

/// What Save TOML would do writing `config` to `path`, given the file the window loaded;
/// `overwrite`: the user said to write over what is there.
///
/// # Errors
/// When the settings cannot be written as TOML.
pub fn plan_toml_save(
    path: &Path,
    loaded: Option<&LoadedToml>,
    config: &ExperimentConfig,
    overwrite: bool,
) -> Result<TomlSave, String> {
    let plain = toml::to_string_pretty(config).map_err(|e| e.to_string())?;
    if !path.exists() {
        return Ok(TomlSave::New(plain));
    }
    let mine = loaded.filter(|l| l.is_unchanged_at(path));
    if !overwrite {
        if is_bundled(path) {
            return Ok(TomlSave::Ask(format!(
                "'{}' is one of the workbench's bundled experiments. Type another file name under \
                 config file to keep your settings beside it, or overwrite it?",
                path.display()
            )));
        }
        if mine.is_none() {
            return Ok(TomlSave::Ask(format!(
                "'{}' already exists and was not loaded here (or it changed since): \
                 overwriting it replaces its settings and drops its comments. Overwrite it?",
                path.display()
            )));
        }
    }
    Ok(match mine.and_then(|l| edited_toml(&l.text, config).ok()) {
        Some(text) => TomlSave::Edit(text),
        None => TomlSave::New(plain),
    })
}

/// `text` (a TOML experiment) with `config`'s values in place of its own: keys and tables
/// whose values changed are rewritten, new ones added, gone ones removed, and everything
/// else — comments, blank lines, order, the way each number was written — kept.
///
/// # Errors
/// When `text` does not parse, or the edited text would not read back as `config` (then the
/// caller writes the settings plain).
pub fn edited_toml(text: &str, config: &ExperimentConfig) -> Result<String, String> {
    let plain = toml::to_string_pretty(config).map_err(|e| e.to_string())?;
    let new: toml_edit::DocumentMut = plain.parse().map_err(|e| format!("{e}"))?;
    let mut doc: toml_edit::DocumentMut = text.parse().map_err(|e| format!("{e}"))?;
    merge_table(doc.as_table_mut(), new.as_table());
    let edited = doc.to_string();
    let back = ExperimentConfig::from_toml_str(&edited, &ConfigSource::Settings)
        .map_err(|e| e.to_string())?;
    if back == *config {
        Ok(edited)
    } else {
        Err("the edited file would not read back as the settings".to_owned())
    }
}

/// Makes `old` hold `new`'s keys and values, keeping `old`'s decoration where a value is
/// unchanged or only its value changes.
fn merge_table(old: &mut toml_edit::Table, new: &toml_edit::Table) {
    let gone: Vec<String> = old
        .iter()
        .map(|(k, _)| k.to_owned())
        .filter(|k| !new.contains_key(k))
        .collect();
    for k in gone {
        old.remove(&k);
    }
    for (k, item) in new.iter() {
        match (old.get_mut(k), item) {
            (Some(toml_edit::Item::Table(o)), toml_edit::Item::Table(n)) => merge_table(o, n),
            (Some(toml_edit::Item::Value(o)), toml_edit::Item::Value(n)) => {
                if o.to_string().trim() != n.to_string().trim() {
                    let decor = o.decor().clone();
                    *o = n.clone();
                    *o.decor_mut() = decor;
                }
            }
            (Some(slot), _) => *slot = item.clone(),
            (None, _) => {
                old.insert(k, item.clone());
            }
        }
    }
}

/// Moves the folder `from` to `to` (a new or empty folder), copying it when a rename cannot
/// (another file system); the lock file of a results folder stays behind.
///
/// # Errors
/// A target that holds files, or what failed, naming the path.
pub fn move_folder(from: &Path, to: &Path) -> Result<(), String> {
    if crate::output::files::holds_files(to) {
        return Err(format!(
            "'{}' already holds files: choose a new or empty folder",
            to.display()
        ));
    }
    if to.exists() {
        std::fs::remove_dir_all(to).map_err(|e| format!("'{}': {e}", to.display()))?;
    }
    if let Some(parent) = to.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| format!("'{}': {e}", parent.display()))?;
    }
    if std::fs::rename(from, to).is_ok() {
        let _ = std::fs::remove_file(to.join(crate::output::files::LOCK_FILE));
        return Ok(());
    }
    copy_folder(from, to)?;
    std::fs::remove_dir_all(from).map_err(|e| format!("'{}': {e}", from.display()))
}

fn copy_folder(from: &Path, to: &Path) -> Result<(), String> {
    let fail = |p: &Path, e: std::io::Error| format!("'{}': {e}", p.display());
    std::fs::create_dir_all(to).map_err(|e| fail(to, e))?;
    for entry in std::fs::read_dir(from).map_err(|e| fail(from, e))? {
        let entry = entry.map_err(|e| fail(from, e))?;
        if entry.file_name() == crate::output::files::LOCK_FILE {
            continue;
        }
        let (src, dst) = (entry.path(), to.join(entry.file_name()));
        if entry.file_type().is_ok_and(|t| t.is_dir()) {
            copy_folder(&src, &dst)?;
        } else {
            std::fs::copy(&src, &dst).map_err(|e| fail(&src, e))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #![allow(clippy::expect_used)] // a panic is how a test reports failure

    use super::*;

    #[test]
    fn a_loaded_toml_is_saved_with_its_comments_and_only_its_changed_values_rewritten() {
        let text = include_str!("../../../tests/data/tiny.toml")
            .replace("seed = 7", "seed = 7 # the tiny seed")
            .replace("[pde]\n", "[pde]\n# PDE's own\n");
        let text = text.as_str();
        let mut config =
            ExperimentConfig::from_toml_str(text, &ConfigSource::Settings).expect("a config");
        config.seed = 2;
        config.pde.population = 40;
        let edited = edited_toml(text, &config).expect("edited");
        for kept in [
            "# A tiny experiment for the tests and CI",
            "# the tiny seed",
            "# PDE's own",
            "description = \"Two short runs",
        ] {
            assert!(edited.contains(kept), "{kept:?} in {edited}");
        }
        assert!(edited.contains("seed = 2 # the tiny seed"), "{edited}");
        assert!(edited.contains("population = 40"), "{edited}");
        assert_eq!(
            ExperimentConfig::from_toml_str(&edited, &ConfigSource::Settings).expect("reads"),
            config
        );
    }

    #[test]
    fn the_bundled_files_are_known_wherever_they_are() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        assert!(is_bundled(&root.join("assets/experiments/paper.toml")));
        assert!(is_bundled(&root.join("mazes/o-maze.json")));
        assert!(!is_bundled(&root.join("tests/data/tiny.toml")));
        assert!(
            !is_bundled(&root.join("mazes/my-maze.json")),
            "the editor's own file"
        );
        let copy =
            std::env::temp_dir().join(format!("rf-homing-bundled-{}.toml", std::process::id()));
        std::fs::write(&copy, bundled::PAPER_TOML).expect("written");
        assert!(!is_bundled(&copy), "a copy elsewhere is the user's own");
        let _ = std::fs::remove_file(&copy);
    }
}
