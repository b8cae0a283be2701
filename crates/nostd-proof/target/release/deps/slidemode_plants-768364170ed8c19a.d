/work/main/crates/nostd-proof/target/release/deps/slidemode_plants-768364170ed8c19a.d: /work/main/crates/slidemode-plants/src/lib.rs /work/main/crates/slidemode-plants/src/dc_motor_pendulum.rs /work/main/crates/slidemode-plants/src/pendulum.rs /work/main/crates/slidemode-plants/src/plant.rs /work/main/crates/slidemode-plants/src/two_link_arm.rs /work/main/crates/slidemode-plants/src/../README.md

/work/main/crates/nostd-proof/target/release/deps/libslidemode_plants-768364170ed8c19a.rlib: /work/main/crates/slidemode-plants/src/lib.rs /work/main/crates/slidemode-plants/src/dc_motor_pendulum.rs /work/main/crates/slidemode-plants/src/pendulum.rs /work/main/crates/slidemode-plants/src/plant.rs /work/main/crates/slidemode-plants/src/two_link_arm.rs /work/main/crates/slidemode-plants/src/../README.md

/work/main/crates/nostd-proof/target/release/deps/libslidemode_plants-768364170ed8c19a.rmeta: /work/main/crates/slidemode-plants/src/lib.rs /work/main/crates/slidemode-plants/src/dc_motor_pendulum.rs /work/main/crates/slidemode-plants/src/pendulum.rs /work/main/crates/slidemode-plants/src/plant.rs /work/main/crates/slidemode-plants/src/two_link_arm.rs /work/main/crates/slidemode-plants/src/../README.md

/work/main/crates/slidemode-plants/src/lib.rs:
/work/main/crates/slidemode-plants/src/dc_motor_pendulum.rs:
/work/main/crates/slidemode-plants/src/pendulum.rs:
/work/main/crates/slidemode-plants/src/plant.rs:
/work/main/crates/slidemode-plants/src/two_link_arm.rs:
/work/main/crates/slidemode-plants/src/../README.md:
