//! Model benchmarks: one static solve, one pose-range evaluation, one dynamic loop solve.
//! Run with `cargo bench --bench model`.

use std::f64::consts::PI;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use gravcomp::model::{Arm, Link, PoseGrid, Spring};

fn arm() -> Arm {
    let link = Link {
        length: 2.02,
        flexural_rigidity: 841.78,
        mass: 0.27,
        m_la1: 0.117,
        m_la2: 0.032,
        m_lg1: 0.137,
        m_lg2: 0.080,
        l1_ref: 0.250,
    };
    let spring = Spring {
        stiffness: 597.8,
        l1: 0.250,
        l_s: 0.297,
        pre_extension: 0.0,
    };
    Arm::new(&link, 9.81, 2.13, spring)
}

fn benches(c: &mut Criterion) {
    let ideal = arm();
    let real = ideal.with_spring(Spring {
        pre_extension: 0.03,
        ..ideal.spring
    });
    c.bench_function("static solve, cold start (θm = 180°, e = 0)", |b| {
        b.iter(|| ideal.solve_static(black_box(PI), None).unwrap())
    });
    c.bench_function("static solve, cold start (θm = 180°, e = 30 mm)", |b| {
        b.iter(|| real.solve_static(black_box(PI), None).unwrap())
    });
    let grid = PoseGrid::from_degrees(90.0, 270.0, 1.0);
    c.bench_function(
        "pose range 90°–270° by 1° (181 warm-started solves)",
        |b| b.iter(|| real.sweep_poses(black_box(&grid)).unwrap()),
    );
    c.bench_function("dynamic loop solve (θt given)", |b| {
        b.iter(|| {
            real.solve_loop(black_box(PI), black_box(PI + 0.02), PI)
                .unwrap()
        })
    });
}

criterion_group!(model, benches);
criterion_main!(model);
