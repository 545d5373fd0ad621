//! Finds the line of a refused field in a scene's text, so that an out-of-range value is
//! reported where the user wrote it (toml's own parse errors carry their line already).
//!
//! A field path is the one [`crate::error::InputError`] names: `section.key`,
//! `section.sub.key`, `array[k].key` (the k-th `[[array]]` table or inline table) or a
//! top-level `key`. The search follows TOML's table headers line by line; a path it cannot
//! find (a default the file did not write) has no line.

use super::SceneError;
use crate::error::InputError;

/// `error` with the line of its field in `text`, when found.
pub fn with_line(error: InputError, text: &str) -> SceneError {
    let field = match &error {
        InputError::OutOfRange { field, .. } | InputError::Malformed { field, .. } => field,
    };
    SceneError::Input {
        line: line_of(text, field),
        error,
    }
}

/// One step of a field path: a name and, for arrays, an index.
fn steps(field: &str) -> Vec<(String, Option<usize>)> {
    field
        .split('.')
        .map(|part| match part.split_once('[') {
            Some((name, rest)) => (
                name.to_string(),
                rest.trim_end_matches(']').parse::<usize>().ok(),
            ),
            None => (part.to_string(), None),
        })
        .collect()
}

/// 1-based line of `field` in `text`.
pub fn line_of(text: &str, field: &str) -> Option<usize> {
    let steps = steps(field);
    let (leaf, tables) = steps.split_last()?;
    let want: Vec<&str> = tables.iter().map(|(n, _)| n.as_str()).collect();
    // The index of an array of tables counts its headers; an index on the leaf (a vector
    // component, an inline-table array) is within the key's own line.
    let wanted_index = tables.last().and_then(|(_, k)| *k);
    let mut header: Vec<String> = Vec::new();
    let mut seen: std::collections::HashMap<String, usize> = Default::default();
    let mut index_here: Option<usize> = None;
    for (n, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if let Some(name) = line.strip_prefix("[[").and_then(|l| l.strip_suffix("]]")) {
            let name = name.trim().to_string();
            let count = seen.entry(name.clone()).or_insert(0);
            index_here = Some(*count);
            *count += 1;
            header = name.split('.').map(|s| s.trim().to_string()).collect();
            continue;
        }
        if let Some(name) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            header = name.split('.').map(|s| s.trim().to_string()).collect();
            index_here = None;
            continue;
        }
        let Some((key, _)) = line.split_once('=') else {
            continue;
        };
        let key: Vec<String> = key.split('.').map(|s| s.trim().to_string()).collect();
        let mut path = header.clone();
        path.extend(key.iter().cloned());
        let full: Vec<&str> = want
            .iter()
            .copied()
            .chain(std::iter::once(leaf.0.as_str()))
            .collect();
        // An index on a table named inside the key (an inline array) is within this line.
        let index_in_key = header.len() < want.len();
        let index_ok = wanted_index.is_none() || index_in_key || wanted_index == index_here;
        if path == full && index_ok {
            return Some(n + 1);
        }
        // An inline array of tables holding the field (`classes = [{...}, ...]`), or a
        // dotted key naming the section: the line that writes the enclosing key.
        if index_ok
            && !want.is_empty()
            && path.len() <= full.len()
            && full.starts_with(&path_refs(&path))
        {
            return Some(n + 1);
        }
    }
    // The whole table is the culprit (e.g. `size_distribution.classes[1]`): its header.
    let mut full: Vec<&str> = want.clone();
    full.push(leaf.0.as_str());
    for (n, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        let name = line
            .strip_prefix("[[")
            .and_then(|l| l.strip_suffix("]]"))
            .or_else(|| line.strip_prefix('[').and_then(|l| l.strip_suffix(']')));
        if let Some(name) = name {
            let header: Vec<&str> = name.split('.').map(str::trim).collect();
            if !want.is_empty() && (header == full || header == want) {
                return Some(n + 1);
            }
        }
    }
    None
}

fn path_refs(path: &[String]) -> Vec<&str> {
    path.iter().map(String::as_str).collect()
}

#[cfg(test)]
mod tests {
    use super::line_of;

    const TEXT: &str = "time_step = 1e-10\n\
        law = \"hertz\"\n\
        [[particle_materials]]\n\
        young_modulus = 1e9\n\
        [[particle_materials]]\n\
        young_modulus = 0\n\
        [impact.stopping]\n\
        ratio_tolerance = 2 # comment\n\
        [size_distribution]\n\
        classes = [{r_min = 1, r_max = 2, count = 1}]\n\
        [[particles]]\n\
        position = [0, 0, 0, 1]\n";

    #[test]
    fn finds_keys_tables_arrays_and_inline_tables() {
        assert_eq!(line_of(TEXT, "time_step"), Some(1));
        assert_eq!(
            line_of(TEXT, "particle_materials[1].young_modulus"),
            Some(6)
        );
        assert_eq!(
            line_of(TEXT, "particle_materials[0].young_modulus"),
            Some(4)
        );
        assert_eq!(line_of(TEXT, "impact.stopping.ratio_tolerance"), Some(8));
        assert_eq!(
            line_of(TEXT, "size_distribution.classes[0].r_min"),
            Some(10)
        );
        assert_eq!(line_of(TEXT, "particles[0].position"), Some(12));
        assert_eq!(line_of(TEXT, "formation.particles"), None);
    }
}
