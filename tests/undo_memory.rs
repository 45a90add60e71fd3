//! Undo in deltas (issue 23 §4): a hundred band edits on a project whose material holds a
//! million-row tensile record keep only what each edit changed. The heap is measured by a
//! counting allocator (this test binary's only test, so nothing else allocates meanwhile).

use std::alloc::System;

use poise_app::document::Document;
use poise_core::bands::material::SpringBands;
use poise_core::bands::record::TensileRecord;
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

mod support {
    pub mod band_records;
}

const ROWS: usize = 1_000_000;

#[test]
fn a_hundred_band_edits_on_a_million_row_record_keep_only_what_changed() {
    let mut material = support::band_records::band_a();
    // A million rows (24 MB): one load–unload ramp, resampled.
    let n = ROWS as f64;
    material.record = TensileRecord {
        time_s: (0..ROWS).map(|i| i as f64 * 0.01).collect(),
        length_m: (0..ROWS).map(|i| 0.08 * (1.0 + 3.0 * (1.0 - (2.0 * i as f64 / n - 1.0).abs()))).collect(),
        force_n: (0..ROWS).map(|i| 5.0 * (1.0 - (2.0 * i as f64 / n - 1.0).abs())).collect(),
    };
    let record_bytes = 3 * ROWS * std::mem::size_of::<f64>();
    let mut project = poise_app::workbench::case4_project();
    project.materials = vec![material.clone()];
    let mut doc = Document::from_project(project, None).unwrap();
    let original = doc.materials().to_vec();

    let region = Region::new(GLOBAL);
    for i in 0..100 {
        let mut mats = doc.materials().to_vec();
        let mut bands = doc.spring_bands().to_vec();
        if i % 2 == 0 {
            // A fit setting changed (the record stays).
            mats[0].settings.tol = 0.01 + 0.001 * i as f64;
            mats[0].name = format!("band A, try {i}");
        } else {
            // An assignment changed.
            bands = vec![SpringBands {
                spring: 1,
                material: mats[0].name.clone(),
                bands: 1 + i as u32,
                mount_offset_m: 0.0,
            }];
        }
        doc.set_bands(&format!("edit {i}"), mats, bands);
    }
    let change = region.change();
    let kept = change.bytes_allocated as i64 + change.bytes_reallocated as i64 - change.bytes_deallocated as i64;
    eprintln!("undo history of 100 band edits: {kept} bytes (one record: {record_bytes})");
    // A hundred edits held in under 1 MB: not one copy of the 24 MB record.
    assert!(kept < 1 << 20, "the undo history of 100 band edits holds {kept} bytes (the record is {record_bytes})");

    // And the deltas undo and redo exactly.
    let last = doc.materials().to_vec();
    let last_bands = doc.spring_bands().to_vec();
    while doc.undo() {}
    assert_eq!(doc.materials(), original.as_slice());
    assert!(doc.spring_bands().is_empty());
    while doc.redo() {}
    assert_eq!(doc.materials(), last.as_slice());
    assert_eq!(doc.spring_bands(), last_bands.as_slice());
    assert_eq!(doc.materials()[0].record.length_m.len(), ROWS);
}
