//! `bssrdf-bake`: bake, inspect and query BSSRDF tables; evaluate the exact models.

fn main() {
    std::process::exit(bssrdf_generator::cli::main_with_args(std::env::args_os()));
}
