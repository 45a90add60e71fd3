//! Where the real test data lives (see the `poise-testdata` crate, which the benchmarks and the
//! examples use too).

#![allow(dead_code)]

pub use poise_testdata::shared_data;
