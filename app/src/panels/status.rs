//! Status bar: the balance badge (balanced or not, with the energy spread and the largest
//! residual joint torque) and the last message.

use crate::panels::{BAD, GOOD, WARN};
use crate::workbench::Workbench;

#[derive(Debug)]
pub struct StatusBar<'a> {
    pub wb: &'a Workbench,
}

/// How bad a verdict is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    Good,
    Warn,
    Bad,
}

/// What the status bar says of the live design, computed from the live analyses before it is
/// drawn: the badge (the worst verdict) and every check that fails, each in words.
#[derive(Debug, Clone, PartialEq)]
pub struct StatusView {
    pub badge: &'static str,
    pub level: Level,
    /// Every failing check, worst first (none: balanced in every sense).
    pub checks: Vec<String>,
}

impl StatusView {
    /// The verdicts of `wb`'s live analyses; `None` before the first analysis.
    pub fn of(wb: &Workbench) -> Option<StatusView> {
        use poise_core::units::Unit;
        let s = wb.live.summary.as_ref()?;
        // Balanced is a success only when every spring can be built and every band law is
        // used within the stretch it was fitted to.
        let not_realisable = poise_core::balanced::not_realisable(wb.doc.design());
        let beyond = poise_core::bands::material::extrapolations(&wb.live.bands.checks);
        // Bands that leave their zero-free-length range somewhere in the workspace (a banded
        // spring's, or a subdivided spring's physical ones).
        let mut out_of_range: Vec<String> = wb
            .live
            .bands
            .checks
            .iter()
            .filter(|c| !c.within_zfls_range)
            .map(|c| format!("spring {}", c.spring))
            .collect();
        let mut steel_out: Vec<String> =
            wb.live.steel.checks.iter().filter(|c| !c.in_range()).map(|c| format!("spring {}", c.spring)).collect();
        for sc in wb.tools.overlay(&wb.doc, &wb.view).subdivisions {
            if sc.leaves.iter().any(|l| l.out_of_range) {
                let list = if sc.steel { &mut steel_out } else { &mut out_of_range };
                list.push(format!("spring {} (physical springs)", sc.spring));
            }
        }
        // Steel springs by their own law: the design may balance with ideal springs and not
        // with them (a pulley's radius, a stock rate).
        let steel_off = match &wb.live.steel.balance {
            Some(Ok(b)) if !b.balanced => Some(format!(
                "not balanced with its steel springs: energy spread {} (the Steel springs tab says why)",
                Unit::Energy.residual(b.energy_spread_j)
            )),
            Some(Err(e)) => Some(format!("the steel check could not run: {e}")),
            _ => None,
        };
        let mut checks = Vec::new();
        let mut badge = None;
        let mut fail = |bad: bool, b: (&'static str, Level), text: String| {
            if bad {
                badge.get_or_insert(b);
                checks.push(text);
            }
        };
        fail(!s.balanced, ("UNBALANCED", Level::Bad), "not balanced: the design equations are not met".into());
        fail(
            !not_realisable.is_empty(),
            ("NOT REALISABLE", Level::Warn),
            format!("not realisable: {}", not_realisable.join(", ")),
        );
        fail(
            !beyond.is_empty(),
            ("BALANCED · BANDS EXTRAPOLATED", Level::Warn),
            format!("band law extrapolated: {}", beyond.join("; ")),
        );
        fail(
            !out_of_range.is_empty(),
            ("BALANCED · BANDS OUT OF RANGE", Level::Warn),
            format!("bands leave their zero-free-length range: {}", out_of_range.join(", ")),
        );
        fail(
            !steel_out.is_empty(),
            ("BALANCED · STEEL SPRING OUT OF RANGE", Level::Warn),
            format!(
                "steel springs out of their zero-free-length range or not buildable (the Subdivision tab says why): {}",
                steel_out.join(", ")
            ),
        );
        fail(
            steel_off.is_some(),
            ("BALANCED IDEALLY · NOT WITH ITS STEEL SPRINGS", Level::Warn),
            steel_off.unwrap_or_default(),
        );
        let (badge, level) = badge.unwrap_or(("BALANCED", Level::Good));
        Some(StatusView { badge, level, checks })
    }
}

impl StatusBar<'_> {
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            if let (Some(s), Some(v)) = (&self.wb.live.summary, StatusView::of(self.wb)) {
                let color = match v.level {
                    Level::Good => GOOD,
                    Level::Warn => WARN,
                    Level::Bad => BAD,
                };
                let badge = egui::RichText::new(v.badge).strong().color(egui::Color32::WHITE);
                egui::Frame::new().fill(color).inner_margin(egui::Margin::symmetric(6, 1)).corner_radius(3).show(ui, |ui| {
                    ui.label(badge)
                }).inner.on_hover_text(
                    "Balanced when every design equation is met and the energy, computed from the geometry at 512 random poses, is constant",
                );
                use poise_core::units::Unit;
                ui.label(format!(
                    "energy spread {} · max joint torque {} · max residual {}",
                    Unit::Energy.residual(s.energy.energy_spread),
                    Unit::Torque.residual(s.energy.max_joint_torque),
                    Unit::Torque.residual(s.max_residual)
                ))
                .on_hover_text(format!(
                    "energy scale {}; analysis took {:.2} ms",
                    Unit::Energy.show(s.energy.energy_scale),
                    self.wb.live.compute_time.as_secs_f64() * 1e3
                ));
                // Every failing check but the imbalance the numbers already show (the first
                // check where there is one), on one line elided at the room it has.
                let shown: Vec<&str> = v.checks.iter().skip(usize::from(!s.balanced)).map(String::as_str).collect();
                if !shown.is_empty() {
                    // The message keeps the room its text needs, up to half of what is left;
                    // the checks take the rest.
                    let left = ui.available_width();
                    let message = if self.wb.message.text.is_empty() {
                        0.0
                    } else {
                        let font = egui::TextStyle::Body.resolve(ui.style());
                        let w = ui.fonts_mut(|f| {
                            f.layout_no_wrap(self.wb.message.text.clone(), font, egui::Color32::WHITE).size().x
                        });
                        w.min(left * 0.5) + 2.0 * ui.spacing().item_spacing.x
                    };
                    let width = (left - message).max(40.0);
                    let size = egui::vec2(width, ui.spacing().interact_size.y);
                    ui.allocate_ui_with_layout(size, egui::Layout::left_to_right(egui::Align::Center), |ui| {
                        ui.set_max_width(width);
                        // Elided, a label shows its whole text on hover by itself (one tooltip).
                        ui.add(egui::Label::new(egui::RichText::new(shown.join(" · ")).color(WARN)).truncate());
                    });
                }
            }
            // The message takes the room that is left, elided, with the whole text on hover: it
            // never runs over the readout.
            ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                let m = &self.wb.message;
                if !m.text.is_empty() {
                    let t = egui::RichText::new(&m.text);
                    // An elided label shows its whole text on hover by itself (one tooltip).
                    ui.add(egui::Label::new(if m.is_error { t.color(BAD) } else { t }).truncate());
                }
            });
        });
    }
}
