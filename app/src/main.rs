//! `poise`: the Poise workbench binary (command-line interface now; the GUI in a later issue).

mod cli;

fn main() {
    std::process::exit(cli::main_with_args(std::env::args_os()));
}
