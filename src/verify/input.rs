//! Bad input: every fixture is refused with its exact error text.

use super::*;

/// Bad-input fixtures: verification/fixtures/bad_input/*.toml, each starting with
/// `# error: <the exact error text>`.
pub(super) fn bad_input(rows: &mut Vec<CheckRow>) {
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("verification/fixtures/bad_input");
    let mut files: Vec<_> = match std::fs::read_dir(&dir) {
        Ok(d) => d.filter_map(|e| e.ok()).map(|e| e.path()).collect(),
        Err(_) => Vec::new(),
    };
    files.retain(|p| p.extension().is_some_and(|e| e == "toml"));
    files.sort();
    let mut matched = 0usize;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap_or_default();
        let expected = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# error: "))
            .unwrap_or("<missing # error: line>")
            .to_string();
        let got = match crate::scene::Scene::check_text(&text) {
            Ok(_) => "<accepted>".to_string(),
            Err(e) => e.to_string(),
        };
        if got == expected {
            matched += 1;
        } else {
            eprintln!(
                "bad-input fixture {}: expected `{expected}`, got `{got}`",
                f.display()
            );
        }
    }
    rows.push(row(
        "input",
        format!(
            "bad-input fixtures refused with their exact error text ({} files)",
            files.len()
        ),
        matched as f64,
        files.len().max(1) as f64,
        0.0,
        "",
        "exact text match",
    ));
}
