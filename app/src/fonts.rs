//! The UI's fonts: egui's own (Latin, Greek, Cyrillic) and a CJK fallback for the names and
//! labels that tensile testers and rigs write in Chinese or Japanese (`时间`, `位移`, `力`, `荷重`).
//!
//! The fallback is Droid Sans Fallback (Apache 2.0) cut to the 6 763 characters of GB 2312, kana,
//! CJK punctuation and full-width forms: 1.0 MB in the binary (the whole font is 4 MB). Text with
//! characters beyond it is shown with `?` for those ([`printable`]), never as missing glyphs.

use std::collections::HashSet;
use std::sync::OnceLock;

/// The fallback font, embedded.
const CJK_FONT: &[u8] = include_bytes!("../../assets/fonts/cjk-fallback.ttf");
/// The characters it holds.
const CJK_CHARS: &str = include_str!("../../assets/fonts/cjk-fallback.chars");

/// Adds the CJK fallback to both font families (once per context; later calls cost a lookup).
pub fn install(ctx: &egui::Context) {
    use egui::epaint::text::{FontInsert, FontPriority, InsertFontFamily};
    let families = [egui::FontFamily::Proportional, egui::FontFamily::Monospace]
        .into_iter()
        .map(|family| InsertFontFamily { family, priority: FontPriority::Lowest })
        .collect();
    ctx.add_font(FontInsert::new("poise-cjk-fallback", egui::FontData::from_static(CJK_FONT), families));
}

fn cjk() -> &'static HashSet<char> {
    static SET: OnceLock<HashSet<char>> = OnceLock::new();
    SET.get_or_init(|| CJK_CHARS.chars().collect())
}

/// Whether the UI's fonts draw `c`.
pub fn drawable(c: char) -> bool {
    let u = c as u32;
    u < 0x0530 || "µ²³°·−…–—‘’“”•€′″⁰¹⁴⁵⁶⁷⁸⁹₀₁₂₃".contains(c) || cjk().contains(&c)
}

/// Text from outside (file and column names) as the fonts can draw it: other characters become
/// `?` (the quantity and unit Poise recognised are shown beside them).
pub fn printable(s: &str) -> String {
    s.chars().map(|c| if drawable(c) { c } else { '?' }).collect()
}

/// The embedded font's size in bytes (for the README's budget).
pub fn fallback_bytes() -> usize {
    CJK_FONT.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chinese_and_japanese_column_names_are_drawable() {
        for name in ["时间", "位移", "力", "荷重", "変位", "ひずみ", "Время, с", "Сила", "λ₁", "φ3 °"]
        {
            assert_eq!(printable(name), name, "{name}");
        }
        assert_eq!(printable("😀x"), "?x");
        assert!(fallback_bytes() < 1_200_000, "the CJK fallback grew to {} bytes", fallback_bytes());
    }
}
