//! Side-panel editor for the simulation's [`SimConfig`].

use eframe::egui;
use mocapsim_sim::SimConfig;

use crate::playback::Playback;
use crate::settings::{self, CONTROLLERS, MODELS};

/// Colour of the selected joint's name.
const SELECTED: egui::Color32 = egui::Color32::from_rgb(255, 210, 40);

/// Draws the editor for `config`. `joints` are the capture's joint names (one row each),
/// `frame_time` the capture's seconds per frame (for the controller defaults shown when a gain is
/// unset), `selected` the selected joint (its row is marked), `run` the last run (its masses are
/// shown where `config` sets none).
pub fn settings_ui(ui: &mut egui::Ui, config: &mut SimConfig, joints: &[String], frame_time: f64, selected: Option<usize>, run: Option<&Playback>) {
    egui::Grid::new("settings grid").num_columns(3).spacing([8.0, 6.0]).show(ui, |ui| {
        ui.label("Model");
        egui::ComboBox::from_id_salt("model").selected_text(config.model.name()).show_ui(ui, |ui| {
            for m in MODELS {
                ui.selectable_value(&mut config.model, m, m.name());
            }
        });
        ui.end_row();

        ui.label("Controller");
        egui::ComboBox::from_id_salt("controller").selected_text(config.controller.name()).show_ui(ui, |ui| {
            for c in CONTROLLERS {
                ui.selectable_value(&mut config.controller, c, c.name());
            }
        });
        ui.end_row();

        // Unset gains show the controller's default (what the run will use) until edited.
        let defaults = config.control_params(frame_time);
        gain_row(ui, "kf", &mut config.kf, defaults.kf, 0.05);
        gain_row(ui, "kvc", &mut config.kvc, defaults.kvc, 0.01);

        ui.label("Order");
        let shown = config.order.unwrap_or(defaults.order);
        egui::ComboBox::from_id_salt("order").selected_text(shown.to_string()).show_ui(ui, |ui| {
            for o in settings::allowed_orders() {
                if ui.selectable_label(shown == o, o.to_string()).clicked() {
                    config.order = Some(o);
                }
            }
        });
        default_button(ui, &mut config.order);
        ui.end_row();
    });

    ui.separator();
    ui.strong("Joints");
    egui::ScrollArea::vertical().id_salt("joint settings").max_height(320.0).show(ui, |ui| {
        egui::Grid::new("joint grid").striped(true).num_columns(5).show(ui, |ui| {
            ui.label("joint");
            ui.label("kv scale").on_hover_text("Whole-capture velocity scale Kv; ranged scales are kept as they are");
            ui.label("ctrl").on_hover_text("The controller drives this joint's body");
            ui.label("lock").on_hover_text("Weld the bodies that meet at this joint");
            ui.label("mass");
            ui.end_row();
            for (i, name) in joints.iter().enumerate() {
                let run_mass = run.and_then(|p| p.joint_masses.get(i).copied());
                let has_body = run.is_none_or(|p| p.body_joint.contains(&i));
                joint_row(ui, config, name, Some(i) == selected, run_mass, has_body);
                ui.end_row();
            }
        });
    });
}

/// One gain: the set value or the default, and a button that returns to the default.
fn gain_row(ui: &mut egui::Ui, label: &str, value: &mut Option<f64>, default: f64, speed: f64) {
    ui.label(label);
    let mut shown = value.unwrap_or_else(|| tidy(default));
    let drag = egui::DragValue::new(&mut shown).speed(speed).range(0.0..=1.0e6).clamp_existing_to_range(false).max_decimals(4);
    let response = ui.add(drag);
    if response.changed() {
        *value = Some(shown);
    }
    if value.is_none() {
        response.on_hover_text("the controller's default");
    }
    default_button(ui, value);
    ui.end_row();
}

/// `v` rounded to 9 significant digits, so a computed default such as 0.75 × 60 shows as 45.
fn tidy(v: f64) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let scale = 10f64.powi(8 - v.abs().log10().floor() as i32);
    (v * scale).round() / scale
}

/// A "default" button for a set value (clears it); a faint label while unset.
fn default_button<T>(ui: &mut egui::Ui, value: &mut Option<T>) {
    if value.is_some() {
        if ui.small_button("default").on_hover_text("Use the controller's default").clicked() {
            *value = None;
        }
    } else {
        ui.weak("default");
    }
}

fn joint_row(ui: &mut egui::Ui, config: &mut SimConfig, name: &str, selected: bool, run_mass: Option<Option<f64>>, has_body: bool) {
    if selected {
        ui.colored_label(SELECTED, name);
    } else {
        ui.label(name);
    }
    let mut kv = settings::kv_scale(config, name);
    ui.horizontal(|ui| {
        let drag = egui::DragValue::new(&mut kv).speed(0.01).range(0.0..=100.0).clamp_existing_to_range(false);
        if ui.add(drag).changed() {
            settings::set_kv_scale(config, name, kv);
        }
        if settings::has_ranged_scale(config, name) {
            ui.weak("+ranged").on_hover_text("This joint also has scales over frame ranges");
        }
    });
    let mut controlled = settings::is_controlled(config, name);
    if ui.checkbox(&mut controlled, "").changed() {
        settings::set_controlled(config, name, controlled);
    }
    let mut locked = settings::is_locked(config, name);
    if ui.checkbox(&mut locked, "").changed() {
        settings::set_locked(config, name, locked);
    }
    let mut mass = settings::mass(config, name, run_mass);
    let drag = egui::DragValue::new(&mut mass).speed(0.05).range(0.001..=1.0e4).clamp_existing_to_range(false).max_decimals(3).suffix(" kg");
    let response = ui.add(drag);
    let response = if !has_body {
        response.on_hover_text("No body of its own (a zero-length bone): a mass set here is added as a point mass where it sits")
    } else {
        response
    };
    if response.changed() {
        settings::set_mass(config, name, mass, has_body);
    }
}

#[cfg(test)]
mod tests {
    use super::tidy;

    #[test]
    fn defaults_are_shown_without_rounding_noise() {
        assert_eq!(tidy(44.999_999_999_9), 45.0);
        assert_eq!(tidy(24.1933), 24.1933);
        assert_eq!(tidy(0.0), 0.0);
    }
}
