//! The side and bottom panels, one file each, and the small widgets they share.

pub mod bench;
pub mod cspace;
pub mod dialogs;
pub mod files;
pub mod film;
pub mod help;
pub mod ik;
pub mod jog;
pub mod obstacles;
pub mod planner;
pub mod plots;
pub mod replay;
pub mod robot;
pub mod status;
pub mod trajectory;
pub mod tree_display;

use std::ops::RangeInclusive;

use egui::{Align, Color32, ComboBox, DragValue, Label, Layout, Response, RichText, Ui, Vec2};

use crate::app::status::{Message, Tone};
use crate::names::unsigned_zero;

pub const ERROR_COLOR: Color32 = Color32::from_rgb(235, 90, 80);
pub const OK_COLOR: Color32 = Color32::from_rgb(110, 200, 130);
pub const WARN_COLOR: Color32 = Color32::from_rgb(240, 180, 80);

/// A setting as its row shows it: the label, what the setting does (the tooltip), and
/// whether it applies (a setting that does not is greyed, its tooltip saying why).
#[derive(Clone, Copy)]
pub struct Setting<'a> {
    pub label: &'a str,
    pub hint: &'a str,
    pub applies: bool,
}

impl<'a> Setting<'a> {
    pub fn new(label: &'a str, hint: &'a str) -> Self {
        Self {
            label,
            hint,
            applies: true,
        }
    }

    /// Greys the row when `applies` is false.
    pub fn applies(self, applies: bool) -> Self {
        Self { applies, ..self }
    }

    /// Adds the label; the hint shows on hovering it.
    fn label(&self, ui: &mut Ui) -> Response {
        let label = ui.add_enabled(self.applies, Label::new(self.label));
        self.explain(label)
    }

    fn explain(&self, response: Response) -> Response {
        if self.hint.is_empty() {
            return response;
        }
        response
            .on_hover_text(self.hint)
            .on_disabled_hover_text(self.hint)
    }
}

impl<'a> From<&'a str> for Setting<'a> {
    fn from(label: &'a str) -> Self {
        Self::new(label, "")
    }
}

/// A labelled grid row holding a drag value; returns the new value, within `range`, when the
/// user changed it.
pub fn drag_row<'a>(
    ui: &mut Ui,
    setting: impl Into<Setting<'a>>,
    value: f64,
    range: RangeInclusive<f64>,
    style: impl FnOnce(DragValue<'_>) -> DragValue<'_>,
) -> Option<f64> {
    let setting = setting.into();
    let name = setting.label(ui);
    let (response, changed) = drag_cell(ui, setting.applies, value, range, style);
    setting.explain(response.labelled_by(name.id));
    ui.end_row();
    changed
}

/// A drag value on its own; returns its response and the new value, within `range`, when
/// the user changed it.
pub fn drag_cell(
    ui: &mut Ui,
    enabled: bool,
    value: f64,
    range: RangeInclusive<f64>,
    style: impl FnOnce(DragValue<'_>) -> DragValue<'_>,
) -> (Response, Option<f64>) {
    let mut v = value;
    // Values from a file outside the range are shown as they are, not clamped. So egui
    // leaves a value set through AccessKit unclamped too: a new value is clamped here.
    let widget = DragValue::new(&mut v)
        .range(range.clone())
        .clamp_existing_to_range(false)
        .custom_formatter(|v, decimals| {
            unsigned_zero(egui::emath::format_with_decimals_in_range(v, decimals))
        });
    let response = ui.add_enabled(enabled, style(widget));
    if !response.changed() || v.is_nan() {
        return (response, None);
    }
    let v = v.clamp(*range.start(), *range.end());
    (response, (v != value).then_some(v))
}

/// A labelled grid row holding a combo box of `options`; returns the choice when the user
/// changed it.
pub fn choice_row<'a, T: Copy + PartialEq>(
    ui: &mut Ui,
    setting: impl Into<Setting<'a>>,
    current: T,
    options: &[T],
    name: impl Fn(T) -> &'static str,
) -> Option<T> {
    let setting = setting.into();
    let label_id = setting.label(ui).id;
    let mut choice = current;
    let combo = ComboBox::from_id_salt(setting.label)
        .selected_text(name(choice))
        .show_ui(ui, |ui| {
            for &option in options {
                ui.selectable_value(&mut choice, option, name(option));
            }
        })
        .response
        .labelled_by(label_id);
    setting.explain(combo);
    ui.end_row();
    (choice != current).then_some(choice)
}

/// A button named for assistive technology (and kittest) when its text is only a symbol.
pub fn named_button(ui: &mut Ui, text: &str, name: &str) -> Response {
    ui.button(text).on_hover_text(name).accessible_name(name)
}

/// A message's colour on the dark theme (`None`: the ordinary text colour).
pub fn tone_color(tone: Tone) -> Option<Color32> {
    match tone {
        Tone::Plain => None,
        Tone::Good => Some(OK_COLOR),
        Tone::Warn => Some(WARN_COLOR),
        Tone::Bad => Some(ERROR_COLOR),
    }
}

/// One line of `width` points holding `message` (or nothing), cut to fit with the whole text
/// on hover: a message that comes, goes or grows never moves the widgets around it.
pub fn fixed_line(ui: &mut Ui, width: f32, message: Option<&Message>) {
    let size = Vec2::new(width.max(0.0), ui.spacing().interact_size.y);
    ui.allocate_ui_with_layout(size, Layout::left_to_right(Align::Center), |ui| {
        ui.set_min_size(size);
        let Some(message) = message else {
            return;
        };
        let mut text = RichText::new(&message.text);
        if let Some(color) = tone_color(message.tone) {
            text = text.color(color);
        }
        ui.add(Label::new(text).truncate());
    });
}
