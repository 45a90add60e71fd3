//! Import of tables as tensile testers, DAQ software, spreadsheets and clinics' databases export
//! them: leading blank lines and header blocks, a names row and a units row, quoted numbers, `,`
//! `;` or tab delimiters, decimal commas, UTF-8 with or without BOM, GBK or Latin-1 headers,
//! comment lines and trailing empty columns. Shared by every reader of tables: the tensile
//! records, the rig readings, the spring catalogues and the patient tables.
//!
//! **One header grammar.** A header cell names a column and may give its unit, written as
//! `name (unit)`, `name [unit]`, `name {unit}`, `name/unit`, `name / unit`, `name in unit`,
//! `name, unit`, `name_unit` or `name-unit`, in any case, or in a units row under the names
//! ([`split_header`]). Names are compared as words ([`words`]: `body mass`, `body_mass` and
//! `BodyMass` are one name). The units each quantity takes are [`Quantity::units`].
//!
//! **The header is found by its words**, not by the types of the first rows: it is the row of
//! names (no cell a number) that the most rows of numbers follow. Every line after it is a row;
//! a cell that is empty or not a number is kept as such ([`Column::cell`]), so a column no reader
//! uses never decides whether a row is read. Only a line that is no row at all (one cell in a
//! table of several, or more cells than the header names) is left out here, with its line.

use std::collections::BTreeMap;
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
/// The widest row read: a line of more cells is not a data row (and the error says so).
pub const MAX_COLUMNS: usize = 4096;
/// The longest cell kept as written where a number belongs (longer ones are cut, for messages).
const MAX_KEPT_CELL: usize = 64;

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

/// A unit token without the brackets and quotes around it.
fn trim_token(token: &str) -> &str {
    token.trim().trim_matches(|c| matches!(c, '(' | ')' | '[' | ']' | '{' | '}' | '"' | '\'')).trim()
}

/// A unit as written, case and all (`mN` is not `MN`).
fn unit_exact(t: &str) -> Option<(Quantity, f64)> {
    Some(match t {
        "s" | "sec" | "secs" | "second" | "seconds" | "sek" | "sekunden" | "seg" | "segundos" | "secondes"
        | "sekund" | "с" | "秒" => (Quantity::Time, 1.0),
        "ms" => (Quantity::Time, 1e-3),
        "min" | "mins" | "minute" | "minutes" => (Quantity::Time, 60.0),
        "h" | "hr" | "hour" | "hours" => (Quantity::Time, 3600.0),
        "mm" | "мм" | "毫米" => (Quantity::Extension, 1e-3),
        "m" => (Quantity::Extension, 1.0),
        "cm" => (Quantity::Extension, 1e-2),
        "µm" | "um" | "μm" => (Quantity::Extension, 1e-6),
        "in" | "inch" | "inches" => (Quantity::Extension, 0.0254),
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
        "kgf/mm" => (Quantity::Rate, 9.806_65e3),
        "kgf/cm" => (Quantity::Rate, 9.806_65e2),
        "N/cm" => (Quantity::Rate, 1e2),
        "lbf/in" | "lb/in" => (Quantity::Rate, 4.448_221_615_260_5 / 0.0254),
        "mm/mm" | "m/m" | "-" => (Quantity::Strain, 1.0),
        // Angles stay in degrees: rig tables are read at the UI edge.
        "deg" | "°" | "degree" | "degrees" => (Quantity::Other, 1.0),
        "text" | "label" => (Quantity::Text, 1.0),
        _ => return None,
    })
}

/// Parses a unit token such as `(mm)`, `[N]`, `kN`, `%`, `min`, in any case (`MM`, `Kg`, `KGF`);
/// `mN` only as written (in capitals it would be meganewtons).
pub fn parse_unit(token: &str) -> Option<Unit> {
    let t = trim_token(token);
    let lower = t.to_lowercase();
    let found = unit_exact(t).or_else(|| if lower == "mn" { None } else { unit_exact(&lower) }).or_else(|| {
        // The capitalised forms the exact table does not hold.
        match lower.as_str() {
            "n" => unit_exact("N"),
            "dan" => unit_exact("daN"),
            "kn/m" => unit_exact("kN/m"),
            "n/cm" => unit_exact("N/cm"),
            _ => None,
        }
    })?;
    Some(Unit { symbol: t.to_string(), quantity: found.0, to_si: found.1 })
}

/// A unit token Poise knows but does not take, and why (`lb` as a mass).
pub fn refused_unit(token: &str) -> Option<&'static str> {
    match trim_token(token).to_lowercase().as_str() {
        "lb" | "lbs" | "pound" | "pounds" => Some(
            "lb is not taken as a mass or a force: tables use it for a pound of mass in one place and for a \
             pound-force (lbf) in another; give masses in kg or g, forces in N or lbf",
        ),
        "oz" | "ounce" | "ounces" => {
            Some("oz is not taken: an ounce is a mass or a force by context; give masses in kg or g, forces in N")
        }
        _ => None,
    }
}

impl Quantity {
    /// The units a column of this quantity may be given in (every reader takes the same).
    pub fn units(self) -> &'static str {
        match self {
            Quantity::Extension | Quantity::Length => "m, cm, mm, in",
            Quantity::Force => "N, kN, kgf, lbf",
            Quantity::Time => "s, min, ms",
            Quantity::Mass => "kg, g",
            Quantity::Rate => "N/m, N/mm, kgf/mm, lbf/in",
            Quantity::Strain => "%, mm/mm",
            Quantity::Other => "deg",
            Quantity::Text => "text",
        }
    }

    /// The unit a header would give a column of this quantity in, for messages.
    pub fn example_unit(self) -> &'static str {
        match self {
            Quantity::Rate => "N/mm",
            Quantity::Force => "N",
            Quantity::Mass => "kg",
            Quantity::Time => "s",
            Quantity::Strain => "%",
            _ => "mm",
        }
    }

    /// Whether a unit of quantity `u` measures this quantity (a length unit measures an
    /// extension and an absolute length alike).
    pub fn takes(self, u: Quantity) -> bool {
        u == self
            || (matches!(self, Quantity::Length | Quantity::Extension)
                && matches!(u, Quantity::Extension | Quantity::Length))
    }
}

/// A header cell read by the one grammar.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct HeaderCell {
    /// The name without its unit (`Free length` of `Free length (mm)`).
    pub name: String,
    /// The unit, where one Poise reads is given.
    pub unit: Option<Unit>,
    /// A unit written that Poise does not take (`stone`, `lb`), as written.
    pub unit_written: Option<String>,
    /// Whether the unit was split off the end of the name (`force_n`, `time-s`): a name that is
    /// itself a field's name (`F_n`) is then read whole.
    pub suffix: bool,
}

/// Whether a token is written like a unit (short, one word), known or not.
fn unit_like(t: &str) -> bool {
    let t = trim_token(t);
    !t.is_empty() && t.chars().count() <= 12 && !t.contains(char::is_whitespace)
}

/// A header cell split into its name and unit: `name (unit)`, `name [unit]`, `name {unit}`,
/// `name/unit`, `name / unit`, `name in unit`, `name, unit`, `name_unit`, `name-unit`, any case.
pub fn split_header(cell: &str) -> HeaderCell {
    let s = cell.trim();
    let with = |name: &str, unit: &str, suffix: bool| {
        let known = parse_unit(unit);
        let written = (known.is_none() && unit_like(unit)).then(|| trim_token(unit).to_string());
        HeaderCell { name: name.trim().to_string(), unit: known, unit_written: written, suffix }
    };
    // A bracketed group: the last one, or any whose contents are a unit (`Force [N] (ch 2)`).
    for (open, close) in [('(', ')'), ('[', ']'), ('{', '}')] {
        if s.ends_with(close)
            && let Some(i) = s.rfind(open)
            && !s[..i].trim().is_empty()
        {
            return with(&s[..i], &s[i + open.len_utf8()..s.len() - close.len_utf8()], false);
        }
    }
    if let Some(i) = s.find(['(', '[', '{'])
        && let Some(j) = s[i..].find([')', ']', '}'])
        && parse_unit(&s[i + 1..i + j]).is_some()
    {
        let name = format!("{} {}", s[..i].trim(), s[i + j + 1..].trim());
        return with(&name, &s[i + 1..i + j], false);
    }
    let known = |u: &str| parse_unit(u).is_some() || refused_unit(u).is_some();
    for sep in [" / ", " in ", ", ", " en ", " em ", " i ", " w ", " в "] {
        if let Some((head, unit)) = s.rsplit_once(sep)
            && !head.trim().is_empty()
            && known(unit)
        {
            return with(head, unit, false);
        }
    }
    // `Extension/mm`, `rate/N/mm`: the first slash after which a unit follows.
    for (i, _) in s.match_indices('/') {
        if !s[..i].trim().is_empty() && known(&s[i + 1..]) {
            return with(&s[..i], &s[i + 1..], false);
        }
    }
    if let Some(i) = s.rfind(['_', '-'])
        && !s[..i].trim().is_empty()
        && known(&s[i + 1..])
    {
        return with(&s[..i], &s[i + 1..], true);
    }
    HeaderCell { name: s.to_string(), ..Default::default() }
}

/// A name as words: lower case, `_`, `-` and `.` as spaces, camel case split (`BodyMass`,
/// `body_mass` and `Body mass` are all `body mass`).
pub fn words(name: &str) -> String {
    let mut out = String::with_capacity(name.len() + 4);
    let mut prev_lower = false;
    for c in name.chars() {
        if c == '_' || c == '-' || c == '.' || c.is_whitespace() {
            out.push(' ');
            prev_lower = false;
            continue;
        }
        if c.is_uppercase() && prev_lower {
            out.push(' ');
        }
        prev_lower = c.is_lowercase();
        out.extend(c.to_lowercase());
    }
    out.split_whitespace().collect::<Vec<_>>().join(" ")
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

/// One imported column, in SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Column {
    /// The header cell as written.
    pub name: String,
    /// The name without its unit, as [`split_header`] reads it.
    #[serde(default)]
    pub bare: String,
    pub unit: Option<Unit>,
    /// A unit written in the header that Poise does not take (`stone`, `lb`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unit_written: Option<String>,
    /// Whether the unit came off the end of the name (`force_n`).
    #[serde(default, skip)]
    pub(crate) suffix_unit: bool,
    pub quantity: Quantity,
    /// Numbers in SI (NaN where a cell is empty or not a number).
    pub values: Vec<f64>,
    /// Every cell as written, for a column of labels (empty for columns of numbers).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub text: Vec<String>,
    /// In a column of numbers, the cells that are not a plausible number, by row: as written,
    /// and whether they read as a number (one beyond any plausible value of the column).
    #[serde(default, skip)]
    pub odd: BTreeMap<usize, (String, bool)>,
}

/// A cell of a column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell<'a> {
    Empty,
    /// A number, in SI.
    Number(f64),
    /// Text (or a number beyond any plausible value), as written.
    Text(&'a str),
}

impl Column {
    fn new(name: &str) -> Column {
        let h = split_header(name);
        Column {
            name: name.to_string(),
            bare: h.name,
            unit: h.unit,
            unit_written: h.unit_written,
            suffix_unit: h.suffix,
            quantity: Quantity::Other,
            values: Vec::new(),
            text: Vec::new(),
            odd: BTreeMap::new(),
        }
    }

    /// Cell `r`.
    pub fn cell(&self, r: usize) -> Cell<'_> {
        let v = self.values.get(r).copied().unwrap_or(f64::NAN);
        if let Some(s) = self.text.get(r) {
            return if v.is_finite() {
                Cell::Number(v)
            } else if s.is_empty() {
                Cell::Empty
            } else {
                Cell::Text(s)
            };
        }
        if v.is_finite() {
            return Cell::Number(v);
        }
        match self.odd.get(&r) {
            Some((s, _)) => Cell::Text(s),
            None => Cell::Empty,
        }
    }

    /// The number in row `r` (SI): `None` for an empty cell; for one that is not a plausible
    /// number, why (`` `3O` is not a number: the letter O for a zero? ``).
    pub fn number(&self, r: usize) -> std::result::Result<Option<f64>, String> {
        match self.cell(r) {
            Cell::Number(v) => Ok(Some(v)),
            Cell::Empty => Ok(None),
            Cell::Text(s) => Err(self.why_not_a_number(r, s)),
        }
    }

    fn why_not_a_number(&self, r: usize, s: &str) -> String {
        if self.odd.get(&r).is_some_and(|(_, number)| *number) {
            let what = self.quantity.plausible().map_or("value", |k| k.range().3);
            return format!("`{s}` is beyond any plausible {what}");
        }
        let guess: String = s
            .chars()
            .map(|c| match c {
                'O' | 'o' => '0',
                'l' | 'I' => '1',
                c => c,
            })
            .collect();
        if guess != s && parse_number(&guess, false).or_else(|| parse_number(&guess, true)).is_some() {
            let letter = if s.contains(['O', 'o']) { "the letter O for a zero" } else { "the letter l or I for a one" };
            format!("`{s}` is not a number: {letter}?")
        } else {
            format!("`{s}` is not a number")
        }
    }

    /// Cell `r` as a label: its text as written, or its number (`12`); `None` when empty.
    pub fn label(&self, r: usize) -> Option<String> {
        if let Some(s) = self.text.get(r) {
            return (!s.is_empty()).then(|| s.clone());
        }
        match self.cell(r) {
            Cell::Empty => None,
            Cell::Text(s) => Some(s.to_string()),
            Cell::Number(v) => Some(crate::limits::show_rounded(v / self.unit.as_ref().map_or(1.0, |u| u.to_si), 12)),
        }
    }

    /// Renames the column (`--columns phi1=Winkel`): its unit stays.
    pub fn rename(&mut self, name: &str) {
        self.name = name.to_string();
        self.bare = name.to_string();
        self.suffix_unit = false;
    }

    /// Gives the column `unit`, rescaling its numbers from the unit they were read in.
    pub fn set_unit(&mut self, unit: Unit) {
        let old = self.unit.as_ref().map_or(1.0, |u| u.to_si);
        for v in &mut self.values {
            *v = *v / old * unit.to_si;
        }
        if !matches!(unit.quantity, Quantity::Extension | Quantity::Length)
            || !matches!(self.quantity, Quantity::Length)
        {
            self.quantity = unit.quantity;
        }
        self.unit = Some(unit);
        self.unit_written = None;
        self.suffix_unit = false;
    }
}

/// A row of a table that a reader left out, and why.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct LeftOut {
    pub line: usize,
    pub reason: String,
}

/// A unit a reader took for a column whose header gives none, and why (the output says so).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct UnitAssumed {
    pub column: String,
    pub unit: String,
    pub why: String,
}

/// An imported table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table {
    pub columns: Vec<Column>,
    /// 1-based line numbers of lines after the header that are no row of the table (the first
    /// [`MAX_LISTED_SKIPS`]).
    pub rows_skipped: Vec<usize>,
    /// Why each of [`Table::rows_skipped`] is none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub skipped_reasons: Vec<String>,
    /// How many rows could not be read in all.
    pub rows_skipped_count: usize,
    /// Line number of the first data row.
    pub first_data_line: usize,
    /// Line number of the row of names, where the table has one.
    #[serde(default)]
    pub header_line: Option<usize>,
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
/// names it is known by, compared as [`words`] without the unit; a one-letter name is compared as
/// written, so `d` is a wire and `D` a coil.
#[derive(Debug, Clone, Copy)]
pub struct Field {
    pub what: &'static str,
    pub names: &'static [&'static str],
}

impl Field {
    fn named(&self, name: &str) -> bool {
        let w = words(name);
        self.names.iter().any(|n| if n.chars().count() == 1 { name.trim() == *n } else { w == words(n) })
    }

    /// Whether column `c` is this field: by its name without the unit, or by its whole name
    /// where the unit came off its end (`F_n` is a max load, not an `F` in newtons).
    pub fn matches(&self, c: &Column) -> bool {
        self.named(&c.bare) || (c.suffix_unit && self.named(&c.name))
    }

    /// The table's columns for this field.
    fn all(&self, t: &Table) -> Vec<usize> {
        (0..t.columns.len()).filter(|&i| self.matches(&t.columns[i])).collect()
    }

    /// The table's column for this field, if it has one (the first, where several name it:
    /// [`Table::field`] refuses those).
    pub fn find(&self, t: &Table) -> Option<usize> {
        self.all(t).first().copied()
    }
}

impl Table {
    /// The column of field `f`, if the table has one; two columns naming it are refused, with
    /// both. With `want`, its unit must be one of that quantity: a column without a unit, or
    /// with one Poise does not take, is refused, naming the column and the units it takes.
    pub fn field(&self, f: &Field, want: Option<Quantity>) -> Result<Option<usize>> {
        let all = f.all(self);
        if all.len() > 1 {
            let named: Vec<&str> = all.iter().map(|&i| self.columns[i].name.as_str()).collect();
            return Err(CoreError::Import(format!(
                "{}two columns give the {}: \"{}\": keep one",
                self.origin(),
                f.what,
                named.join("\", \"")
            )));
        }
        let Some(&i) = all.first() else { return Ok(None) };
        if let Some(q) = want {
            // Matched by its whole name only (`F_n`): the "unit" off its end is part of the name.
            let c = &self.columns[i];
            self.unit_check(i, f.what, q, c.suffix_unit && !f.named(&c.bare))?;
        }
        Ok(Some(i))
    }

    /// The unit of column `i` (the `what` of a reader) is one of quantity `q`.
    pub fn check_unit(&self, i: usize, what: &str, q: Quantity) -> Result<()> {
        self.unit_check(i, what, q, false)
    }

    fn unit_check(&self, i: usize, what: &str, q: Quantity, no_unit: bool) -> Result<()> {
        let c = &self.columns[i];
        let unit = if no_unit { None } else { c.unit.as_ref() };
        match (unit, &c.unit_written) {
            (Some(u), _) => {
                if q.takes(u.quantity) {
                    Ok(())
                } else {
                    Err(CoreError::Import(format!(
                        "{}the {what} column \"{}\" is in {}, not a unit of {} ({})",
                        self.origin(),
                        c.name,
                        u.symbol,
                        q.name(),
                        q.units()
                    )))
                }
            }
            (None, Some(w)) => Err(CoreError::Import(format!(
                "{}the {what} column \"{}\": {}",
                self.origin(),
                c.name,
                refused_unit(w).map_or_else(
                    || format!("`{w}` is not a unit of {} that Poise reads (it takes {})", q.name(), q.units()),
                    str::to_string
                )
            ))),
            _ => Err(CoreError::NoUnit {
                origin: self.origin(),
                what: what.to_string(),
                column: c.name.clone(),
                example: format!("{} ({})", if no_unit { &c.name } else { &c.bare }, q.example_unit()),
                units: q.units().to_string(),
            }),
        }
    }

    /// [`Table::field`] for a column the reader cannot do without.
    pub fn need(&self, f: &Field, want: Quantity) -> Result<usize> {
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

    /// The rows the table's reader left out, with their reasons.
    pub fn skipped(&self) -> Vec<LeftOut> {
        self.rows_skipped
            .iter()
            .enumerate()
            .map(|(k, &line)| LeftOut {
                line,
                reason: self
                    .skipped_reasons
                    .get(k)
                    .cloned()
                    .unwrap_or_else(|| "the line is no row of the table".into()),
            })
            .collect()
    }

    /// Gives the columns the units named in `units` (a column's name or the quantity it
    /// measures, and a unit): `extension` = `mm`.
    pub fn apply_units(&mut self, units: &[(String, String)]) -> Result<()> {
        for (key, symbol) in units {
            let unit = match parse_unit(symbol) {
                Some(u) => u,
                None => {
                    let why = refused_unit(symbol)
                        .map_or_else(|| format!("`{symbol}` is not a unit Poise reads"), str::to_string);
                    return Err(CoreError::Import(format!("the unit for `{key}`: {why}")));
                }
            };
            let k = words(key);
            let i = self
                .columns
                .iter()
                .position(|c| words(&c.bare) == k || words(&c.name) == k)
                .or_else(|| self.columns.iter().position(|c| c.quantity.name() == k && c.quantity != Quantity::Other))
                .or_else(|| self.columns.iter().position(|c| quantity_of_name(&c.bare).is_some_and(|q| q.name() == k)))
                .ok_or_else(|| {
                    CoreError::Import(format!(
                        "{}no column `{key}` to give the unit {symbol} (the columns are {})",
                        self.origin(),
                        self.describe_columns()
                    ))
                })?;
            let c = &self.columns[i];
            if let Some(written) = c.unit.as_ref().map(|u| u.symbol.clone()).or_else(|| c.unit_written.clone()) {
                return Err(CoreError::Import(format!(
                    "{}the column \"{}\" gives its unit ({written}) in the header: a unit is given separately only for a \
                     column without one; where the header's unit is wrong, correct the header",
                    self.origin(),
                    c.name
                )));
            }
            if let Some(q) = quantity_of_name(&c.bare)
                && !q.takes(unit.quantity)
                && !(q == Quantity::Extension && unit.quantity == Quantity::Strain)
            {
                return Err(CoreError::Import(format!(
                    "{}the column \"{}\" holds {} by its name, and {symbol} is not a unit of {} ({})",
                    self.origin(),
                    c.name,
                    q.name(),
                    q.name(),
                    q.units()
                )));
            }
            self.columns[i].set_unit(unit);
        }
        Ok(())
    }
}

impl Table {
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.values.len())
    }

    /// The column chosen by a name (exact, then as words, then a case-insensitive substring)
    /// or a 0-based index.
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
        let w = words(sel);
        self.columns
            .iter()
            .position(|c| c.name == sel)
            .or_else(|| self.columns.iter().position(|c| words(&c.bare) == w))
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

    /// Every column measuring `q`.
    pub fn find_all(&self, q: Quantity) -> Vec<usize> {
        (0..self.columns.len()).filter(|&i| self.columns[i].quantity == q).collect()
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

/// A comment line: `#`, `//`, or `;` where `;` is not the delimiter (a semicolon table's row
/// may start with an empty cell, as a units row under a label column does).
fn is_comment(line: &str, delim: char) -> bool {
    let t = line.trim_start();
    t.starts_with('#') || t.starts_with("//") || (delim != ';' && t.starts_with(';'))
}

/// Options of [`import_reader`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ImportOptions {
    /// Force a delimiter instead of detecting it.
    pub delimiter: Option<char>,
    /// Units for columns whose header gives none (or another): a column's name, or the quantity
    /// it measures (`extension`), and a unit (`mm`).
    pub units: Vec<(String, String)>,
}

/// How a line of the head reads under one delimiter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum LineKind {
    /// Blank or a comment.
    Blank,
    /// Two cells or more, one of them a number.
    Data,
    /// Two names or more, no number.
    Names,
    /// Mostly units, no number (`s;mm;N`).
    Units,
    /// One cell, or one name.
    Other,
}

#[derive(Debug, Clone, Copy)]
struct LineInfo {
    kind: LineKind,
    /// Cells with the trailing empty ones.
    raw: usize,
    /// Cells without them.
    width: usize,
    nonempty: usize,
    numbers: usize,
    texts: usize,
}

fn classify(line: &str, delim: char, comma: bool, buf: &mut Vec<String>) -> LineInfo {
    let blank = LineInfo { kind: LineKind::Blank, raw: 0, width: 0, nonempty: 0, numbers: 0, texts: 0 };
    if line.trim().is_empty() || is_comment(line, delim) {
        return blank;
    }
    let raw = split_fields(line, delim, buf);
    let width = buf.len();
    let (mut nonempty, mut numbers, mut units) = (0, 0, 0);
    for f in buf.iter().filter(|f| !f.is_empty()) {
        nonempty += 1;
        if parse_number(f, comma).is_some() {
            numbers += 1;
        } else if parse_unit(f).is_some() || refused_unit(f).is_some() {
            units += 1;
        }
    }
    let kind = if raw < 2 || width > MAX_COLUMNS {
        LineKind::Other
    } else if numbers > 0 {
        LineKind::Data
    } else if units * 2 >= nonempty && nonempty > 0 {
        LineKind::Units
    } else if nonempty >= 2 {
        LineKind::Names
    } else {
        LineKind::Other
    };
    LineInfo { kind, raw, width, nonempty, numbers, texts: nonempty - numbers }
}

/// How well a format reads the head: rows of one width, their numbers, minus their text cells.
type FormatScore = (usize, usize, i64);

/// The delimiter and decimal separator that read the most lines of the head as rows of numbers
/// of one width (more numbers, then fewer text cells, on a tie; the decimal point first).
fn detect_format(lines: &[&str], opts: &ImportOptions) -> Option<(char, bool)> {
    let candidates: Vec<(char, bool)> = match opts.delimiter {
        Some(d) => vec![(d, d != ',')],
        None => vec![(',', false), (';', false), (';', true), ('\t', false), ('\t', true), (',', true)],
    };
    let mut best: Option<(FormatScore, (char, bool))> = None;
    let mut buf = Vec::new();
    for (delim, comma) in candidates {
        let mut by_width: std::collections::HashMap<usize, (usize, usize, usize)> = Default::default();
        for l in lines.iter().take(400) {
            let info = classify(l, delim, comma, &mut buf);
            if info.kind == LineKind::Data {
                let e = by_width.entry(info.raw).or_default();
                e.0 += 1;
                e.1 += info.numbers;
                e.2 += info.texts;
            }
        }
        let Some((_, &(rows, numbers, texts))) = by_width.iter().max_by_key(|(w, (n, num, _))| (*n, *num, **w)) else {
            continue;
        };
        let score = (rows, numbers, -(texts as i64));
        if best.as_ref().is_none_or(|b| score > b.0) {
            best = Some((score, (delim, comma)));
        }
    }
    best.map(|b| b.1)
}

/// Where the table is in the head: its row of names (if any), its units row (if any) and its
/// first row. The row of names is the one the most rows of numbers follow, with a name for
/// most columns (so neither a metadata line nor a row of labels in the data is taken for it).
fn locate(infos: &[LineInfo]) -> Option<(Option<usize>, Option<usize>, usize)> {
    let sig: Vec<usize> = (0..infos.len()).filter(|&i| infos[i].kind != LineKind::Blank).collect();
    let mut data_before = vec![0usize; sig.len() + 1];
    for (p, &i) in sig.iter().enumerate() {
        data_before[p + 1] = data_before[p] + usize::from(infos[i].kind == LineKind::Data);
    }
    let mut widths: std::collections::HashMap<usize, usize> = Default::default();
    for &i in &sig {
        if infos[i].kind == LineKind::Data {
            *widths.entry(infos[i].width).or_default() += 1;
        }
    }
    let width = widths.iter().max_by_key(|(w, n)| (**n, **w)).map_or(1, |(w, _)| *w).max(1);
    let mut best: Option<(f64, usize, Option<usize>, usize)> = None;
    for (pos, &h) in sig.iter().enumerate() {
        if infos[h].kind != LineKind::Names {
            continue;
        }
        let mut p = pos + 1;
        let units = (p < sig.len() && infos[sig[p]].kind == LineKind::Units).then(|| sig[p]);
        if units.is_some() {
            p += 1;
        }
        if p >= sig.len() || infos[sig[p]].kind != LineKind::Data {
            continue;
        }
        let end = (p + 200).min(sig.len());
        let share = (data_before[end] - data_before[p]) as f64 / (end - p) as f64;
        let cover = (infos[h].nonempty as f64 / width as f64).min(1.0);
        let score = share * cover;
        if best.as_ref().is_none_or(|b| score > b.0) {
            best = Some((score, h, units, sig[p]));
        }
    }
    if let Some((_, h, units, first)) = best {
        return Some((Some(h), units, first));
    }
    let p = sig.iter().position(|&i| infos[i].kind == LineKind::Data)?;
    let units = (p > 0 && infos[sig[p - 1]].kind == LineKind::Units).then(|| sig[p - 1]);
    Some((None, units, sig[p]))
}

/// The columns named and given units from the row of names and the units row, each with the
/// quantity its unit or name says; a column of labels where most of its cells in the head's
/// rows are text.
fn header_columns(
    lines: &[&str],
    (header, units_row, first): (Option<usize>, Option<usize>, usize),
    delim: char,
    comma: bool,
    buf: &mut Vec<String>,
) -> Vec<Column> {
    let mut names: Vec<String> = Vec::new();
    if let Some(h) = header {
        split_fields(lines[h], delim, buf);
        names = buf.clone();
    }
    let mut units: Vec<(Option<Unit>, Option<String>)> = Vec::new();
    if let Some(u) = units_row {
        split_fields(lines[u], delim, buf);
        units = buf.iter().map(|f| (parse_unit(f), refused_unit(f).map(|_| trim_token(f).to_string()))).collect();
    }
    // The width: the names, or the widest row of the head's commonest shape.
    let mut counts = vec![(0usize, 0usize); 0];
    let mut widths: std::collections::HashMap<usize, usize> = Default::default();
    for l in lines.iter().skip(first).take(400) {
        let info = classify(l, delim, comma, buf);
        if matches!(info.kind, LineKind::Blank | LineKind::Other) {
            continue;
        }
        *widths.entry(info.width).or_default() += 1;
        if counts.len() < buf.len() {
            counts.resize(buf.len(), (0, 0));
        }
        for (k, f) in buf.iter().enumerate() {
            if f.is_empty() {
                continue;
            }
            if parse_number(f, comma).is_some() {
                counts[k].0 += 1;
            } else {
                counts[k].1 += 1;
            }
        }
    }
    let modal = widths.iter().max_by_key(|(w, n)| (**n, **w)).map_or(0, |(w, _)| *w);
    let ncols = names.len().max(modal).max(2);
    (0..ncols)
        .map(|i| {
            let name = names.get(i).filter(|n| !n.is_empty()).cloned().unwrap_or_else(|| format!("column {i}"));
            let mut c = Column::new(&name);
            if let Some((u, refused)) = units.get(i)
                && (u.is_some() || refused.is_some())
            {
                c.unit = u.clone();
                c.unit_written = refused.clone();
                c.suffix_unit = false;
            }
            let (numbers, texts) = counts.get(i).copied().unwrap_or((0, 0));
            let by_name = quantity_of_name(&c.bare);
            c.quantity = match (&c.unit, by_name) {
                // A column of numbers under a `text` unit holds numbers, not labels.
                (Some(u), _) if u.quantity == Quantity::Text => {
                    if texts >= numbers {
                        Quantity::Text
                    } else {
                        Quantity::Other
                    }
                }
                // A length unit on a column named as a length is a length, not an extension.
                (Some(u), Some(Quantity::Length)) if u.quantity == Quantity::Extension => Quantity::Length,
                (Some(u), _) => u.quantity,
                (None, _) if texts > numbers => Quantity::Text,
                (None, Some(q)) => q,
                (None, None) => Quantity::Other,
            };
            c
        })
        .collect()
}

/// What the rows are read into: the columns, the lines left out, and the fail-fast count.
struct Rows {
    columns: Vec<Column>,
    scale: Vec<(f64, Option<crate::limits::Kind>)>,
    lines: Vec<usize>,
    skipped: Vec<usize>,
    reasons: Vec<String>,
    skipped_count: usize,
    /// Rows without a number in any column of numbers (with the lines left out): a file of
    /// garbage after a few good lines stops early.
    dead: usize,
    delim: char,
    comma: bool,
}

impl Rows {
    fn skip(&mut self, line_no: usize, reason: String) {
        self.skipped_count += 1;
        self.dead += 1;
        if self.skipped.len() < MAX_LISTED_SKIPS {
            self.skipped.push(line_no);
            self.reasons.push(reason);
        }
    }

    fn push(&mut self, line_no: usize, line: &str, buf: &mut Vec<String>) -> Result<()> {
        if line.trim().is_empty() || is_comment(line, self.delim) {
            return Ok(());
        }
        let ncols = self.columns.len();
        let raw = split_fields(line, self.delim, buf);
        if raw < 2 {
            self.skip(line_no, format!("one cell where the table has {ncols} columns: no row of the table"));
        } else if buf.len() > ncols {
            self.skip(line_no, format!("{} cells where the table has {ncols} columns", buf.len()));
        } else {
            let r = self.lines.len();
            let mut any = false;
            for (i, c) in self.columns.iter_mut().enumerate() {
                let f = buf.get(i).map_or("", String::as_str);
                let v = parse_number(f, self.comma);
                if c.quantity == Quantity::Text {
                    c.values.push(v.unwrap_or(f64::NAN));
                    c.text.push(f.to_string());
                    continue;
                }
                let (to_si, kind) = self.scale[i];
                match v.map(|v| v * to_si) {
                    Some(si) if kind.is_none_or(|k| k.holds(si)) => {
                        any = true;
                        c.values.push(si);
                    }
                    other => {
                        c.values.push(f64::NAN);
                        if !f.is_empty() {
                            let kept: String = f.chars().take(MAX_KEPT_CELL).collect();
                            c.odd.insert(r, (kept, other.is_some()));
                        }
                    }
                }
            }
            self.lines.push(line_no);
            if !any && self.columns.iter().any(|c| c.quantity != Quantity::Text) {
                self.dead += 1;
            }
        }
        let good = self.lines.len();
        if self.dead > 1000 && self.dead > good {
            return Err(CoreError::Import(format!(
                "mostly unreadable: {} lines without a number against {good} rows read (first line left out: {})",
                self.dead,
                self.skipped.first().copied().unwrap_or(line_no)
            )));
        }
        Ok(())
    }
}

/// Imports a table from a reader. The first [`HEAD_BYTES`] are searched for the header and the
/// first data rows; the rest streams, so a huge file of garbage fails fast with a clear error.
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
    let no_rows = || {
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
        CoreError::Import(format!("no rows of numbers found in the first {} lines: not a table{too_wide}", lines.len()))
    };
    let (delim, comma) = detect_format(&lines, opts).ok_or_else(no_rows)?;
    let mut buf = Vec::new();
    let infos: Vec<LineInfo> = lines.iter().map(|l| classify(l, delim, comma, &mut buf)).collect();
    let place = locate(&infos).ok_or_else(no_rows)?;
    let columns = header_columns(&lines, place, delim, comma, &mut buf);
    let first = place.2;
    let scale = columns.iter().map(|c| (c.unit.as_ref().map_or(1.0, |u| u.to_si), c.quantity.plausible())).collect();
    let mut rows = Rows {
        columns,
        scale,
        lines: Vec::new(),
        skipped: Vec::new(),
        reasons: Vec::new(),
        skipped_count: 0,
        dead: 0,
        delim,
        comma,
    };
    // The head holds whole lines; when it was full, the rest of the file streams after it.
    let head_lines = if text.ends_with('\n') { lines.len() - 1 } else { lines.len() };
    for (i, l) in lines.iter().enumerate().take(head_lines).skip(first) {
        rows.push(i + 1, l, &mut buf)?;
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
            rows.push(line_no, l.trim_end_matches(['\n', '\r']), &mut buf)?;
        }
    }
    let mut columns = rows.columns;
    // Columns past the named ones that hold nothing at all.
    while columns.len() > 2
        && columns.last().is_some_and(|c| {
            c.name.starts_with("column ")
                && c.values.iter().all(|v| v.is_nan())
                && c.odd.is_empty()
                && c.text.iter().all(String::is_empty)
        })
    {
        columns.pop();
    }
    let mut table = Table {
        columns,
        rows_skipped: rows.skipped,
        skipped_reasons: rows.reasons,
        rows_skipped_count: rows.skipped_count,
        first_data_line: first + 1,
        header_line: place.0.map(|h| h + 1),
        delimiter: delim,
        encoding: encoding.to_string(),
        decimal_comma: comma,
        lines: rows.lines,
        source: String::new(),
    };
    table.apply_units(&opts.units)?;
    Ok(table)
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
        // Every line with two cells or more is a row; a reader says which of its cells it
        // cannot use (`abc`, the missing third), by line.
        let t = table("t\tx\tF\ns\tmm\tN\n0\t0\t0\n1\tabc\t2\n2\t2\n3\t3\t3\n9\n");
        assert_eq!(t.rows(), 4);
        assert_eq!(t.line_of(1), 4);
        assert_eq!(t.columns[1].number(1).unwrap_err(), "`abc` is not a number");
        assert_eq!(t.columns[2].number(2), Ok(None));
        assert_eq!(t.columns[1].number(3), Ok(Some(0.003)));
        assert_eq!(t.rows_skipped, vec![7]);
        assert_eq!(t.rows_skipped_count, 1);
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
        assert_eq!(t.rows(), 3);
        assert_eq!(t.columns[0].quantity, Quantity::Text);
        assert_eq!(t.columns[1].text, vec!["D1", "D1", "U2"]);
        assert_eq!(t.columns[4].values[..2], [12.5, 13.0]);
        assert_eq!(t.columns[4].number(2).unwrap_err(), "`x` is not a number");
        assert_eq!(t.columns[1].label(2).as_deref(), Some("U2"));
    }

    /// Issue 37 §1: one grammar for a name and its unit, in any case.
    #[test]
    fn every_spelling_of_a_unit_in_a_header() {
        for cell in [
            "Extension (mm)",
            "Extension [mm]",
            "Extension {mm}",
            "Extension/mm",
            "Extension / mm",
            "Extension in mm",
            "extension_mm",
            "extension-mm",
            "EXTENSION (MM)",
            "Extension, mm",
        ] {
            let h = split_header(cell);
            assert_eq!(words(&h.name), "extension", "{cell}");
            let u = h.unit.unwrap_or_else(|| panic!("{cell}: no unit"));
            assert_eq!((u.quantity, u.to_si), (Quantity::Extension, 1e-3), "{cell}");
        }
        let h = split_header("force_kn");
        assert_eq!((h.name.as_str(), h.unit.unwrap().to_si), ("force", 1e3));
        let h = split_header("initial tension / N");
        assert_eq!((h.name.as_str(), h.unit.unwrap().quantity), ("initial tension", Quantity::Force));
        let h = split_header("body mass in kg");
        assert_eq!((h.name.as_str(), h.unit.unwrap().quantity), ("body mass", Quantity::Mass));
        let h = split_header("mass (lb)");
        assert!(h.unit.is_none() && h.unit_written.as_deref() == Some("lb"));
        assert!(refused_unit("lb").unwrap().contains("kg"));
        assert_eq!(split_header("extension").unit, None);
        for (n, w) in [("BodyMass", "body mass"), ("body_mass", "body mass"), ("Body mass", "body mass")] {
            assert_eq!(words(n), w);
        }
        assert_eq!(parse_unit("mN").unwrap().to_si, 1e-3);
        assert!(parse_unit("MN").is_none(), "meganewtons are not millinewtons");
    }

    /// Issue 37 §5: a column nobody reads, with text in some rows and numbers or nothing in
    /// others, drops no row; the header is found by its words even where the first row's cell
    /// is the odd one.
    #[test]
    fn unused_columns_never_drop_a_row() {
        let t = table("part,k (N/mm),finish\nA,1.5,zinc\nB,2.0,\nC,2.5,3\nD,3.0,black\n");
        assert_eq!(t.rows(), 4);
        assert!(t.rows_skipped.is_empty(), "{:?}", t.rows_skipped);
        assert_eq!(t.header_line, Some(1));
        let t = table("part,k (N/mm),finish\nA,1.5,3\nB,2.0,zinc\nC,2.5,\n");
        assert_eq!(t.rows(), 3);
        assert_eq!(t.header_line, Some(1));
        let k = t.column("k").unwrap();
        assert_eq!(t.columns[k].values, vec![1500.0, 2000.0, 2500.0]);
    }

    /// A semicolon table's units row under a label column starts with `;`: a row, not a comment.
    #[test]
    fn a_semicolon_units_row_with_an_empty_first_cell_is_read() {
        let t = table("plane;alpha;e;run\n;deg;kgf;\nP1;135;1,5;D1\nP1;130;1,6;D1\n");
        let e = t.column("e").unwrap();
        assert_eq!(t.columns[e].unit.as_ref().unwrap().symbol, "kgf");
        assert!((t.columns[e].values[0] - 1.5 * 9.806_65).abs() < 1e-12);
        // `;` stays a comment where it is not the delimiter.
        let t = table("; exported\nt (s),F (N)\n0,1\n1,2\n");
        assert_eq!(t.rows(), 2);
    }

    /// `--units` gives a unit to a column without one; a header's own unit is not overridden,
    /// and a unit of another quantity than the name says is refused.
    #[test]
    fn given_units_never_override_a_header() {
        let opts = |k: &str, u: &str| ImportOptions { units: vec![(k.into(), u.into())], ..Default::default() };
        let text = "time (s),extension,Force in kN\n0,0,0.001\n1,1,0.002\n";
        let e = import_reader(text.as_bytes(), &opts("force", "N")).unwrap_err().to_string();
        assert!(e.contains("gives its unit (kN) in the header"), "{e}");
        let e = import_reader("w (lb),x\n1,2\n3,4\n".as_bytes(), &opts("w", "kg")).unwrap_err().to_string();
        assert!(e.contains("gives its unit (lb)"), "{e}");
        let e = import_reader(text.as_bytes(), &opts("extension", "N")).unwrap_err().to_string();
        assert!(e.contains("N is not a unit of extension"), "{e}");
        let t = import_reader(text.as_bytes(), &opts("extension", "mm")).unwrap();
        assert_eq!(t.columns[1].values, vec![0.0, 0.001]);
    }

    #[test]
    fn malformed_inputs_give_errors() {
        assert!(import_reader(&b""[..], &ImportOptions::default()).is_err());
        assert!(import_reader(&b"hello\nworld\n"[..], &ImportOptions::default()).is_err());
        assert!(import_reader(&b"\x00\x01\x02\xff\xfe"[..], &ImportOptions::default()).is_err());
    }
}
