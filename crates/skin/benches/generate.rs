//! Mesh generation for a profile: the smooth skin (what the viewer redoes after every size
//! change) and the mannequin's boxes and spheres, for the default body. After criterion's wall
//! times, the CPU time per mesh (this process), which other processes on a shared machine
//! disturb less.
//! Figures: docs/BENCHMARKS.md, "Skin". Run: `cargo bench -p skin --bench generate`.

use body::{Body, BodySize};
use criterion::{criterion_group, Criterion};
use std::hint::black_box;

#[path = "../../render/benches/support/cpu_time.rs"]
mod cpu_time;

/// A mesh maker and its name.
type Maker = (&'static str, fn(&Body) -> skin::SkinnedMesh);

const MESHES: [Maker; 2] = [
    ("skin_mesh", skin::skin_mesh),
    ("mannequin_mesh", skin::mannequin_mesh),
];

fn generation(c: &mut Criterion) {
    let body = Body::new(BodySize::default());
    let mut group = c.benchmark_group("mesh");
    for (name, make) in MESHES {
        group.bench_function(name, |b| b.iter(|| black_box(make(black_box(&body)))));
    }
    group.finish();
}

criterion_group!(benches, generation);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    const TIMED: usize = 200;
    let body = Body::new(BodySize::default());
    println!("CPU time per mesh, {TIMED} meshes each:");
    for (name, make) in MESHES {
        let start = cpu_time::cpu_seconds();
        for _ in 0..TIMED {
            black_box(make(black_box(&body)));
        }
        let per_mesh = (cpu_time::cpu_seconds() - start) / TIMED as f64 * 1000.0;
        println!("  {name:<15} {per_mesh:7.2} ms");
    }
}
