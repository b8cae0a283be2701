//! `examples/c/pendulum_pd.c` closes seed 000's pendulum loop in C through the C ABI: built
//! here with the system C compiler against the crate's static library, its printed rows equal
//! the simulator's run of `examples/c/pendulum_pd_sampled.toml` bit for bit.
//!
//! What has to match for that: the step order at an instant (measure, differentiate the error,
//! step the law, apply the input gain, then integrate), sampling on step indices (`k % 10`)
//! with time `k · dt`, RK4 in the simulator's operation order with the input held, the plant's
//! expression in slidemode-plants' order, slidemode's own `sin` (`slidemode_sin`, not the C
//! library's), and no contraction of `a * b + c` into a fused multiply-add
//! (`-ffp-contract=off`).

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The static library of this crate, built now into the workspace's target folder.
fn static_library() -> PathBuf {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .args(["build", "-p", "slidemode-ffi", "--lib"])
        .current_dir(root())
        .status()
        .expect("cargo runs");
    assert!(status.success(), "cargo build -p slidemode-ffi failed");
    // target/debug/deps/c_example-… → target/debug
    let exe = std::env::current_exe().unwrap();
    exe.parent()
        .unwrap()
        .parent()
        .unwrap()
        .join("libslidemode_ffi.a")
}

#[test]
fn the_c_example_matches_the_simulator_bit_for_bit() {
    let lib = static_library();
    let out = std::env::temp_dir().join(format!("slidemode-pendulum-pd-{}", std::process::id()));
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let build = Command::new(&cc)
        .args(["-O2", "-ffp-contract=off", "-Wall", "-Werror", "-std=c99"])
        .arg("-I")
        .arg(root().join("include"))
        .arg(root().join("examples/c/pendulum_pd.c"))
        .arg(&lib)
        .args(["-lm", "-lpthread", "-ldl", "-o"])
        .arg(&out)
        .output()
        .expect("the C compiler runs");
    assert!(
        build.status.success(),
        "{cc} failed:\n{}",
        String::from_utf8_lossy(&build.stderr)
    );
    let run = Command::new(&out).output().expect("the example runs");
    std::fs::remove_file(&out).ok();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let printed: Vec<[f64; 4]> = String::from_utf8(run.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split(' ').map(hex_float).collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect();

    let text = std::fs::read_to_string(root().join("examples/c/pendulum_pd_sampled.toml")).unwrap();
    let ts = slidemode_sim::load(&text)
        .unwrap()
        .run(&mut |_, _| {})
        .unwrap()
        .series;
    let column = |name: &str| {
        ts.column(name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let (time, theta, omega, torque) = (
        column("time"),
        column("state.theta"),
        column("state.omega"),
        column("input.torque"),
    );
    assert_eq!(printed.len(), time.len());
    for (k, row) in printed.iter().enumerate() {
        let expected = [time[k], theta[k], omega[k], torque[k]];
        assert!(
            row.iter()
                .zip(&expected)
                .all(|(a, b)| a.to_bits() == b.to_bits()),
            "row {k}: C {row:?}, simulator {expected:?}"
        );
    }
    // The loop does what seed 000 reports: θ settles near π/2.
    assert!((theta[theta.len() - 1] - std::f64::consts::FRAC_PI_2).abs() < 0.1);
}

/// A C99 hex float (`%a`: `-0x1.8p+1`, `0x0p+0`).
fn hex_float(s: &str) -> f64 {
    let (negative, s) = s.strip_prefix('-').map_or((false, s), |r| (true, r));
    let s = s.strip_prefix("0x").expect("a hex float");
    let (mantissa, exponent) = s.split_once('p').expect("an exponent");
    let (int, frac) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let mut bits: u64 = u64::from_str_radix(int, 16).unwrap();
    for c in frac.chars() {
        bits = bits * 16 + c.to_digit(16).unwrap() as u64;
    }
    let exponent: i32 = exponent.parse::<i32>().unwrap() - 4 * frac.len() as i32;
    let v = bits as f64 * 2f64.powi(exponent);
    if negative {
        -v
    } else {
        v
    }
}
