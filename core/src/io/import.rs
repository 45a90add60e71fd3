//! Import of tabular test data as tensile testers and DAQ software export it: leading blank
//! lines and header blocks, a names row and a units row, quoted numbers, `,` `;` or tab
//! delimiters, decimal commas, UTF-8 with or without BOM, GBK or Latin-1 headers, comment lines
//! and trailing empty columns. Columns are recognised by unit and by name and converted to SI.
//! Rows that cannot be read are reported by line number. Shared by the band fits and the rig
//! measurements.

use std::io::{BufRead, BufReader, Read};
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::{CoreError, Result};

/// How much of a file is searched for its header and first data rows.
pub const HEAD_BYTES: usize = 4 << 20;
/// The largest data file imported (a million-row export is about 40 MiB).
pub const MAX_FILE_BYTES: u64 = 2 << 30;
/// Unreadable rows listed by line number (the count is always complete).
pub const MAX_LISTED_SKIPS: usize = 1000;

/// What a column measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    Time,
    /// Crosshead displacement or extension ΔL.
    Extension,
    /// Absolute length L.
    Length,
    Force,
    /// Engineering strain (fraction; `%` columns are converted).
    Strain,
    /// A spring rate (N/m), as spring catalogues give it.
    Rate,
    /// A mass (kg), as patient tables give body mass.
    Mass,
    /// Anything else (angles, channel counts, …): kept, unconverted.
    Other,
    /// A column of labels (`A`, `D1`, `P2`): its cells are in [`Column::text`].
    Text,
}

/// A unit recognised in a header, with its factor to SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Unit {
    pub symbol: String,
    pub quantity: Quantity,
    pub to_si: f64,
}

/// Parses a unit token such as `(mm)`, `[N]`, `kN`, `%`, `min`.
pub fn parse_unit(token: &str) -> Option<Unit> {
    let t = token.trim().trim_matches(|c| matches!(c, '(' | ')' | '[' | ']' | '{' | '}' | '"' | '\'')).trim();
    let (quantity, to_si) = match t {
        "s" | "sec" | "secs" | "second" | "seconds" | "sek" | "sekunden" | "seg" | "segundos" | "secondes"
        | "sekund" | "с" | "秒" => (Quantity::Time, 1.0),
        "ms" => (Quantity::Time, 1e-3),
        "min" | "mins" | "minute" | "minutes" => (Quantity::Time, 60.0),
        "h" | "hr" | "hour" | "hours" => (Quantity::Time, 3600.0),
        "mm" | "мм" | "毫米" => (Quantity::Extension, 1e-3),
        "m" => (Quantity::Extension, 1.0),
        "cm" => (Quantity::Extension, 1e-2),
        "µm" | "um" | "μm" => (Quantity::Extension, 1e-6),
        "in" | "inch" => (Quantity::Extension, 0.0254),
        "N" | "n" | "Н" | "牛" => (Quantity::Force, 1.0),
        "daN" | "dan" => (Quantity::Force, 10.0),
        "gf" => (Quantity::Force, 9.806_65e-3),
        "kN" | "kn" | "KN" => (Quantity::Force, 1e3),
        "mN" => (Quantity::Force, 1e-3),
        "lbf" => (Quantity::Force, 4.448_221_615_260_5),
        "kgf" => (Quantity::Force, 9.806_65),
        "%" => (Quantity::Strain, 1e-2),
        "N/m" | "n/m" => (Quantity::Rate, 1.0),
        "kg" => (Quantity::Mass, 1.0),
        "g" => (Quantity::Mass, 1e-3),
        "N/mm" | "n/mm" | "kN/m" => (Quantity::Rate, 1e3),
        "N/cm" => (Quantity::Rate, 1e2),
        "lbf/in" | "lb/in" => (Quantity::Rate, 4.448_221_615_260_5 / 0.0254),
        "mm/mm" | "m/m" | "-" => (Quantity::Strain, 1.0),
        // Angles stay in degrees: rig tables are read at the UI edge.
        "deg" | "°" | "degree" | "degrees" => (Quantity::Other, 1.0),
        "text" | "label" => (Quantity::Text, 1.0),
        _ => return None,
    };
    Some(Unit { symbol: t.to_string(), quantity, to_si })
}

/// What a column's name says it measures.
fn quantity_of_name(name: &str) -> Option<Quantity> {
    let n = name.to_lowercase();
    let has = |keys: &[&str]| keys.iter().any(|k| n.contains(k));
    // English, German, French, Spanish, Italian, Portuguese, Dutch, Scandinavian, Polish,
    // Russian, Chinese and Japanese names of the columns a tensile tester writes.
    if has(&[
        "time",
        "zeit",
        "tiempo",
        "temps",
        "durée",
        "duree",
        "tempo",
        "tijd",
        "tid",
        "czas",
        "время",
        "时间",
        "時間",
        "秒",
    ]) {
        Some(Quantity::Time)
    } else if has(&[
        "strain",
        "dehnung",
        "应变",
        "déformation",
        "deformación",
        "deformazione",
        "töjning",
        "odkształcenie",
        "деформация",
        "ひずみ",
    ]) {
        Some(Quantity::Strain)
    } else if has(&[
        "force",
        "load",
        "kraft",
        "fuerza",
        "carga",
        "charge",
        "effort",
        "forza",
        "força",
        "kracht",
        "belasting",
        "siła",
        "sila",
        "сила",
        "нагрузка",
        "力",
        "荷",
    ]) {
        Some(Quantity::Force)
    } else if has(&[
        "length",
        "länge",
        "longueur",
        "longitud",
        "lunghezza",
        "comprimento",
        "lengte",
        "längd",
        "длина",
        "长度",
    ]) {
        Some(Quantity::Length)
    } else if has(&[
        "ext",
        "displ",
        "position",
        "elong",
        "stroke",
        "crosshead",
        "travel",
        "weg",
        "dehnweg",
        "verlängerung",
        "déplacement",
        "deplacement",
        "allong",
        "desplazamiento",
        "alargamiento",
        "spostamento",
        "allungamento",
        "deslocamento",
        "alongamento",
        "verplaatsing",
        "verlenging",
        "förlängning",
        "forlengelse",
        "forskydning",
        "przemieszczenie",
        "wydłużenie",
        "перемещение",
        "удлинение",
        "变位",
        "変位",
        "伸び",
        "位移",
        "伸长",
        "变形",
    ]) {
        Some(Quantity::Extension)
    } else if has(&["rate", "stiffness", "federrate", "steifigkeit", "raideur", "rigidez", "rigidezza", "刚度"]) {
        // Last: a "strain rate" or a "load rate" stays what it was.
        Some(Quantity::Rate)
    } else {
        None
    }
}

/// A unit given inside a name: `Force [N]`, `Time (s)`, `Kraft / N`, `Zeit in s`.
fn unit_in_name(name: &str) -> Option<Unit> {
    if let Some(open) = name.rfind(['[', '(']) {
        return parse_unit(&name[open..]);
    }
    let n = name.trim();
    [" / ", " in ", " en ", " em ", " i ", " w ", " в ", ", "]
        .iter()
        .find_map(|sep| n.rsplit_once(sep).filter(|(head, _)| !head.trim().is_empty()).and_then(|(_, u)| parse_unit(u)))
}

/// One imported column, in SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Column {
    pub name: String,
    pub unit: Option<Unit>,
    pub quantity: Quantity,
    /// Numbers in SI (NaN in a text column).
    pub values: Vec<f64>,
    /// The cells of a text column (empty for numeric columns).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub text: Vec<String>,
}

/// An imported table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table {
    pub columns: Vec<Column>,
    /// 1-based line numbers of rows that could not be read (the first [`MAX_LISTED_SKIPS`]).
    pub rows_skipped: Vec<usize>,
    /// How many rows could not be read in all.
    pub rows_skipped_count: usize,
    /// Line number of the first data row.
    pub first_data_line: usize,
    pub delimiter: char,
    /// `utf-8`, `utf-8 (BOM)`, `gbk` or `latin-1` (of the header).
    pub encoding: String,
    pub decimal_comma: bool,
    /// 1-based line number of each row that was read.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub lines: Vec<usize>,
    /// Where the table came from (a file's path), for messages; empty when read from memory.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub source: String,
}

/// A column a reader of tables looks for (a catalogue's rate, a patient table's body mass): the
/// names it is known by (compared without the unit part, case-insensitively; a one-letter name
/// is compared as written, so `d` is a wire and `D` a coil).
pub(crate) struct Field {
    pub what: &'static str,
    pub names: &'static [&'static str],
}

/// A column's name without its unit: `Free length (mm)` → `Free length`.
pub(crate) fn bare(name: &str) -> &str {
    name.find(['(', '[']).map_or(name, |i| &name[..i]).trim()
}

impl Field {
    pub fn matches(&self, name: &str) -> bool {
        let b = bare(name);
        self.names.iter().any(|n| if n.chars().count() == 1 { b == *n } else { b.to_lowercase() == n.to_lowercase() })
    }

    /// The table's column for this field, if it has one.
    pub fn find(&self, t: &Table) -> Option<usize> {
        t.columns.iter().position(|c| self.matches(&c.name))
    }
}

impl Table {
    /// The column of field `f`, if the table has one; with `want`, its unit must be one of that
    /// quantity (a column without a unit is refused, naming the unit to add).
    pub(crate) fn field(&self, f: &Field, want: Option<Quantity>) -> Result<Option<usize>> {
        let origin = self.origin();
        let Some(i) = f.find(self) else { return Ok(None) };
        let c = &self.columns[i];
        if let Some(q) = want {
            match &c.unit {
                None => {
                    return Err(CoreError::Import(format!(
                        "{origin}the {} column \"{}\" has no unit: give it in the header, e.g. \"{} ({})\"",
                        f.what,
                        c.name,
                        bare(&c.name),
                        match q {
                            Quantity::Rate => "N/mm",
                            Quantity::Force => "N",
                            Quantity::Mass => "kg",
                            _ => "mm",
                        }
                    )));
                }
                Some(u) => {
                    let ok = u.quantity == q
                        || (q == Quantity::Length && matches!(u.quantity, Quantity::Extension | Quantity::Length));
                    if !ok {
                        return Err(CoreError::Import(format!(
                            "{origin}the {} column \"{}\" is in {}, not a unit of {}",
                            f.what,
                            c.name,
                            u.symbol,
                            q.name()
                        )));
                    }
                }
            }
        }
        Ok(Some(i))
    }

    /// [`Table::field`] for a column the reader cannot do without.
    pub(crate) fn need(&self, f: &Field, want: Quantity) -> Result<usize> {
        self.field(f, Some(want))?.ok_or_else(|| {
            CoreError::Import(format!(
                "{}no {} column (named {}); the columns are {}",
                self.origin(),
                f.what,
                f.names.iter().take(3).map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", "),
                self.describe_columns()
            ))
        })
    }
}

impl Table {
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.values.len())
    }

    /// The column chosen by a name (exact, then case-insensitive substring) or a 0-based index.
    pub fn column(&self, sel: &str) -> Result<usize> {
        let sel = sel.trim();
        if let Ok(i) = sel.parse::<usize>() {
            return if i < self.columns.len() {
                Ok(i)
            } else {
                Err(CoreError::Import(format!(
                    "column {i} does not exist (the table has {} columns)",
                    self.columns.len()
                )))
            };
        }
        let lower = sel.to_lowercase();
        self.columns
            .iter()
            .position(|c| c.name == sel)
            .or_else(|| self.columns.iter().position(|c| c.name.to_lowercase().contains(&lower)))
            .ok_or_else(|| {
                let names: Vec<&str> = self.columns.iter().map(|c| c.name.as_str()).collect();
                CoreError::Import(format!("no column named `{sel}` (columns: {})", names.join(", ")))
            })
    }

    /// The first column measuring `q`.
    pub fn find(&self, q: Quantity) -> Option<usize> {
        self.columns.iter().position(|c| c.quantity == q)
    }

    /// The line of the file that row `r` was read from (1-based).
    pub fn line_of(&self, r: usize) -> usize {
        self.lines.get(r).copied().unwrap_or(self.first_data_line + r)
    }

    /// `FILE: ` for messages, or nothing for a table read from memory.
    pub fn origin(&self) -> String {
        if self.source.is_empty() { String::new() } else { format!("{}: ", self.source) }
    }

    /// The columns as the importer saw them: `0 "Time" (s, time), 1 "Weg" (mm, extension), …`.
    pub fn describe_columns(&self) -> String {
        self.columns
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let unit = c.unit.as_ref().map_or("no unit".to_string(), |u| u.symbol.clone());
                format!("{i} \"{}\" ({unit}, {})", c.name, c.quantity.name())
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl Quantity {
    /// The name used in messages.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Time => "time",
            Quantity::Extension => "extension",
            Quantity::Length => "length",
            Quantity::Force => "force",
            Quantity::Strain => "strain",
            Quantity::Rate => "rate",
            Quantity::Mass => "mass",
            Quantity::Other => "other",
            Quantity::Text => "text",
        }
    }

    /// The plausible range of a value in SI, for cells (`None`: not checked).
    fn plausible(self) -> Option<crate::limits::Kind> {
        use crate::limits::Kind;
        match self {
            Quantity::Time => Some(Kind::Time),
            Quantity::Extension | Quantity::Length => Some(Kind::Length),
            Quantity::Force => Some(Kind::Force),
            Quantity::Strain => Some(Kind::Ratio),
            Quantity::Rate => Some(Kind::Stiffness),
            Quantity::Mass => Some(Kind::Mass),
            Quantity::Other => Some(Kind::Large),
            Quantity::Text => None,
        }
    }
}

/// Decodes header bytes: UTF-8 (BOM stripped), else GBK, else Latin-1.
fn decode(bytes: &[u8]) -> (String, &'static str) {
    if let Some(rest) = bytes.strip_prefix(b"\xEF\xBB\xBF") {
        return (String::from_utf8_lossy(rest).into_owned(), "utf-8 (BOM)");
    }
    if let Ok(s) = std::str::from_utf8(bytes) {
        return (s.to_string(), "utf-8");
    }
    let (s, _, had_errors) = encoding_rs::GBK.decode(bytes);
    if !had_errors {
        return (s.into_owned(), "gbk");
    }
    let (s, _, _) = encoding_rs::WINDOWS_1252.decode(bytes);
    (s.into_owned(), "latin-1")
}

/// Splits a line on `delim`, honouring double quotes; fields are trimmed and unquoted, and
/// trailing empty fields dropped. Returns the number of fields before that.
fn split_fields(line: &str, delim: char, out: &mut Vec<String>) -> usize {
    out.clear();
    let mut field = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '"' {
            if quoted && chars.peek() == Some(&'"') {
                field.push('"');
                chars.next();
            } else {
                quoted = !quoted;
            }
        } else if c == delim && !quoted {
            out.push(field.trim().to_string());
            field.clear();
        } else {
            field.push(c);
        }
    }
    out.push(field.trim().to_string());
    let raw = out.len();
    // Trailing empty columns.
    while out.len() > 1 && out.last().is_some_and(|f| f.is_empty()) {
        out.pop();
    }
    raw
}

/// Parses a number, with a decimal comma when `decimal_comma`. Thousands separators are
/// understood where they cannot be mistaken: `1.234,5` (with a decimal comma), `1,234.5`,
/// `1 234,5`, `1'234.5`; a Unicode minus sign too.
fn parse_number(field: &str, decimal_comma: bool) -> Option<f64> {
    let f = field.trim();
    if f.is_empty() {
        return None;
    }
    let plain = if decimal_comma { !f.contains(',') } else { true };
    let v = match plain.then(|| f.parse::<f64>().ok()).flatten() {
        Some(v) => v,
        None => {
            let mut t: String =
                f.chars().filter(|c| !matches!(c, ' ' | '\'' | '\u{a0}' | '\u{202f}' | '\u{2009}')).collect();
            t = t.replace('\u{2212}', "-");
            if decimal_comma {
                if t.contains(',') {
                    t = t.replace('.', "").replace(',', ".");
                }
            } else if t.contains('.') {
                t = t.replace(',', "");
            }
            // Letters other than an exponent are not numbers (`inf`, `NaN` are refused below).
            t.parse::<f64>().ok()?
        }
    };
    v.is_finite().then_some(v)
}

fn is_comment(line: &str) -> bool {
    let t = line.trim_start();
    t.starts_with('#') || t.starts_with("//") || t.starts_with(';')
}

/// The widest row read: a line of more cells is not a data row (and the error says so).
pub const MAX_COLUMNS: usize = 4096;

/// The set of a row's text cells, any width: the first 64 columns in a word (no allocation for
/// the usual table), the rest in further words, kept without trailing zero words so that equal
/// sets compare and hash equal.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
struct Mask {
    lo: u64,
    hi: Vec<u64>,
}

impl Mask {
    fn set(&mut self, i: usize) {
        if i < 64 {
            self.lo |= 1 << i;
        } else {
            let w = i / 64 - 1;
            if self.hi.len() <= w {
                self.hi.resize(w + 1, 0);
            }
            self.hi[w] |= 1 << (i % 64);
        }
    }

    fn get(&self, i: usize) -> bool {
        if i < 64 { self.lo & (1 << i) != 0 } else { self.hi.get(i / 64 - 1).is_some_and(|w| w & (1 << (i % 64)) != 0) }
    }

    /// The cells before `n`.
    fn prefix(&self, n: usize) -> Mask {
        let keep = |w: u64, start: usize| {
            if n <= start {
                0
            } else if n - start >= 64 {
                w
            } else {
                w & ((1u64 << (n - start)) - 1)
            }
        };
        let mut hi: Vec<u64> = self.hi.iter().enumerate().map(|(k, w)| keep(*w, 64 * (k + 1))).collect();
        while hi.last() == Some(&0) {
            hi.pop();
        }
        Mask { lo: keep(self.lo, 0), hi }
    }

    /// No cell at or after `n`.
    fn none_from(&self, n: usize) -> bool {
        self.prefix(n) == *self
    }

    fn count(&self) -> u32 {
        self.lo.count_ones() + self.hi.iter().map(|w| w.count_ones()).sum::<u32>()
    }
}

/// The fields of a data row: numbers (NaN for text cells) and the mask of text cells, or `None`
/// when the line is not a data row (fewer than two numbers, more text than numbers, an empty
/// cell, or more than [`MAX_COLUMNS`] columns).
fn parse_row(line: &str, delim: char, decimal_comma: bool, buf: &mut Vec<String>) -> Option<(Vec<f64>, Mask, usize)> {
    let raw = split_fields(line, delim, buf);
    if buf.len() < 2 || buf.len() > MAX_COLUMNS {
        return None;
    }
    let mut mask = Mask::default();
    let mut numbers = 0;
    let mut out = Vec::with_capacity(buf.len());
    for (i, f) in buf.iter().enumerate() {
        match parse_number(f, decimal_comma) {
            Some(v) => {
                numbers += 1;
                out.push(v);
            }
            // An empty cell is a missing number.
            None if f.is_empty() => out.push(f64::NAN),
            None => {
                mask.set(i);
                out.push(f64::NAN);
            }
        }
    }
    (numbers >= 2 && numbers * 2 >= buf.len()).then_some((out, mask, raw))
}

/// Whether a row of `len` cells (`raw` with its trailing empty ones) with text mask `m` belongs
/// to a table of `ncols` columns with text mask `text_mask`: trailing cells may be empty, but
/// must be there (a row cut short is not read).
fn fits(len: usize, raw: usize, m: &Mask, ncols: usize, text_mask: &Mask) -> bool {
    if len > ncols || len == 0 || raw < ncols {
        return false;
    }
    *m == text_mask.prefix(len) && text_mask.none_from(len)
}

/// Options of [`import_reader`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ImportOptions {
    /// Force a delimiter instead of detecting it.
    pub delimiter: Option<char>,
}

/// Chooses the delimiter and decimal separator that read the most lines of the head as data rows
/// with one consistent number of columns.
/// The most common row shape (columns, text mask) among the head's data rows.
fn modal_shape(
    lines: &[&str],
    delim: char,
    comma: bool,
    buf: &mut Vec<String>,
) -> Option<((usize, Mask), (usize, i64))> {
    let mut counts = std::collections::HashMap::new();
    for l in lines.iter().take(400) {
        if let Some((r, mask, _)) = parse_row(l, delim, comma, buf) {
            *counts.entry((r.len(), mask)).or_insert(0usize) += 1;
        }
    }
    let ((n0, m0), count) = counts
        .iter()
        .max_by_key(|((c, m), n)| (**n, *c, std::cmp::Reverse(m.clone())))
        .map(|(k, v)| (k.clone(), *v))?;
    // Rows whose last cells are empty come out shorter: the table is as wide as the longest row
    // that agrees with the commonest one on its text columns.
    let width = counts
        .iter()
        .filter(|((c, m), _)| *c >= n0 && m.prefix(n0) == m0 && m.none_from(n0))
        .map(|((c, _), _)| *c)
        .max()
        .unwrap_or(n0);
    let total = counts
        .iter()
        .filter(|((c, m), _)| m.prefix((*c).min(width)) == m0.prefix((*c).min(width)))
        .map(|(_, n)| *n)
        .sum::<usize>();
    // Ties between readings (`0,5;1,5` is two cells with a decimal comma, or `0`, `5;1`, `5`
    // with a comma delimiter) go to the one with more numbers and fewer text cells per row.
    let numeric = width as i64 - 2 * m0.count() as i64;
    Some(((width, m0), (total.max(count), numeric)))
}

/// A reading of the head: (rows read, numbers per row), delimiter, decimal comma, (width, text mask).
type Reading = ((usize, i64), char, bool, (usize, Mask));

fn detect_format(lines: &[&str]) -> Option<(char, bool, (usize, Mask))> {
    let mut best: Option<Reading> = None;
    let mut buf = Vec::new();
    for (delim, comma) in [(',', false), (';', false), (';', true), ('\t', false), ('\t', true), (',', true)] {
        if let Some((shape, n)) = modal_shape(lines, delim, comma, &mut buf) {
            // Prefer the point as decimal separator on a tie.
            if best.as_ref().is_none_or(|b| n > b.0) {
                best = Some((n, delim, comma, shape));
            }
        }
    }
    best.filter(|b| b.0.0 > 0).map(|b| (b.1, b.2, b.3))
}

/// Imports a table from a reader. The first [`HEAD_BYTES`] are searched for the header and the
/// first data rows; the rest streams, so a huge file of garbage fails fast with a clear error.
/// The delimiter, whether the decimal mark is a comma, and the rows' shape (columns, which hold
/// text): as given, or detected from the head's lines.
fn table_shape(lines: &[&str], opts: &ImportOptions) -> Result<(char, bool, (usize, Mask))> {
    Ok(match opts.delimiter {
        Some(d) => {
            let mut buf = Vec::new();
            let shape = modal_shape(lines, d, d != ',', &mut buf).map(|s| s.0);
            (d, d != ',', shape.ok_or_else(|| CoreError::Import(format!("no data rows with delimiter {d:?}")))?)
        }
        None => detect_format(lines).ok_or_else(|| {
            let widest = lines
                .iter()
                .map(|l| [',', ';', '\t'].iter().map(|d| l.matches(*d).count() + 1).max().unwrap_or(1))
                .max()
                .unwrap_or(0);
            let too_wide = if widest > MAX_COLUMNS {
                format!(" (rows of more than {MAX_COLUMNS} columns are not read; this file has rows of {widest})")
            } else {
                String::new()
            };
            CoreError::Import(format!(
                "no rows of numbers found in the first {} lines: not a table of test data{too_wide}",
                lines.len()
            ))
        })?,
    })
}

/// The columns named and given units from the rows `above` the data (the non-blank,
/// non-comment lines just above it), each with the quantity its unit or name says.
fn header_columns(above: &[&str], delim: char, ncols: usize, text_mask: &Mask, buf: &mut Vec<String>) -> Vec<Column> {
    // Names and units rows: the non-blank, non-comment lines just above the data.
    let mut names: Vec<String> = (0..ncols).map(|i| format!("column {i}")).collect();
    let mut units: Vec<Option<Unit>> = vec![None; ncols];
    let header: Vec<&str> =
        above.iter().rev().filter(|l| !l.trim().is_empty() && !is_comment(l)).take(2).copied().collect();
    let mut have_names = false;
    for h in header {
        split_fields(h, delim, buf);
        if buf.len() < ncols.min(2) {
            continue;
        }
        let parsed: Vec<Option<Unit>> = buf.iter().map(|f| parse_unit(f)).collect();
        let unit_count = parsed.iter().filter(|u| u.is_some()).count();
        if unit_count * 2 >= ncols && units.iter().all(|u| u.is_none()) {
            for (i, u) in parsed.into_iter().enumerate().take(ncols) {
                units[i] = u;
            }
        } else if !have_names {
            for (i, f) in buf.iter().enumerate().take(ncols) {
                if !f.is_empty() {
                    names[i] = f.clone();
                }
            }
            have_names = true;
        }
    }
    (0..ncols)
        .map(|i| {
            let unit = units[i].clone().or_else(|| unit_in_name(&names[i]));
            let by_name = quantity_of_name(&names[i]);
            let quantity = if text_mask.get(i) {
                Quantity::Text
            } else {
                match (&unit, by_name) {
                    // A column of numbers under a `text` unit holds numbers, not labels.
                    (Some(u), _) if u.quantity == Quantity::Text => Quantity::Other,
                    // A length unit on a column named as a length is a length, not an extension.
                    (Some(u), Some(Quantity::Length)) if u.quantity == Quantity::Extension => Quantity::Length,
                    (Some(u), _) => u.quantity,
                    (None, Some(q)) => q,
                    (None, None) => Quantity::Other,
                }
            };
            Column { name: names[i].clone(), unit, quantity, values: Vec::new(), text: Vec::new() }
        })
        .collect()
}

pub fn import_reader<R: Read>(reader: R, opts: &ImportOptions) -> Result<Table> {
    let mut reader = BufReader::with_capacity(1 << 16, reader);
    let mut head = Vec::new();
    (&mut reader)
        .take(HEAD_BYTES as u64)
        .read_to_end(&mut head)
        .map_err(|e| CoreError::Import(format!("could not read the data: {e}")))?;
    if head.is_empty() {
        return Err(CoreError::Import("the file is empty".into()));
    }
    // Keep the head to whole lines; the partial last line is carried over to the stream.
    let full = head.len() == HEAD_BYTES;
    let cut = if full { head.iter().rposition(|&b| b == b'\n').map_or(0, |p| p + 1) } else { head.len() };
    let carry = head.split_off(cut);
    let (text, encoding) = decode(&head);
    let lines: Vec<&str> = text.split('\n').map(|l| l.strip_suffix('\r').unwrap_or(l)).collect();
    let (delim, decimal_comma, (ncols, text_mask)) = table_shape(&lines, opts)?;
    let mut buf = Vec::new();
    let first = lines
        .iter()
        .position(|l| {
            parse_row(l, delim, decimal_comma, &mut buf)
                .is_some_and(|(r, m, raw)| fits(r.len(), raw, &m, ncols, &text_mask))
        })
        .ok_or_else(|| CoreError::Import("no data rows found".into()))?;

    let mut columns = header_columns(&lines[..first], delim, ncols, &text_mask, &mut buf);
    let mut skipped = Vec::new();
    let mut skipped_count = 0usize;
    let mut line_numbers = Vec::new();
    let scale: Vec<(f64, Option<crate::limits::Kind>)> =
        columns.iter().map(|c| (c.unit.as_ref().map_or(1.0, |u| u.to_si), c.quantity.plausible())).collect();
    let mut push_row = |line_no: usize, line: &str, columns: &mut Vec<Column>, buf: &mut Vec<String>| -> Result<()> {
        if line.trim().is_empty() || is_comment(line) {
            return Ok(());
        }
        let parsed =
            parse_row(line, delim, decimal_comma, buf).filter(|(r, m, raw)| fits(r.len(), *raw, m, ncols, &text_mask));
        // A number beyond any plausible value of its column (`1e308 N`) makes the row unreadable.
        let plausible = |r: &[f64]| {
            r.iter().zip(&scale).all(|(v, (to_si, kind))| v.is_nan() || kind.is_none_or(|k| k.holds(v * to_si)))
        };
        match parsed {
            Some((r, _, _)) if plausible(&r) => {
                let n = r.len();
                for (i, c) in columns.iter_mut().enumerate() {
                    // Cells missing at the end of a row are empty.
                    let v = if i < n { r[i] } else { f64::NAN };
                    c.values.push(v * scale[i].0);
                    if text_mask.get(i) {
                        c.text.push(buf.get(i).cloned().unwrap_or_default());
                    }
                }
                line_numbers.push(line_no);
            }
            _ => {
                skipped_count += 1;
                if skipped.len() < MAX_LISTED_SKIPS {
                    skipped.push(line_no);
                }
                let good = columns.first().map_or(0, |c| c.values.len());
                if skipped_count > 1000 && skipped_count > good {
                    return Err(CoreError::Import(format!(
                        "mostly unreadable: {skipped_count} rows could not be read against {good} that could (first bad row at line {})",
                        skipped.first().copied().unwrap_or(line_no)
                    )));
                }
            }
        }
        Ok(())
    };
    // The head holds whole lines; when it was full, the rest of the file streams after it.
    let head_lines = if text.ends_with('\n') { lines.len() - 1 } else { lines.len() };
    for (i, l) in lines.iter().enumerate().take(head_lines).skip(first) {
        push_row(i + 1, l, &mut columns, &mut buf)?;
    }
    if full {
        let mut rest = std::io::Cursor::new(carry).chain(reader);
        let mut line_no = head_lines;
        let mut raw = Vec::new();
        loop {
            raw.clear();
            let n = rest
                .read_until(b'\n', &mut raw)
                .map_err(|e| CoreError::Import(format!("could not read the data: {e}")))?;
            if n == 0 {
                break;
            }
            line_no += 1;
            let l = String::from_utf8_lossy(&raw);
            push_row(line_no, l.trim_end_matches(['\n', '\r']), &mut columns, &mut buf)?;
        }
    }
    Ok(Table {
        columns,
        rows_skipped: skipped,
        rows_skipped_count: skipped_count,
        first_data_line: first + 1,
        delimiter: delim,
        encoding: encoding.to_string(),
        decimal_comma,
        lines: line_numbers,
        source: String::new(),
    })
}

/// Imports a file (see [`import_reader`]).
pub fn import_file(path: &Path, opts: &ImportOptions) -> Result<Table> {
    // Metadata first: opening a FIFO would block, and a device never ends.
    let (f, _) = crate::io::fs::open_regular_file(path, MAX_FILE_BYTES, "a data file")?;
    let mut t = import_reader(f, opts).map_err(|e| match e {
        CoreError::Import(m) => CoreError::Import(format!("{}: {m}", path.display())),
        other => other,
    })?;
    t.source = path.display().to_string();
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> Table {
        import_reader(text.as_bytes(), &ImportOptions::default()).unwrap()
    }

    /// A multi-channel export wider than 64 columns (issue 21 §4), with a text column past the
    /// 64th: every column read, the text one as text.
    #[test]
    fn tables_wider_than_64_columns_are_read() {
        let width = 100;
        let mut text = String::new();
        let names: Vec<String> = (0..width).map(|i| if i == 70 { "Note".into() } else { format!("ch{i}") }).collect();
        text.push_str(&names.join(","));
        text.push('\n');
        for r in 0..20 {
            let row: Vec<String> =
                (0..width).map(|i| if i == 70 { format!("run{r}") } else { format!("{}", r * 1000 + i) }).collect();
            text.push_str(&row.join(","));
            text.push('\n');
        }
        let t = table(&text);
        assert_eq!(t.columns.len(), width);
        assert_eq!(t.columns[0].values.len(), 20);
        assert_eq!(t.columns[99].values[3], 3099.0);
        assert_eq!(t.columns[70].quantity, Quantity::Text);
        assert_eq!(t.columns[70].text[2], "run2");
        // Wider than the limit: refused, naming it.
        let wide: Vec<String> = (0..MAX_COLUMNS + 10).map(|i| i.to_string()).collect();
        let wide = format!("{}\n{}\n", wide.join(","), wide.join(","));
        let e = import_reader(wide.as_bytes(), &ImportOptions::default()).unwrap_err().to_string();
        assert!(e.contains(&MAX_COLUMNS.to_string()), "{e}");
    }

    #[test]
    fn masks_of_any_width_compare_by_their_cells() {
        let mut a = Mask::default();
        a.set(3);
        a.set(130);
        assert!(a.get(130) && a.get(3) && !a.get(64));
        assert_eq!(a.count(), 2);
        assert_eq!(a.prefix(100), {
            let mut m = Mask::default();
            m.set(3);
            m
        });
        assert!(a.none_from(131) && !a.none_from(130));
    }

    #[test]
    fn names_units_quotes_and_si() {
        let t = table(
            "\r\nTime,Extension,Load\r\n(s),(mm),(kN)\r\n\"0.0\",\"1.5\",\"0.002\"\r\n\"0.1\",\"2.5\",\"0.004\"\r\n",
        );
        assert_eq!(t.rows(), 2);
        assert_eq!(t.columns[1].quantity, Quantity::Extension);
        assert_eq!(t.columns[1].values, vec![0.0015, 0.0025]);
        assert_eq!(t.columns[2].values, vec![2.0, 4.0]);
        assert_eq!(t.first_data_line, 4);
        assert!(t.rows_skipped.is_empty());
    }

    #[test]
    fn semicolons_decimal_commas_and_units_in_names() {
        let t = table(
            "# exported 2026-01-01\nSample: band 3\nZeit [min];Weg [mm];Kraft [N];\n0,5;1,25;3,5;\n1,0;2,5;7,0;\n",
        );
        assert!(t.decimal_comma);
        assert_eq!(t.delimiter, ';');
        assert_eq!(t.columns.len(), 3, "trailing empty column dropped");
        assert_eq!(t.columns[0].values, vec![30.0, 60.0]);
        assert_eq!(t.columns[1].values, vec![0.00125, 0.0025]);
        assert_eq!(t.column("kraft").unwrap(), 2);
        assert_eq!(t.column("2").unwrap(), 2);
        assert!(t.column("9").is_err());
    }

    #[test]
    fn bad_rows_are_reported_by_line() {
        let t = table("t\tx\tF\ns\tmm\tN\n0\t0\t0\n1\tabc\t2\n2\t2\n3\t3\t3\n");
        assert_eq!(t.rows(), 2);
        assert_eq!(t.rows_skipped, vec![4, 5]);
        assert_eq!(t.rows_skipped_count, 2);
    }

    #[test]
    fn gbk_and_latin1_headers() {
        // 时间,位移,力 in GBK.
        let mut bytes = vec![0xCA, 0xB1, 0xBC, 0xE4, b',', 0xCE, 0xBB, 0xD2, 0xC6, b',', 0xC1, 0xA6, b'\n'];
        bytes.extend_from_slice(b"(s),(mm),(N)\n0,1,2\n1,2,3\n");
        let t = import_reader(&bytes[..], &ImportOptions::default()).unwrap();
        assert_eq!(t.encoding, "gbk");
        assert_eq!(t.columns[0].name, "时间");
        let latin = b"Dur\xe9e;Allongement;Force\ns;mm;N\n0;1;2\n";
        let t = import_reader(&latin[..], &ImportOptions::default()).unwrap();
        assert!(t.encoding == "latin-1" || t.encoding == "gbk");
        assert_eq!(t.rows(), 1);
    }

    #[test]
    fn text_columns_are_kept() {
        let t = table("type,seq,phi1,phi3,elbow\nA,D1,90,110,12.5\nA,D1,90,90,13.0\nB,U2,45,30,x\n");
        assert_eq!(t.rows(), 2);
        assert_eq!(t.columns[0].quantity, Quantity::Text);
        assert_eq!(t.columns[1].text, vec!["D1", "D1"]);
        assert_eq!(t.columns[4].values, vec![12.5, 13.0]);
        assert_eq!(t.rows_skipped, vec![4]);
    }

    #[test]
    fn malformed_inputs_give_errors() {
        assert!(import_reader(&b""[..], &ImportOptions::default()).is_err());
        assert!(import_reader(&b"hello\nworld\n"[..], &ImportOptions::default()).is_err());
        assert!(import_reader(&b"\x00\x01\x02\xff\xfe"[..], &ImportOptions::default()).is_err());
    }
}
