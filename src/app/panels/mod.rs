//! The side and bottom panels, one file each, and the small widgets they share.

pub mod dialogs;
pub mod files;
pub mod jog;
pub mod obstacles;
pub mod planner;
pub mod plots;
pub mod replay;
pub mod robot;
pub mod trajectory;

use std::ops::RangeInclusive;

use egui::{Color32, ComboBox, DragValue, Response, Ui};

pub const ERROR_COLOR: Color32 = Color32::from_rgb(235, 90, 80);
pub const OK_COLOR: Color32 = Color32::from_rgb(110, 200, 130);
pub const WARN_COLOR: Color32 = Color32::from_rgb(240, 180, 80);

/// A labelled grid row holding a drag value; returns the new value, within `range`, when the
/// user changed it.
pub fn drag_row(
    ui: &mut Ui,
    label: &str,
    value: f64,
    range: RangeInclusive<f64>,
    style: impl FnOnce(DragValue<'_>) -> DragValue<'_>,
) -> Option<f64> {
    let name = ui.label(label);
    let mut v = value;
    // Values from a file outside the range are shown as they are, not clamped. So egui
    // leaves a value set through AccessKit unclamped too: a new value is clamped here.
    let widget = DragValue::new(&mut v)
        .range(range.clone())
        .clamp_existing_to_range(false);
    let changed = ui.add(style(widget)).labelled_by(name.id).changed();
    ui.end_row();
    if !changed || v.is_nan() {
        return None;
    }
    let v = v.clamp(*range.start(), *range.end());
    (v != value).then_some(v)
}

/// A labelled grid row holding a combo box of `options`; returns the choice when the user
/// changed it.
pub fn choice_row<T: Copy + PartialEq>(
    ui: &mut Ui,
    label: &str,
    current: T,
    options: &[T],
    name: impl Fn(T) -> &'static str,
) -> Option<T> {
    let label_id = ui.label(label).id;
    let mut choice = current;
    ComboBox::from_id_salt(label)
        .selected_text(name(choice))
        .show_ui(ui, |ui| {
            for &option in options {
                ui.selectable_value(&mut choice, option, name(option));
            }
        })
        .response
        .labelled_by(label_id);
    ui.end_row();
    (choice != current).then_some(choice)
}

/// A button named for assistive technology (and kittest) when its text is only a symbol.
pub fn named_button(ui: &mut Ui, text: &str, name: &str) -> Response {
    ui.button(text).on_hover_text(name).accessible_name(name)
}

/// Numbers as people read them: up to `digits` decimals, trailing zeros dropped.
pub fn fmt_num(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" { "0".into() } else { s.into() }
}
