//! Printed-against-computed tables and their Markdown/CSV rendering.

use super::data::Printed;
#[cfg(test)]
use crate::io::format::fmt_sig;

/// How a computed value compares with the printed one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Mark {
    /// Rounds to the printed value.
    Agrees,
    /// Only truncation (not rounding) gives the printed value.
    Truncated,
    /// Differs beyond the printed precision.
    Differs,
    /// Nothing printed, or nothing computed yet.
    NotCompared,
}

impl Mark {
    /// Compares `computed` with `printed` at the printed precision.
    pub fn of(printed: Option<&Printed>, computed: Option<f64>) -> Mark {
        match (printed, computed) {
            (Some(p), Some(c)) if p.agrees_rounded(c) => Mark::Agrees,
            (Some(p), Some(c)) if p.agrees_truncated(c) => Mark::Truncated,
            (Some(_), Some(_)) => Mark::Differs,
            _ => Mark::NotCompared,
        }
    }
    /// The mark in a Markdown table (`ok`, `trunc`, `**DIFF**`, empty).
    pub fn symbol(self) -> &'static str {
        match self {
            Mark::Agrees => "ok",
            Mark::Truncated => "trunc",
            Mark::Differs => "**DIFF**",
            Mark::NotCompared => "",
        }
    }
    /// The mark in a CSV file (`ok`, `truncated`, `DIFF`, empty).
    pub fn csv(self) -> &'static str {
        match self {
            Mark::Agrees => "ok",
            Mark::Truncated => "truncated",
            Mark::Differs => "DIFF",
            Mark::NotCompared => "",
        }
    }
}

/// One quantity: printed, capdem's value, and optional further columns.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Row {
    /// Unique key of the quantity (the golden file's, e.g. `rupture_over_r/0.01%/44-11`).
    pub key: String,
    /// Human-readable name of the quantity.
    pub label: String,
    /// Unit of the printed and computed values (`-` for none).
    pub unit: String,
    /// The thesis's printed value, if any.
    pub printed: Option<Printed>,
    /// capdem's value with the project's conventions, in `unit`.
    pub capdem: Option<f64>,
    /// The value under the reading that reproduces the print (or the closest tried).
    pub thesis_reading: Option<f64>,
    /// Further columns, named in [`Table::extra_columns`]; `None` prints "pending".
    pub extras: Vec<Option<f64>>,
    /// The printed value is a choice or an input with no computed counterpart ("—", not "pending").
    pub no_counterpart: bool,
}

impl Row {
    /// A row with nothing printed or computed yet.
    pub fn new(key: impl Into<String>, label: impl Into<String>, unit: impl Into<String>) -> Self {
        Row {
            key: key.into(),
            label: label.into(),
            unit: unit.into(),
            printed: None,
            capdem: None,
            thesis_reading: None,
            extras: Vec::new(),
            no_counterpart: false,
        }
    }
    /// Sets the printed value.
    pub fn printed(mut self, p: Printed) -> Self {
        self.printed = Some(p);
        self
    }
    /// Sets capdem's value, in `unit`.
    pub fn capdem(mut self, v: f64) -> Self {
        self.capdem = Some(v);
        self
    }
    /// How capdem's value compares with the printed one.
    pub fn mark(&self) -> Mark {
        Mark::of(self.printed.as_ref(), self.capdem)
    }
    /// How the thesis-reading value compares with the printed one.
    pub fn reading_mark(&self) -> Mark {
        Mark::of(self.printed.as_ref(), self.thesis_reading)
    }
    /// (capdem − printed)/printed.
    pub fn relative_difference(&self) -> Option<f64> {
        match (&self.printed, self.capdem) {
            (Some(p), Some(c)) if p.value != 0.0 => Some((c - p.value) / p.value),
            _ => None,
        }
    }
}

/// A golden table: one output file pair `paper/tables/<id>.{md,csv}`.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Table {
    /// File stem of the output (e.g. `table_3_1_materials`).
    pub id: String,
    /// Title, the Markdown heading.
    pub title: String,
    /// Where in the thesis the printed values are (section, table).
    pub source: String,
    /// Name of the thesis-reading column (what convention it uses), if the table has one.
    pub reading_column: Option<String>,
    /// Names of the further columns ([`Row::extras`]).
    pub extra_columns: Vec<String>,
    /// One row per quantity.
    pub rows: Vec<Row>,
    /// Notes printed under the Markdown table.
    pub notes: Vec<String>,
}

/// Columns whose empty cells await another module (the Young–Laplace solver, the impact
/// runs) print "pending"; empty cells elsewhere are not applicable ("—").
pub fn is_pending_column(name: &str) -> bool {
    name.contains("Young-Laplace") || name.contains("impact run")
}

impl Table {
    /// The rows whose capdem value differs from the print or only agrees by truncation.
    pub fn disagreements(&self) -> Vec<&Row> {
        self.rows
            .iter()
            .filter(|r| r.mark() == Mark::Differs || r.mark() == Mark::Truncated)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn marks_follow_printed_precision() {
        let p = Printed::parse("0.366").unwrap();
        assert_eq!(Mark::of(Some(&p), Some(0.3664)), Mark::Agrees);
        assert_eq!(Mark::of(Some(&p), Some(0.3667)), Mark::Truncated);
        assert_eq!(Mark::of(Some(&p), Some(0.3675)), Mark::Differs);
        assert_eq!(Mark::of(Some(&p), None), Mark::NotCompared);
        assert_eq!(Printed::parse("65").unwrap().last_digit, 1.0);
        assert_eq!(fmt_sig(0.0123456, 3), "0.0123");
        assert_eq!(fmt_sig(3.75e-9, 3), "3.75e-9");
    }
}
