//! Builds the checkout's example FMUs into a folder (default `target/fmu/` of the checkout,
//! where `scenarios/fmu_*.toml` look for them):
//! `cargo run -p slidemode-fmu-import --example build_fmus [-- FOLDER]`.

fn main() {
    let out = std::env::args()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(slidemode_fmu_import::example::default_dir);
    if let Err(e) = std::fs::create_dir_all(&out) {
        eprintln!("cannot create {}: {e}", out.display());
        std::process::exit(1);
    }
    for name in slidemode_fmu_import::example::NAMES {
        match slidemode_fmu_import::example::build(name, &out) {
            Ok(path) => println!("{}", path.display()),
            Err(e) => {
                eprintln!("{name}: {e}");
                std::process::exit(1);
            }
        }
    }
}
