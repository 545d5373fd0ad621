//! Systematic search over the conventions a printed number may have used.
//!
//! A reading is one combination of choices (which radius, which modulus, which mass,
//! which volume share, which velocity, ...) evaluated for every printed row of a table.
//! The search reports the readings that reproduce every row to the printed precision,
//! or, failing that, those that reproduce the most rows and which rows they miss. It never
//! changes capdem's physics: it only explains the print.

use super::data::Printed;

/// One combination of conventions and its value for each printed row.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Reading {
    /// The combination, as the report names it.
    pub name: String,
    /// Its value for each printed row, in row order.
    pub values: Vec<f64>,
}

/// Outcome of a search.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SearchResult {
    /// Number of readings tried.
    pub tried: usize,
    /// Rows reproduced by the best readings, out of `rows`.
    pub best_hits: usize,
    /// Printed rows.
    pub rows: usize,
    /// Best readings (all with `best_hits`), most accurate first.
    pub best: Vec<Reading>,
    /// Row indices the first best reading misses.
    pub missed_rows: Vec<usize>,
}

impl SearchResult {
    /// Whether the best readings reproduce every printed row.
    pub fn reproduces_all(&self) -> bool {
        self.best_hits == self.rows
    }
    /// The most accurate of the best readings.
    pub fn first(&self) -> &Reading {
        &self.best[0]
    }
}

fn largest_misfit(values: &[f64], printed: &[Printed]) -> f64 {
    values
        .iter()
        .zip(printed)
        .map(|(v, p)| ((v - p.value) / (0.5 * p.last_digit)).abs())
        .fold(0.0, f64::max)
}

/// Searches `readings` for those matching `printed` (rounded to its precision).
pub fn search(readings: Vec<Reading>, printed: &[Printed]) -> SearchResult {
    let hits = |r: &Reading| {
        r.values
            .iter()
            .zip(printed)
            .filter(|(v, p)| p.agrees_rounded(**v))
            .count()
    };
    let tried = readings.len();
    let best_hits = readings.iter().map(hits).max().unwrap_or(0);
    let mut best: Vec<Reading> = readings
        .into_iter()
        .filter(|r| hits(r) == best_hits)
        .collect();
    best.sort_by(|a, b| {
        largest_misfit(&a.values, printed).total_cmp(&largest_misfit(&b.values, printed))
    });
    let missed_rows = best
        .first()
        .map(|r| {
            (0..printed.len())
                .filter(|&i| !printed[i].agrees_rounded(r.values[i]))
                .collect()
        })
        .unwrap_or_default();
    SearchResult {
        tried,
        best_hits,
        rows: printed.len(),
        best,
        missed_rows,
    }
}

/// All combinations of named options: the cartesian product of `axes`, each a list of
/// option names; `f` maps the chosen option indices to the row values.
pub fn product(axes: &[&[&str]], mut f: impl FnMut(&[usize]) -> Vec<f64>) -> Vec<Reading> {
    let mut out = Vec::new();
    let mut idx = vec![0usize; axes.len()];
    loop {
        let name = idx
            .iter()
            .zip(axes)
            .map(|(&i, a)| a[i])
            .collect::<Vec<_>>()
            .join("; ");
        out.push(Reading {
            name,
            values: f(&idx),
        });
        let mut k = axes.len();
        loop {
            if k == 0 {
                return out;
            }
            k -= 1;
            idx[k] += 1;
            if idx[k] < axes[k].len() {
                break;
            }
            idx[k] = 0;
        }
    }
}

/// A one-line summary for a table's notes.
pub fn summary(result: &SearchResult, what: &str, row_names: &[String]) -> String {
    let n_best = result.best.len();
    let names: Vec<&str> = result
        .best
        .iter()
        .take(4)
        .map(|r| r.name.as_str())
        .collect();
    let more = if n_best > 4 {
        format!(" (and {} more equivalent)", n_best - 4)
    } else {
        String::new()
    };
    if result.reproduces_all() {
        format!(
            "Convention search for {what}: {} readings tried; {} reproduce every printed value: [{}]{more}.",
            result.tried,
            n_best,
            names.join("] or [")
        )
    } else {
        let missed: Vec<&str> = result
            .missed_rows
            .iter()
            .map(|&i| row_names[i].as_str())
            .collect();
        format!(
            "Convention search for {what}: {} readings tried; none reproduces every printed value. \
             The best reproduce {} of {} rows: [{}]{more}; the first misses {}.",
            result.tried,
            result.best_hits,
            result.rows,
            names.join("] or ["),
            missed.join(", ")
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn product_enumerates_all_combinations_and_search_finds_the_matching_one() {
        let axes: [&[&str]; 2] = [&["a", "b"], &["x", "y", "z"]];
        let readings = product(&axes, |i| vec![(i[0] * 10 + i[1]) as f64]);
        assert_eq!(readings.len(), 6);
        let printed = [Printed::parse("12").unwrap()];
        let res = search(readings, &printed);
        assert!(res.reproduces_all());
        assert_eq!(res.first().name, "b; z");
    }
}
