//! Poise workbench: the command line and the eframe desktop GUI over `poise-core`.

pub mod action;
pub mod app;
pub mod cli;
pub mod commands;
pub mod document;
pub mod fonts;
#[cfg(feature = "fuzz")]
pub mod fuzz;
pub mod gpu3d;
pub mod job;
pub mod live;
pub mod message;
pub mod panels;
pub mod prefs;
pub mod render;
pub mod scene;
pub mod tools;
pub mod undo;
pub mod view;
pub mod workbench;
