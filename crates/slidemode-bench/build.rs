//! Compiles the plain C references of the benchmarked loops (`c/loops.c`) with -O3.
fn main() {
    println!("cargo:rerun-if-changed=c/loops.c");
    cc::Build::new()
        .file("c/loops.c")
        .opt_level(3)
        // IEEE arithmetic as in Rust: no contraction into FMA, baseline x86-64 like rustc.
        .flag("-ffp-contract=off")
        .warnings(true)
        .compile("slidemode_c_loops");
}
