//! The thesis's printed values, loaded from the data files in `golden/`.
//!
//! The files are compiled into the binary (`include_str!`), so `capdem tables` and the
//! tests read the same data wherever they run. Each printed value keeps the string as
//! printed: its last digit is the printed precision.

use serde::Deserialize;
use std::collections::BTreeMap;

/// A golden data file of the generic form: title, source, a list of printed values.
#[derive(Debug, Clone, Deserialize)]
pub struct PrintedFile {
    /// The table's title, for reports.
    pub title: String,
    /// Where in the thesis the values are printed (section, table, lines of the text).
    pub source: String,
    /// The printed values, in file order.
    #[serde(rename = "value")]
    pub values: Vec<PrintedEntry>,
}

/// One printed value.
#[derive(Debug, Clone, Deserialize)]
pub struct PrintedEntry {
    /// Unique key, e.g. `rupture_over_r/0.01%/44-11`.
    pub key: String,
    /// Human-readable name, where the file gives one (Table 3:1).
    #[serde(default)]
    pub label: Option<String>,
    /// Which quantity the value is (e.g. `delta_f`, `tabor`), where a file holds several.
    #[serde(default)]
    pub quantity: Option<String>,
    /// The number as printed (without typos; the verbatim text is in `as_printed`).
    pub printed: String,
    /// The printed unit (`-` for none).
    pub unit: String,
    /// Factor from the printed unit to SI (Table 3:1 only).
    #[serde(default)]
    pub si: Option<f64>,
    /// Liquid content of the row, in percent of particle volume (Appendix A).
    #[serde(default)]
    pub liquid_content_percent: Option<f64>,
    /// Particle radii of the row \[µm\] (one for a wall, two for a pair).
    #[serde(default)]
    pub radii_um: Option<Vec<f64>>,
    /// Which pair the value is for (`particle-particle` or `particle-wall`).
    #[serde(default)]
    pub pair: Option<String>,
    /// The verbatim printed text where it differs from `printed` (a typo).
    #[serde(default)]
    pub as_printed: Option<String>,
    /// The verbatim printed unit where it differs from `unit` (e.g. "nn" for nm).
    #[serde(default)]
    pub as_printed_unit: Option<String>,
}

impl PrintedEntry {
    /// `printed` as a number with its precision (panics if it is not one).
    pub fn number(&self) -> Printed {
        Printed::parse(&self.printed)
            .unwrap_or_else(|| panic!("golden value {} is not a number", self.key))
    }
}

/// A printed number and its precision: half a unit in its last printed digit.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Printed {
    /// The text as printed, trimmed.
    pub text: String,
    /// Its value.
    pub value: f64,
    /// One unit in the last printed digit (0.001 for "0.366", 1 for "65").
    pub last_digit: f64,
}

impl Printed {
    /// Parses a printed number; `None` if it is not one.
    pub fn parse(text: &str) -> Option<Self> {
        let t = text.trim();
        let value: f64 = t.parse().ok()?;
        let decimals = t.split_once('.').map_or(0, |(_, frac)| frac.len());
        Some(Printed {
            text: t.to_string(),
            value,
            last_digit: 10f64.powi(-(decimals as i32)),
        })
    }

    /// The computed value rounds to the printed one (slack 1e-9 relative for floating point).
    pub fn agrees_rounded(&self, computed: f64) -> bool {
        (computed - self.value).abs() <= 0.5 * self.last_digit + 1e-9 * self.value.abs()
    }

    /// The computed value truncates to the printed one (printed ≤ computed < printed + digit).
    pub fn agrees_truncated(&self, computed: f64) -> bool {
        let slack = 1e-9 * self.value.abs();
        computed >= self.value - slack && computed < self.value + self.last_digit - slack
    }
}

macro_rules! golden_file {
    ($name:literal) => {
        include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/golden/", $name))
    };
}

/// The raw text of every golden file, by file name (for listing and for checks).
pub const FILES: [(&str, &str); 10] = [
    (
        "table_3_1_materials.toml",
        golden_file!("table_3_1_materials.toml"),
    ),
    (
        "table_3_3_size_distribution.toml",
        golden_file!("table_3_3_size_distribution.toml"),
    ),
    (
        "table_3_4_agglomerate.toml",
        golden_file!("table_3_4_agglomerate.toml"),
    ),
    (
        "appendix_a1_formation.toml",
        golden_file!("appendix_a1_formation.toml"),
    ),
    (
        "appendix_a2_rupture_wall.toml",
        golden_file!("appendix_a2_rupture_wall.toml"),
    ),
    (
        "appendix_a3_rupture_pair.toml",
        golden_file!("appendix_a3_rupture_pair.toml"),
    ),
    ("tabor.toml", golden_file!("tabor.toml")),
    ("timestep.toml", golden_file!("timestep.toml")),
    (
        "table_4_1_fragmented.csv",
        golden_file!("table_4_1_fragmented.csv"),
    ),
    (
        "table_4_2_fragments.csv",
        golden_file!("table_4_2_fragments.csv"),
    ),
];

fn text(name: &str) -> &'static str {
    FILES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
        .expect("known golden file")
}

/// Loads one generic golden TOML file (panics on a malformed file: it is compiled in,
/// and `verification/golden.rs` loads every one).
pub fn load(name: &str) -> PrintedFile {
    toml::from_str(text(name)).unwrap_or_else(|e| panic!("golden/{name}: {e}"))
}

impl PrintedFile {
    /// The entry of `key` (panics if the file lacks it: the files are compiled in).
    pub fn get(&self, key: &str) -> &PrintedEntry {
        self.values
            .iter()
            .find(|v| v.key == key)
            .unwrap_or_else(|| panic!("golden value {key} missing"))
    }
}

/// Table 3:3 as printed.
#[derive(Debug, Clone, Deserialize)]
pub struct SizeTable {
    /// The table's title, for reports.
    pub title: String,
    /// Where in the thesis it is printed.
    pub source: String,
    /// Particles of the agglomerate (4000).
    pub total_particles: usize,
    /// The five radius classes of Table 3:3.
    #[serde(rename = "class")]
    pub classes: Vec<SizeTableClass>,
    /// The two ATD radius ranges of Table 3:2.
    #[serde(rename = "atd_range")]
    pub atd_ranges: Vec<AtdRange>,
    /// The share of particles above 35 µm printed in 3.5.
    pub share_above: ShareAbove,
}

/// A printed number share of particles above a radius.
#[derive(Debug, Clone, Deserialize)]
pub struct ShareAbove {
    /// The radius \[µm\].
    pub radius_um: f64,
    /// The printed share of particles above it [%].
    pub printed_percent: String,
}

/// One radius class of Table 3:3, its cells as printed.
#[derive(Debug, Clone, Deserialize)]
pub struct SizeTableClass {
    /// Smallest radius \[µm\].
    pub r_min_um: f64,
    /// Largest radius \[µm\].
    pub r_max_um: f64,
    /// Cumulative mass probability [%].
    pub cumulative_percent: String,
    /// Mass probability of the class [%].
    pub range_percent: String,
    /// Particles of the class out of 4000.
    pub particles: String,
    /// Particles had the ATD shares of Table 3:2 been used.
    pub particles_unshifted: String,
}

/// One radius range of Table 3:2 (Arizona test dust), its cells as printed.
#[derive(Debug, Clone, Deserialize)]
pub struct AtdRange {
    /// Smallest radius \[µm\].
    pub r_min_um: f64,
    /// Largest radius \[µm\].
    pub r_max_um: f64,
    /// Cumulative mass probability [%].
    pub cumulative_percent: String,
    /// Mass probability of the range [%].
    pub mass_percent: String,
    /// Relative mass probability within 11–44 µm [%].
    pub relative_mass_percent: String,
}

/// Table 3:3 and Table 3:2 as printed (`golden/table_3_3_size_distribution.toml`).
pub fn size_table() -> SizeTable {
    toml::from_str(text("table_3_3_size_distribution.toml"))
        .expect("golden/table_3_3_size_distribution.toml")
}

/// Material constants of Table 3:1 in SI, read from the golden file (the project's
/// `material.rs` defaults are unified with these by the lead).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Materials {
    /// Particle Young's modulus \[Pa\].
    pub particle_modulus: f64,
    /// Wall Young's modulus \[Pa\].
    pub wall_modulus: f64,
    /// Particle Poisson's ratio [-].
    pub particle_poisson: f64,
    /// Wall Poisson's ratio [-].
    pub wall_poisson: f64,
    /// Particle density [kg/m³].
    pub density: f64,
    /// Particle interface energy W [J/m²].
    pub particle_energy: f64,
    /// Wall interface energy W [J/m²].
    pub wall_energy: f64,
    /// Contact angle \[rad\].
    pub contact_angle: f64,
    /// Surface tension [N/m].
    pub surface_tension: f64,
    /// Viscosity [Pa·s] (as printed, 100 mPa·s).
    pub viscosity: f64,
    /// Equilibrium separation D0 of the Tabor number \[m\] (1.65 Å).
    pub d0: f64,
}

/// Table 3:1 in SI, from `golden/table_3_1_materials.toml`.
pub fn materials() -> Materials {
    let f = load("table_3_1_materials.toml");
    let si = |k: &str| {
        let e = f.get(k);
        e.number().value
            * e.si
                .unwrap_or_else(|| panic!("golden value {k} lacks `si`"))
    };
    Materials {
        particle_modulus: si("particle_youngs_modulus"),
        wall_modulus: si("wall_youngs_modulus"),
        particle_poisson: si("particle_poisson_ratio"),
        wall_poisson: si("wall_poisson_ratio"),
        density: si("particle_density"),
        particle_energy: si("particle_interface_energy"),
        wall_energy: si("wall_interface_energy"),
        contact_angle: si("contact_angle"),
        surface_tension: si("surface_tension"),
        viscosity: si("liquid_viscosity"),
        d0: si("equilibrium_separation"),
    }
}

/// A CSV table of chapter 4 as printed: rows of cells keyed by column name.
/// "-" (none reported) and "*" (not simulated) are kept as text.
#[derive(Debug, Clone)]
pub struct CsvTable {
    /// The file's `#` comment lines, joined.
    pub header_comment: String,
    /// Column names, from the header line.
    pub columns: Vec<String>,
    /// One map from column name to cell per row.
    pub rows: Vec<BTreeMap<String, String>>,
}

/// Loads the chapter-4 CSV file `name` (panics on a malformed file: it is compiled in).
pub fn csv_table(name: &str) -> CsvTable {
    let mut comment = Vec::new();
    let mut lines = text(name).lines().filter(|l| {
        if let Some(c) = l.strip_prefix('#') {
            comment.push(c.trim().to_string());
            false
        } else {
            !l.trim().is_empty()
        }
    });
    let columns: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            assert_eq!(
                cells.len(),
                columns.len(),
                "golden/{name}: row {l} has the wrong width"
            );
            columns
                .iter()
                .cloned()
                .zip(cells.iter().map(|c| c.to_string()))
                .collect()
        })
        .collect();
    CsvTable {
        header_comment: comment.join(" "),
        columns,
        rows,
    }
}
