//! Mesh generation for a profile: the smooth skin (what the viewer redoes after every size
//! change) and the mannequin's boxes and spheres, for the default body.
//! Figures: docs/BENCHMARKS.md, "Skin". Run: `cargo bench -p skin --bench generate`.

use body::{Body, BodySize};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn generation(c: &mut Criterion) {
    let body = Body::new(BodySize::default());
    let mut group = c.benchmark_group("mesh");
    group.bench_function("skin_mesh", |b| {
        b.iter(|| black_box(skin::skin_mesh(black_box(&body))))
    });
    group.bench_function("mannequin_mesh", |b| {
        b.iter(|| black_box(skin::mannequin_mesh(black_box(&body))))
    });
    group.finish();
}

criterion_group!(benches, generation);
criterion_main!(benches);
