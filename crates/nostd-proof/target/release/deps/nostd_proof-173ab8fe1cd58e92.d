/work/main/crates/nostd-proof/target/release/deps/nostd_proof-173ab8fe1cd58e92.d: src/main.rs

/work/main/crates/nostd-proof/target/release/deps/nostd_proof-173ab8fe1cd58e92: src/main.rs

src/main.rs:
