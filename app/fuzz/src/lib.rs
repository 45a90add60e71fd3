//! Nothing but a home for `tests/coverage_fuzz.rs`: the fuzz targets of `poise_app::fuzz` run
//! coverage guided by `cargo bolero test -p poise-fuzz` (see `tests/fuzz.sh --coverage`).

pub use bolero;
