//! The workbench's panels, one per file, each with `fn ui(&mut self, ui: &mut egui::Ui)`.
//! Panels draw plain data (the document and the live analysis) and report [`Action`]s.

pub mod arm;
pub mod dialogs;
pub mod editor;
pub mod energy;
pub mod equations;
pub mod files;
pub mod inspector;
pub mod menu;
pub mod parameters;
pub mod patient;
pub mod pose;
pub mod status;

use egui::{Color32, DragValue};
use poise_core::units::Unit;
use poise_core::{Dimension, Param};

use crate::action::Action;
use crate::document::Document;

/// The colour for "balanced".
pub const GOOD: Color32 = Color32::from_rgb(40, 160, 70);
/// The colour for "unbalanced".
pub const BAD: Color32 = Color32::from_rgb(215, 50, 45);
/// Balanced, but not a success: a spring that cannot be built, a band law extrapolated.
pub const WARN: Color32 = Color32::from_rgb(200, 120, 0);
/// The colour of bands that leave their zero-free-length range.
pub const OUT_OF_RANGE: Color32 = Color32::from_rgb(150, 60, 200);
/// Springs and their attachments.
pub const SPRING: Color32 = Color32::from_rgb(230, 140, 30);
/// Where a point may move while the design stays balanced (its locus).
pub const LOCUS: Color32 = Color32::from_rgb(0, 150, 140);
/// The highlight of what is selected.
pub const SELECT: Color32 = Color32::from_rgb(250, 200, 0);

/// A physical spring that cuts through the limb: its own colour (never the red of an unmet
/// equation), drawn dotted.
pub const CUTS_LIMB: Color32 = Color32::from_rgb(210, 0, 150);
/// A steel spring, its pulley and anchor (in range).
pub const STEEL: Color32 = Color32::from_rgb(70, 110, 170);

/// Whether a physical spring cuts the limb, now or somewhere in the workspace.
pub fn leaf_cuts(l: &crate::scene::SceneLeaf) -> bool {
    l.cuts_in_workspace || l.clearance_now_m.is_some_and(|c| c < 0.0)
}

/// A physical spring's warning colour: magenta where it cuts the limb (now or somewhere in the
/// workspace), purple where it leaves its bands' or steel spring's range; None when all is well.
pub fn leaf_flag(l: &crate::scene::SceneLeaf) -> Option<Color32> {
    if leaf_cuts(l) {
        Some(CUTS_LIMB)
    } else if l.out_of_range {
        Some(OUT_OF_RANGE)
    } else {
        None
    }
}

/// A limb capsule seen from the side: a band of its diameter with round ends.
pub fn capsule(painter: &egui::Painter, a: egui::Pos2, b: egui::Pos2, radius_px: f32, fill: Color32) {
    painter.line_segment([a, b], egui::Stroke::new(2.0 * radius_px, fill));
    painter.circle_filled(a, radius_px, fill);
    painter.circle_filled(b, radius_px, fill);
}

pub use crate::fonts::printable;

/// A file field with an Import button, and the spinner of a running background job. Returns
/// whether Import was pressed.
/// What an import row asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImportRow {
    None,
    /// Import the typed path.
    Import,
    /// Pick the file (native dialog or Poise's own browser).
    Browse,
}

pub fn import_row(ui: &mut egui::Ui, path: &mut String, tip: &str, busy: &Option<(String, f64)>) -> ImportRow {
    let pressed = ui
        .horizontal(|ui| {
            let l = ui.label("file");
            let field = ui
                .add(egui::TextEdit::singleline(path).desired_width(170.0))
                .labelled_by(l.id)
                .on_hover_text(format!("{tip} (Enter imports it)"));
            let entered =
                field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) && !path.trim().is_empty();
            if ui.button("Browse…").on_hover_text("Pick the file").clicked() {
                ImportRow::Browse
            } else if ui.button("Import").on_hover_text("Read the file (in the background)").clicked() || entered {
                ImportRow::Import
            } else {
                ImportRow::None
            }
        })
        .inner;
    if let Some((what, secs)) = busy {
        ui.horizontal(|ui| {
            ui.spinner();
            ui.label(format!("{what}… {secs:.1} s"));
        });
    }
    pressed
}

/// A value with a fixed number of decimals, never `-0.00` (what rounds to zero shows as zero).
pub fn fmt_fixed(v: f64, decimals: usize) -> String {
    poise_core::units::fixed(v, decimals)
}

/// Display factor and unit of a parameter at the UI edge (lengths in millimetres).
pub fn display_unit(p: Param) -> (f64, &'static str) {
    let u = Unit::of_param(p);
    (u.factor(), u.symbol())
}

/// A plot whose axes number every grid step there is room for: egui_plot numbers only the steps
/// 60 points apart on x by default, which leaves a small plot with a single number on its axis.
pub fn plot<'a>(id: impl std::hash::Hash + std::fmt::Debug) -> egui_plot::Plot<'a> {
    egui_plot::Plot::new(id)
        .custom_x_axes(vec![egui_plot::AxisHints::new_x().label_spacing(36.0..=50.0)])
        .custom_y_axes(vec![egui_plot::AxisHints::new_y().label_spacing(16.0..=24.0)])
}

/// A value in `unit`'s display units (mm, °, kg, %) to drag or type, shown with the unit's
/// symbol at its one precision ([`Unit::decimals`]), never `-0`: every number field goes
/// through here, so a quantity reads the same in every panel.
pub fn drag(v: &mut f64, unit: Unit) -> DragValue<'_> {
    DragValue::new(v)
        .update_while_editing(false)
        .suffix(suffix(unit))
        .custom_formatter(move |x, _| fmt_fixed(x, unit.decimals()))
}

/// The text after a number in `unit` (` mm`, `°`, ` %`), as the number fields write it.
pub fn suffix(unit: Unit) -> String {
    match unit.symbol() {
        "" => String::new(),
        "°" => "°".to_string(),
        s => format!(" {s}"),
    }
}

/// A parameter with a range (SI inside; display units in the row): a design variable's
/// bounds, a box constraint, a tolerance's travel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeRow {
    pub param: Param,
    pub lo: f64,
    pub hi: f64,
}

impl RangeRow {
    /// ±`fraction` of the parameter's value (at least a millimetre, a gram or 1 N/m) around it.
    pub fn around(param: Param, value: f64, fraction: f64) -> RangeRow {
        let (f, _) = display_unit(param);
        let w = (value.abs() * fraction).max(1.0 / f);
        RangeRow { param, lo: value - w, hi: value + w }
    }
}

/// One row of a grid: the parameter (chosen among `candidates`), its range in display units and
/// a remove button; returns whether the row asks to be removed. `id` keeps the rows apart.
pub fn range_row(ui: &mut egui::Ui, id: &str, candidates: &[Param], row: &mut RangeRow) -> bool {
    let (factor, unit) = display_unit(row.param);
    let l = ui.label(egui::RichText::new(id).small());
    egui::ComboBox::from_id_salt(format!("{id}_param"))
        .selected_text(row.param.to_string())
        .width(60.0)
        .show_ui(ui, |ui| {
            for p in candidates {
                ui.selectable_value(&mut row.param, *p, p.to_string());
            }
        })
        .response
        .labelled_by(l.id)
        .on_hover_text("The parameter");
    for (which, v) in [("from", &mut row.lo), ("to", &mut row.hi)] {
        let mut shown = *v * factor;
        let r = ui
            .add(drag(&mut shown, Unit::of_param(row.param)).speed(0.1).range(-1e9..=1e9))
            .labelled_by(l.id)
            .on_hover_text(format!("{} {which} ({unit})", row.param));
        if r.changed() && shown.is_finite() {
            *v = shown / factor;
        }
    }
    let remove = ui.small_button("remove").on_hover_text("Remove this row").clicked();
    ui.end_row();
    remove
}

/// A run button (`run` when clicked) and, while the work runs (`busy`: done, total, seconds),
/// its progress in `unit`s with a Cancel button (`cancel`).
pub fn run_row(
    ui: &mut egui::Ui,
    (label, tip, not_ready): (&str, &str, Option<&str>),
    busy: Option<(usize, usize, f64)>,
    unit: &str,
    (run, cancel): (Action, Action),
    actions: &mut Vec<Action>,
) {
    ui.horizontal(|ui| {
        // Why it cannot run: running already, or what the form still lacks (the tool's words).
        let why_not = if busy.is_some() { "running" } else { not_ready.unwrap_or("") };
        if ui
            .add_enabled(not_ready.is_none() && busy.is_none(), egui::Button::new(label))
            .on_hover_text(tip)
            .on_disabled_hover_text(format!("{tip} — {why_not}"))
            .clicked()
        {
            actions.push(run);
        }
        if let Some((done, total, secs)) = busy {
            ui.add(
                egui::ProgressBar::new(done as f32 / total.max(1) as f32)
                    .desired_width(160.0)
                    .text(format!("{done} {unit}, {secs:.0} s")),
            );
            if ui.button("Cancel").on_hover_text("Stop: what was found so far is kept").clicked() {
                actions.push(cancel);
            }
        }
    });
}

/// A background result to show: the answer, or its error in red (then `None`); `None` too while
/// there is none yet.
pub fn outcome<'a, T>(ui: &mut egui::Ui, result: Option<&'a Result<T, String>>) -> Option<&'a T> {
    match result? {
        Err(e) => {
            ui.colored_label(BAD, e);
            None
        }
        Ok(r) => Some(r),
    }
}

/// What a parameter is, for tooltips.
pub fn describe(p: Param) -> String {
    match p {
        Param::L(u) => format!("Length of link {u}"),
        Param::M(u) => format!("Mass of link {u}"),
        Param::Sx(u) => format!("Centre of mass of link {u}, along its axis from its proximal joint"),
        Param::Sy(u) => format!("Centre of mass of link {u}, normal to its axis"),
        Param::Ax(j) => format!("Attachment A{j} on the proximal link, along its axis"),
        Param::Ay(j) => format!("Attachment A{j} on the proximal link, normal to its axis"),
        Param::Bx(j) => format!("Attachment B{j} on the distal link, along its axis"),
        Param::By(j) => format!("Attachment B{j} on the distal link, normal to its axis"),
        Param::K(j) => format!("Stiffness of zero-free-length spring {j}"),
        Param::G => "Gravitational acceleration (acts in −y)".to_string(),
    }
}

/// One parameter row: name, editable value with its unit and, optionally, the unknown toggle.
/// Edits are previews; the workbench makes each drag or typed value one undo step.
pub fn param_row(ui: &mut egui::Ui, doc: &Document, p: Param, with_unknown: bool, actions: &mut Vec<Action>) {
    let (factor, unit) = display_unit(p);
    let name = ui.label(egui::RichText::new(p.to_string()).monospace()).on_hover_text(describe(p));
    let mut shown = doc.design().get(p) * factor;
    // Generous bounds in display units: any value an engineer types is kept finite and drawable.
    let (speed, bound) = match p.dimension() {
        Dimension::Length => (0.5, 1e5),
        Dimension::Stiffness => (1.0, 1e9),
        Dimension::Mass => (0.01, 1e5),
        Dimension::Acceleration => (0.01, 1e3),
    };
    let resp = ui
        .add(drag(&mut shown, Unit::of_param(p)).speed(speed).range(-bound..=bound))
        .labelled_by(name.id)
        .on_hover_text(format!("{} ({unit}); drag or type a value", describe(p)));
    if resp.changed() && shown.is_finite() {
        actions.push(Action::Preview(p, shown / factor));
    }
    if with_unknown {
        let mut unknown = doc.is_unknown(p);
        // A word, not a bare tick box: "unknown" highlighted, "known" plain.
        let word = if unknown { "unknown" } else { "known" };
        let r = ui
            .toggle_value(&mut unknown, word)
            .labelled_by(name.id)
            .on_hover_text(format!("Solve for {p} (unknown) or keep it as given (known)"));
        if r.changed() {
            actions.push(Action::SetUnknown(p, unknown));
        }
    }
    ui.end_row();
}

/// The top of a plot's y range that leaves the upper third free for its legend (so the legend
/// never covers a curve): `None` without finite values.
pub fn legend_headroom(values: impl IntoIterator<Item = f64>) -> Option<f64> {
    span(values).map(|(lo, hi)| hi + 0.5 * (hi - lo).max(1e-9 * hi.abs().max(1.0)))
}

/// The smallest and largest finite values; `None` without any.
fn span(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    (lo <= hi).then_some((lo, hi))
}

/// The top of the y range of a plot `height_px` tall whose legend lists `entries` lines: the
/// band the legend takes (about 15 px a line, its frame and the x axis's labels besides) is
/// kept above every value, so the legend covers no curve even in a short plot.
pub fn legend_room(values: impl IntoIterator<Item = f64>, entries: usize, height_px: f32) -> Option<f64> {
    let legend_px = 15.0 * entries as f64 + 16.0;
    let area_px = (height_px as f64 - 30.0).max(legend_px + 20.0);
    let free = (legend_px / area_px).min(0.8);
    span(values).map(|(lo, hi)| lo + (hi - lo).max(1e-9 * hi.abs().max(1.0)) / (1.0 - free))
}

/// A side, top or bottom panel's frame without its fill. The window is cleared to the panel
/// colour ([`crate::app::PoiseApp`]), so the software renderer (whose cost is per shaded pixel)
/// shades the background once instead of once per nested panel.
pub fn bare_side(ui: &egui::Ui) -> egui::Frame {
    egui::Frame::side_top_panel(ui.style()).fill(Color32::TRANSPARENT)
}

/// A tool's resizable controls panel on the left, `default_px` wide: at most half the window,
/// so that a wide table in it (scrolled sideways instead) never squeezes the views beside it
/// out of sight in a small window.
pub fn controls_panel(ui: &egui::Ui, id: &'static str, default_px: f32) -> egui::Panel {
    egui::Panel::left(id)
        .frame(bare_side(ui))
        .resizable(true)
        .default_size(default_px)
        .max_size((0.5 * ui.available_width()).max(default_px.min(ui.available_width())))
}

/// The central panel's frame without its fill; see [`bare_side`].
pub fn bare_central(ui: &egui::Ui) -> egui::Frame {
    egui::Frame::central_panel(ui.style()).fill(Color32::TRANSPARENT)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_decimals_never_show_minus_zero() {
        assert_eq!(fmt_fixed(-0.0, 2), "0.00");
        assert_eq!(fmt_fixed(-0.0004, 2), "0.00");
        assert_eq!(fmt_fixed(-0.006, 2), "-0.01");
        assert_eq!(fmt_fixed(118.4193, 2), "118.42");
    }
}
