# The two commands of the README. Both make sure GSL is installed first.
.PHONY: main test setup setup-lammps

setup:
	@bash scripts/ensure-gsl.sh

# The LAMMPS reference of verification/lammps.rs (PyPI wheel + MPICH, ~300 MB, .reference/).
setup-lammps:
	@bash scripts/ensure-lammps.sh >/dev/null

# Main job: the paper regenerated on the quick preset (minutes) into reproduction/.
# `cargo run --release -- reproduce --preset thesis --output paper/reproduction` runs the thesis scale.
main: setup
	cargo run --release -- reproduce --output reproduction

# Every test: unit tests beside the code and the verification kit in verification/, then the
# API docs, warning-free (missing_docs is on in src/lib.rs).
test: setup setup-lammps
	cargo test --release
	RUSTDOCFLAGS="-D warnings" cargo doc --no-deps
