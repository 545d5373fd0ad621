//! The golden tables written out: `paper/tables/<id>.md` and `.csv` (`capdem tables`). The
//! tables themselves are [`crate::golden::table`]'s.

use crate::golden::table::{Table, is_pending_column};
use crate::io::format::fmt_sig;

fn cell(x: Option<f64>, column: &str, sig: usize) -> String {
    match x {
        Some(v) => fmt_sig(v, sig),
        None if is_pending_column(column) => "pending".into(),
        None => "—".into(),
    }
}

impl Table {
    /// The table as Markdown: title, source, one row per quantity with its mark, the notes.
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

    /// The table as CSV: one line per row, numbers to 11 significant digits.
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
