/work/main/crates/nostd-proof/target/release/deps/slidemode_core-617cb9e4c0460ac7.d: /work/main/crates/slidemode-core/src/lib.rs /work/main/crates/slidemode-core/src/block.rs /work/main/crates/slidemode-core/src/controllers/mod.rs /work/main/crates/slidemode-core/src/controllers/pid.rs /work/main/crates/slidemode-core/src/controllers/sliding_mode.rs /work/main/crates/slidemode-core/src/controllers/twisting.rs /work/main/crates/slidemode-core/src/diagnostics.rs /work/main/crates/slidemode-core/src/differentiators/mod.rs /work/main/crates/slidemode-core/src/differentiators/backward_difference.rs /work/main/crates/slidemode-core/src/error.rs /work/main/crates/slidemode-core/src/functions.rs /work/main/crates/slidemode-core/src/real.rs /work/main/crates/slidemode-core/src/../README.md

/work/main/crates/nostd-proof/target/release/deps/libslidemode_core-617cb9e4c0460ac7.rlib: /work/main/crates/slidemode-core/src/lib.rs /work/main/crates/slidemode-core/src/block.rs /work/main/crates/slidemode-core/src/controllers/mod.rs /work/main/crates/slidemode-core/src/controllers/pid.rs /work/main/crates/slidemode-core/src/controllers/sliding_mode.rs /work/main/crates/slidemode-core/src/controllers/twisting.rs /work/main/crates/slidemode-core/src/diagnostics.rs /work/main/crates/slidemode-core/src/differentiators/mod.rs /work/main/crates/slidemode-core/src/differentiators/backward_difference.rs /work/main/crates/slidemode-core/src/error.rs /work/main/crates/slidemode-core/src/functions.rs /work/main/crates/slidemode-core/src/real.rs /work/main/crates/slidemode-core/src/../README.md

/work/main/crates/nostd-proof/target/release/deps/libslidemode_core-617cb9e4c0460ac7.rmeta: /work/main/crates/slidemode-core/src/lib.rs /work/main/crates/slidemode-core/src/block.rs /work/main/crates/slidemode-core/src/controllers/mod.rs /work/main/crates/slidemode-core/src/controllers/pid.rs /work/main/crates/slidemode-core/src/controllers/sliding_mode.rs /work/main/crates/slidemode-core/src/controllers/twisting.rs /work/main/crates/slidemode-core/src/diagnostics.rs /work/main/crates/slidemode-core/src/differentiators/mod.rs /work/main/crates/slidemode-core/src/differentiators/backward_difference.rs /work/main/crates/slidemode-core/src/error.rs /work/main/crates/slidemode-core/src/functions.rs /work/main/crates/slidemode-core/src/real.rs /work/main/crates/slidemode-core/src/../README.md

/work/main/crates/slidemode-core/src/lib.rs:
/work/main/crates/slidemode-core/src/block.rs:
/work/main/crates/slidemode-core/src/controllers/mod.rs:
/work/main/crates/slidemode-core/src/controllers/pid.rs:
/work/main/crates/slidemode-core/src/controllers/sliding_mode.rs:
/work/main/crates/slidemode-core/src/controllers/twisting.rs:
/work/main/crates/slidemode-core/src/diagnostics.rs:
/work/main/crates/slidemode-core/src/differentiators/mod.rs:
/work/main/crates/slidemode-core/src/differentiators/backward_difference.rs:
/work/main/crates/slidemode-core/src/error.rs:
/work/main/crates/slidemode-core/src/functions.rs:
/work/main/crates/slidemode-core/src/real.rs:
/work/main/crates/slidemode-core/src/../README.md:
