//! Random-bytes soak of the fuzz cases without libFuzzer (stable Rust, no sanitizer):
//! `cargo run --release --no-default-features --bin soak -- world|native SECONDS [SEED]`.
//! A panic aborts with the case's seed and bytes printed, so it can be replayed.

use std::time::{Duration, Instant};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let target = args.get(1).map(String::as_str).unwrap_or("world");
    let seconds: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(60);
    let mut x: u64 = args
        .get(3)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x2545_F491_4F6C_DD1D);
    let case = match target {
        "world" => mtrrt_fuzz::world_case as fn(&[u8]),
        "native" => mtrrt_fuzz::native_case,
        other => panic!("target must be world or native, got {other}"),
    };
    let end = Instant::now() + Duration::from_secs(seconds);
    let mut n = 0u64;
    let mut buf = Vec::new();
    while Instant::now() < end {
        for _ in 0..64 {
            let seed = x;
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let len = (x % 2048) as usize;
            buf.clear();
            let mut y = x;
            for _ in 0..len {
                y ^= y << 13;
                y ^= y >> 7;
                y ^= y << 17;
                buf.push((y >> 24) as u8);
            }
            if std::panic::catch_unwind(|| case(&buf)).is_err() {
                eprintln!("PANIC on case seed {seed}: {buf:?}");
                std::process::exit(1);
            }
            n += 1;
        }
    }
    println!("{target}: {n} cases in {seconds} s, no panic");
}
