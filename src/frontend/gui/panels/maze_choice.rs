//! The maze lists of the evolution settings and the replay tab.

/// A combo box of the bundled mazes, or a path typed in.
pub fn maze_choice_ui(ui: &mut egui::Ui, id: &str, value: &mut String, label: egui::Id) {
    egui::ComboBox::from_id_salt(id)
        .selected_text(value.as_str())
        .width(ui.available_width().clamp(60.0, 160.0))
        .truncate()
        .show_ui(ui, |ui| {
            for (stem, _) in crate::experiment::bundled::MAZES {
                ui.selectable_value(value, stem.to_owned(), stem);
            }
        })
        .response
        .labelled_by(label);
}
