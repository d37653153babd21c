//! Thread scaling of the full model near homeostasis:
//! `cargo run --release --example scaling [threads...]` (grows a 50 x 50 box once, caches the
//! grown state in the system temp dir, then times 5000 steps per thread count).
use std::time::Instant;

use turnover_core::params::{CloneSpec, Config};
use turnover_core::{checkpoint, Simulation};

fn main() {
    let cache = std::env::temp_dir().join("turnover-scaling-50x50.ckpt");
    let bytes = std::fs::read(&cache).unwrap_or_else(|_| {
        let mut cfg = Config { clones: vec![CloneSpec::new("A", 0.0)], dt: 1e-3, ..Config::default() };
        cfg.run.equilibration_time = 0.0;
        cfg.init.density = 0.3;
        let mut grown = Simulation::new(cfg, 1).unwrap();
        grown.advance(60_000).unwrap();
        let bytes = checkpoint::encode(&grown);
        std::fs::write(&cache, &bytes).unwrap();
        bytes
    });
    if std::env::var("KERNEL").is_ok() {
        kernel_only(&bytes);
        return;
    }
    let threads: Vec<usize> = std::env::args().skip(1).map(|a| a.parse().unwrap()).collect();
    for t in if threads.is_empty() { vec![1, 2] } else { threads } {
        let mut sim = checkpoint::decode(&bytes).unwrap();
        sim.set_threads(t).unwrap();
        let n = 2 * sim.cells().len();
        let start = Instant::now();
        sim.advance(5000).unwrap();
        let wall = start.elapsed().as_secs_f64();
        println!(
            "threads {t}: {n} nodes, {:.3e} node-steps/s, {} list builds",
            n as f64 * 5000.0 / wall,
            sim.neighbor_builds()
        );
    }
}

#[allow(dead_code)]
fn kernel_only(bytes: &[u8]) {
    for t in [1usize, 2, 1, 2] {
        let mut sim = checkpoint::decode(bytes).unwrap();
        sim.set_threads(t).unwrap();
        let start = Instant::now();
        for _ in 0..2000 {
            std::hint::black_box(sim.forces());
        }
        println!("forces() threads {t}: {:.1} us per call", start.elapsed().as_secs_f64() / 2000.0 * 1e6);
    }
}
