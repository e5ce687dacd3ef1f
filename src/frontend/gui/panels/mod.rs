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

/// A tab's side column on the right (the replay's sensors and network, the editor's
/// properties), [`crate::frontend::gui::layout::side_width`] wide, scrolling when its contents
/// do not fit; its panel's id is `id`, its scroll area's `id-scroll`.
pub(crate) fn side_column_ui(ui: &mut egui::Ui, id: &str, add: impl FnOnce(&mut egui::Ui)) {
    egui::Panel::right(id)
        .resizable(false)
        .exact_size(crate::frontend::gui::layout::side_width(
            ui.available_width(),
        ))
        .show(ui, |ui| {
            egui::ScrollArea::vertical()
                .id_salt(format!("{id}-scroll"))
                .auto_shrink(false)
                .show(ui, add);
        });
}
