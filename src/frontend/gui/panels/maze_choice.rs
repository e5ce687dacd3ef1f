//! The maze lists of the evolution settings and the replay tab: the bundled mazes, the editor's maze, the maze files used lately and (in the replay) the generated mazes of the latest sample.

use crate::experiment::mazes::NamedMaze;
use crate::frontend::gui::settings::GENERATED_PREFIX;

/// One entry of a maze list: what choosing it sets, and what the list says.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MazeChoice {
    /// The maze reference the setting takes (a bundled name, a path, or a marker).
    pub value: String,
    /// What the list shows.
    pub label: String,
}

impl MazeChoice {
    fn same(value: &str) -> Self {
        Self {
            value: value.to_owned(),
            label: value.to_owned(),
        }
    }
}

/// A maze list: the bundled mazes (the paper's, then Kheperax's), then `more` (the editor's, recent files, generated ones),
/// each value once.
pub fn maze_choices(more: impl IntoIterator<Item = MazeChoice>) -> Vec<MazeChoice> {
    let mut out: Vec<MazeChoice> = crate::experiment::bundled::mazes()
        .map(|m| MazeChoice::same(m.stem))
        .collect();
    for c in more {
        if !out.iter().any(|o| o.value == c.value) {
            out.push(c);
        }
    }
    out
}

/// The recent maze files as list entries.
pub fn recent_choices(recent: &[String]) -> impl Iterator<Item = MazeChoice> + '_ {
    recent.iter().map(|p| MazeChoice::same(p))
}

/// The generated mazes of the latest sample as replay-list entries.
pub fn generated_choices(sample: &[NamedMaze]) -> impl Iterator<Item = MazeChoice> + '_ {
    sample.iter().map(|m| MazeChoice {
        value: format!("{GENERATED_PREFIX}{}", m.stem),
        label: format!("generated: {}", m.stem),
    })
}

/// A combo box of `choices` setting `value` (which shows as its entry's label, or as it is).
pub fn maze_choice_ui(
    ui: &mut egui::Ui,
    id: &str,
    value: &mut String,
    label: egui::Id,
    choices: &[MazeChoice],
) {
    let shown = choices
        .iter()
        .find(|c| c.value == *value)
        .map_or_else(|| value.clone(), |c| c.label.clone());
    egui::ComboBox::from_id_salt(id)
        .selected_text(shown)
        .width(ui.available_width().clamp(60.0, 160.0))
        .truncate()
        .show_ui(ui, |ui| {
            for c in choices {
                ui.selectable_value(value, c.value.clone(), c.label.as_str());
            }
        })
        .response
        .labelled_by(label);
}
