//! `capdem crosscheck lammps impact`.

pub fn run_cli(_a: crate::cli::crosscheck::ImpactArgs) -> Result<(), Box<dyn std::error::Error>> {
    Err("not yet".into())
}
