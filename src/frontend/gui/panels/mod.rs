//! The workbench's panels: the settings and run controls, the evolution tab (with the archive view, the Pareto plot, the history plots and the robustness table, each a widget of its own), the replay tab, the maze editor and the evaluate tab. Each lays out from the state it is lent and asks for work by pushing commands.

pub mod archive;
pub mod editor;
pub mod evaluate;
pub mod evolution;
pub mod history;
pub mod maze_choice;
pub mod pareto;
pub mod plot_key;
pub mod replay;
pub mod robustness;
pub mod settings;

/// A heading cut to its space rather than wrapped.
pub(crate) fn heading_ui(ui: &mut egui::Ui, text: &str) -> egui::Response {
    ui.add(egui::Label::new(egui::RichText::new(text).heading()).truncate())
}

/// `combo` (its id and width set) choosing `value` among `choices`, each shown by `name`;
/// the combo's response, to label and give a hint.
pub(crate) fn choice_combo<T: PartialEq + Copy>(
    ui: &mut egui::Ui,
    combo: egui::ComboBox,
    value: &mut T,
    choices: impl IntoIterator<Item = T>,
    name: impl Fn(T) -> &'static str,
) -> egui::Response {
    combo
        .selected_text(name(*value))
        .show_ui(ui, |ui| {
            for c in choices {
                ui.selectable_value(value, c, name(c));
            }
        })
        .response
}
