//! Side-panel editor for [`Settings`].

use eframe::egui;

use crate::settings::{Model, Settings};

/// Editor state that is not part of the settings themselves.
#[derive(Default)]
pub struct SettingsPanel {
    /// Controller name being typed; applied on Enter or when the field loses focus.
    controller_draft: Option<String>,
}

impl SettingsPanel {
    /// Draws the editor for `s`; `selected` is the selected joint (its row is marked).
    pub fn ui(&mut self, ui: &mut egui::Ui, s: &mut Settings, selected: Option<usize>) {
        egui::Grid::new("settings grid")
            .num_columns(2)
            .spacing([8.0, 6.0])
            .show(ui, |ui| {
                ui.label("Model");
                egui::ComboBox::from_id_salt("model")
                    .selected_text(s.model.name())
                    .show_ui(ui, |ui| {
                        for m in Model::ALL {
                            ui.selectable_value(&mut s.model, m, m.name());
                        }
                    });
                ui.end_row();

                ui.label("Controller");
                let draft = self.controller_draft.get_or_insert_with(|| s.controller.clone());
                let response = ui.add(egui::TextEdit::singleline(draft).desired_width(120.0));
                if response.lost_focus() {
                    if draft.trim() != s.controller {
                        s.controller = draft.trim().to_string();
                    }
                    self.controller_draft = None;
                } else if !response.has_focus() {
                    // Follow outside changes (e.g. a loaded scenario) while not editing.
                    self.controller_draft = None;
                }
                ui.end_row();

                ui.label("kf");
                ui.add(egui::DragValue::new(&mut s.kf).speed(0.05).range(0.0..=1.0e6));
                ui.end_row();

                ui.label("kvc");
                ui.add(egui::DragValue::new(&mut s.kvc).speed(0.05).range(0.0..=1.0e6));
                ui.end_row();

                ui.label("Order");
                egui::ComboBox::from_id_salt("order")
                    .selected_text(s.order.to_string())
                    .show_ui(ui, |ui| {
                        for o in Settings::allowed_orders() {
                            ui.selectable_value(&mut s.order, o, o.to_string());
                        }
                    });
                ui.end_row();
            });

        ui.separator();
        ui.strong("Joints");
        egui::ScrollArea::vertical()
            .id_salt("joint settings")
            .show(ui, |ui| {
                egui::Grid::new("joint grid")
                    .striped(true)
                    .num_columns(5)
                    .show(ui, |ui| {
                        ui.label("joint");
                        ui.label("kv scale");
                        ui.label("ctrl");
                        ui.label("lock");
                        ui.label("mass");
                        ui.end_row();
                        for (i, j) in s.joints.iter_mut().enumerate() {
                            if Some(i) == selected {
                                ui.colored_label(egui::Color32::from_rgb(255, 210, 40), &j.name);
                            } else {
                                ui.label(&j.name);
                            }
                            ui.add(
                                egui::DragValue::new(&mut j.kv_scale)
                                    .speed(0.01)
                                    .range(0.0..=100.0),
                            );
                            ui.checkbox(&mut j.controlled, "");
                            ui.checkbox(&mut j.locked, "");
                            ui.add(
                                egui::DragValue::new(&mut j.mass)
                                    .speed(0.05)
                                    .range(0.001..=1.0e4)
                                    .suffix(" kg"),
                            );
                            ui.end_row();
                        }
                    });
            });
    }
}
