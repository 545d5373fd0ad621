#![allow(missing_docs)]
#![allow(rustdoc::invalid_html_tags)]
//! Printed-against-computed tables and their Markdown/CSV rendering.

use super::data::Printed;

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
    pub fn of(printed: Option<&Printed>, computed: Option<f64>) -> Mark {
        match (printed, computed) {
            (Some(p), Some(c)) if p.agrees_rounded(c) => Mark::Agrees,
            (Some(p), Some(c)) if p.agrees_truncated(c) => Mark::Truncated,
            (Some(_), Some(_)) => Mark::Differs,
            _ => Mark::NotCompared,
        }
    }
    pub fn symbol(self) -> &'static str {
        match self {
            Mark::Agrees => "ok",
            Mark::Truncated => "trunc",
            Mark::Differs => "**DIFF**",
            Mark::NotCompared => "",
        }
    }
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
    pub key: String,
    pub label: String,
    pub unit: String,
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
    pub fn printed(mut self, p: Printed) -> Self {
        self.printed = Some(p);
        self
    }
    pub fn capdem(mut self, v: f64) -> Self {
        self.capdem = Some(v);
        self
    }
    pub fn mark(&self) -> Mark {
        Mark::of(self.printed.as_ref(), self.capdem)
    }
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

/// A golden table: one output file pair paper/tables/<id>.{md,csv}.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Table {
    pub id: String,
    pub title: String,
    pub source: String,
    /// Name of the thesis-reading column (what convention it uses), if the table has one.
    pub reading_column: Option<String>,
    pub extra_columns: Vec<String>,
    pub rows: Vec<Row>,
    pub notes: Vec<String>,
}

/// Formats a number with `sig` significant digits, plain notation in a readable range.
pub fn fmt_sig(x: f64, sig: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let exp = x.abs().log10().floor() as i32;
    if (-4..6).contains(&exp) {
        let decimals = (sig as i32 - 1 - exp).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.prec$e}", prec = sig - 1)
    }
}

/// Columns whose empty cells await another module (the Young–Laplace solver, the impact
/// runs) print "pending"; empty cells elsewhere are not applicable ("—").
pub fn is_pending_column(name: &str) -> bool {
    name.contains("Young-Laplace") || name.contains("impact run")
}

fn cell(x: Option<f64>, column: &str, sig: usize) -> String {
    match x {
        Some(v) => fmt_sig(v, sig),
        None if is_pending_column(column) => "pending".into(),
        None => "—".into(),
    }
}

impl Table {
    pub fn disagreements(&self) -> Vec<&Row> {
        self.rows
            .iter()
            .filter(|r| r.mark() == Mark::Differs || r.mark() == Mark::Truncated)
            .collect()
    }

    pub fn to_markdown(&self) -> String {
        let mut s = format!("# {}\n\nSource: {}\n\n", self.title, self.source);
        let mut head = vec!["quantity", "unit", "printed", "capdem", "rel. diff", "mark"];
        if let Some(r) = &self.reading_column {
            head.push(r);
            head.push("mark");
        }
        head.extend(self.extra_columns.iter().map(String::as_str));
        s += &format!(
            "| {} |\n|{}\n",
            head.join(" | "),
            " --- |".repeat(head.len())
        );
        for r in &self.rows {
            let mut cells = vec![
                r.label.clone(),
                r.unit.clone(),
                r.printed.as_ref().map_or("—".into(), |p| p.text.clone()),
                match r.capdem {
                    Some(v) => fmt_sig(v, 6),
                    None if r.no_counterpart => "—".into(),
                    None => "pending".into(),
                },
                r.relative_difference()
                    .map_or(String::new(), |d| format!("{:+.2} %", 100.0 * d)),
                r.mark().symbol().to_string(),
            ];
            if self.reading_column.is_some() {
                cells.push(r.thesis_reading.map_or("—".into(), |v| fmt_sig(v, 6)));
                cells.push(r.reading_mark().symbol().to_string());
            }
            cells.extend(
                r.extras
                    .iter()
                    .zip(&self.extra_columns)
                    .map(|(&x, c)| cell(x, c, 6)),
            );
            s += &format!("| {} |\n", cells.join(" | "));
        }
        s += "\nMarks: ok = capdem rounds to the printed value; trunc = only truncation gives it; \
              **DIFF** = differs beyond the printed precision (half a unit of the last printed digit).\n";
        if !self.notes.is_empty() {
            s += "\n## Notes\n\n";
            for n in &self.notes {
                s += &format!("- {n}\n");
            }
        }
        s
    }

    pub fn to_csv(&self) -> String {
        let mut head = vec![
            "key", "quantity", "unit", "printed", "capdem", "rel_diff", "mark",
        ];
        if self.reading_column.is_some() {
            head.extend(["thesis_reading", "thesis_reading_mark"]);
        }
        let extras: Vec<String> = self.extra_columns.iter().map(|c| csv_cell(c)).collect();
        let mut s = head.join(",");
        for e in &extras {
            s += &format!(",{e}");
        }
        s += "\n";
        let num = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:.10e}"));
        for r in &self.rows {
            let mut cells = vec![
                csv_cell(&r.key),
                csv_cell(&r.label),
                csv_cell(&r.unit),
                r.printed.as_ref().map_or(String::new(), |p| p.text.clone()),
                num(r.capdem),
                num(r.relative_difference()),
                r.mark().csv().into(),
            ];
            if self.reading_column.is_some() {
                cells.push(num(r.thesis_reading));
                cells.push(r.reading_mark().csv().into());
            }
            cells.extend(
                r.extras
                    .iter()
                    .zip(&self.extra_columns)
                    .map(|(&x, c)| match x {
                        Some(v) => format!("{v:.10e}"),
                        None if is_pending_column(c) => "pending".into(),
                        None => String::new(),
                    }),
            );
            s += &cells.join(",");
            s += "\n";
        }
        s
    }
}

fn csv_cell(s: &str) -> String {
    if s.contains(',') || s.contains('"') {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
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
