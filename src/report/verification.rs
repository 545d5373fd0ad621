//! The contact-law kit's table as aligned text (`capdem verify contacts`, the reproduction's
//! verification table). The rows are [`crate::verify`]'s.

use crate::verify::{CheckRow, Relation};

/// Renders the table as aligned text.
pub fn render(rows: &[CheckRow]) -> String {
    let cells: Vec<[String; 7]> = rows
        .iter()
        .map(|r| {
            let rel = match r.relation {
                Relation::Equal => "±",
                Relation::AtMost => "≤ +",
            };
            [
                r.law.clone(),
                r.check.clone(),
                format!("{:.6e} {}", r.measured, r.unit),
                format!("{:.6e}", r.expected),
                format!("{rel}{:.2e}", r.tolerance),
                if r.passed() { "ok" } else { "FAIL" }.to_string(),
                r.basis.clone(),
            ]
        })
        .collect();
    let header = [
        "law",
        "check",
        "measured",
        "expected",
        "tolerance",
        "",
        "basis",
    ]
    .map(String::from);
    let mut width = [0usize; 7];
    for c in std::iter::once(&header).chain(&cells) {
        for k in 0..7 {
            width[k] = width[k].max(c[k].chars().count());
        }
    }
    let mut out = String::new();
    for c in std::iter::once(&header).chain(&cells) {
        let mut line = String::new();
        for k in 0..7 {
            let pad = width[k] - c[k].chars().count();
            line.push_str(&c[k]);
            if k < 6 {
                line.push_str(&" ".repeat(pad + 2));
            }
        }
        out.push_str(line.trim_end());
        out.push('\n');
    }
    out
}
