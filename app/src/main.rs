//! `poise`: with no arguments (or a project file) the workbench window; otherwise the CLI.

use std::ffi::OsString;
use std::path::PathBuf;

fn main() {
    let args: Vec<OsString> = std::env::args_os().collect();
    let gui_path = match args.len() {
        1 => Some(None),
        2 if !poise_app::cli::is_cli_word(&args[1]) => {
            let path = PathBuf::from(&args[1]);
            if let Err(e) = poise_app::cli::check_gui_file(&path) {
                eprintln!("poise: {e}");
                std::process::exit(2);
            }
            Some(Some(path))
        }
        _ => None,
    };
    match gui_path {
        Some(path) => {
            if let Err(e) = poise_app::app::run_gui(path) {
                eprintln!("poise: could not open the workbench window: {e}");
                std::process::exit(1);
            }
        }
        None => std::process::exit(poise_app::cli::main_with_args(args)),
    }
}
