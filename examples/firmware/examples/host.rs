//! The firmware's loop on the host: the same rows, in the format `main.c` prints under QEMU.
fn main() {
    for (name, run) in [
        ("f64", slidemode_firmware::run::<f64> as fn(&mut dyn FnMut(&[f64; 4])) -> _),
        ("f32", slidemode_firmware::run::<f32>),
    ] {
        run(&mut |row: &[f64; 4]| {
            let bits: Vec<String> = row.iter().map(|v| format!("{:016x}", v.to_bits())).collect();
            println!("{name} {}", bits.join(" "));
        })
        .expect("the parameters are valid");
    }
}
