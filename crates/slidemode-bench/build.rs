//! Compiles the C references of the benchmarked loops: the plain scalar loops (`c/loops.c`,
//! -O3, baseline x86-64 like rustc), their OpenMP batch (`c/batch.c`) and, on x86-64, the
//! AVX-512 lockstep batch (`c/lockstep.c`, glibc's libmvec for sin/tanh).
fn main() {
    for f in ["c/loops.c", "c/batch.c", "c/lockstep.c"] {
        println!("cargo:rerun-if-changed={f}");
    }
    let base = || {
        let mut b = cc::Build::new();
        // IEEE arithmetic as in Rust: no contraction into FMA.
        b.opt_level(3).flag("-ffp-contract=off").warnings(true);
        b
    };
    base().file("c/loops.c").compile("slidemode_c_loops");
    base()
        .file("c/batch.c")
        .flag("-fopenmp")
        .compile("slidemode_c_batch");
    println!("cargo:rustc-check-cfg=cfg(c_lockstep)");
    if std::env::var("CARGO_CFG_TARGET_ARCH").as_deref() == Ok("x86_64") {
        base()
            .file("c/lockstep.c")
            .flag("-fopenmp")
            // sqrt without errno (no branch in the lane loop); the arithmetic stays IEEE.
            .flag("-fno-math-errno")
            .flag("-mavx512f")
            .flag("-mavx512dq")
            .flag("-mprefer-vector-width=512")
            .compile("slidemode_c_lockstep");
        println!("cargo:rustc-cfg=c_lockstep");
        println!("cargo:rustc-link-lib=mvec");
    }
    println!("cargo:rustc-link-lib=gomp");
}
