//! Single-thread cost of the kernels of a step, per item: ns per FE element-step, per DE
//! bond-step, per link-step, per contact point, on the combined three-point bending model
//! (r = 1 mm), with the instruction set the host has (`LAMINATED_GLASS_ISA=avx2|baseline` for a
//! narrower one), and the scalar reference kernels beside the vectorised ones.
//!
//!   cargo bench --bench kernels
//!
//! Criterion reports the throughput in items per second; ns per item = 1e9 / throughput.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use laminated_glass::de::bond_kernel::LatticeScratch;
use laminated_glass::scene::Scene;
use laminated_glass::solver::Model;
use std::hint::black_box;

fn model() -> Model {
    let mut s = Scene::three_point_bending();
    s.de_radius = 1e-3;
    let mut m = Model::new(&s).unwrap();
    // a deformed state, so that no kernel sees the trivial reference configuration
    for _ in 0..200 {
        m.step();
    }
    m
}

fn kernels(c: &mut Criterion) {
    let mut m = model();
    println!("instruction set {:?}", m.disc.hexes.schedule.isa);
    let mut g = c.benchmark_group("kernels");
    g.throughput(Throughput::Elements(m.disc.hexes.len() as u64));
    g.bench_function("fe_element_step", |b| {
        b.iter(|| black_box(m.disc.hexes.accumulate::<false>(black_box(&m.state.node_x), &mut m.work.node_f)))
    });
    g.bench_function("fe_element_step_scalar_reference", |b| {
        b.iter(|| black_box(m.disc.hexes.accumulate_reference::<false>(black_box(&m.state.node_x), &mut m.work.node_f)))
    });
    g.throughput(Throughput::Elements(m.disc.bonds.len() as u64));
    // the kernel with its struct-of-arrays copies in and out (the stepper's scratch, kept)
    let mut scratch = LatticeScratch::default();
    g.bench_function("de_bond_step", |b| {
        b.iter(|| {
            black_box(m.disc.bonds.accumulate_on::<false>(
                None,
                black_box(&m.state.de_x),
                &m.work.de_rot,
                &mut m.work.de_f,
                &mut m.work.de_m,
                &mut [],
                &mut scratch,
            ))
        })
    });
    g.bench_function("de_bond_step_scalar_reference", |b| {
        b.iter(|| {
            black_box(m.disc.bonds.accumulate_reference::<false>(
                black_box(&m.state.de_x),
                &m.work.de_rot,
                &mut m.work.de_f,
                &mut m.work.de_m,
            ))
        })
    });
    g.throughput(Throughput::Elements(m.disc.four_point.len() as u64));
    g.bench_function("four_point_link_step", |b| {
        b.iter(|| {
            black_box(m.disc.four_point.accumulate::<false>(
                black_box(&m.state.de_x),
                &m.work.de_rot,
                &m.state.node_x,
                &mut m.work.de_f,
                &mut m.work.de_m,
                &mut m.work.node_f,
            ))
        })
    });
    let mut imp = m.state.impactor.clone().unwrap();
    g.throughput(Throughput::Elements((imp.nodes.len() + imp.des.len()) as u64));
    g.bench_function("impactor_contact_point_step", |b| {
        b.iter(|| {
            black_box(imp.accumulate::<false>(
                black_box(&m.state.node_x),
                &mut m.work.node_f,
                &m.state.de_x,
                &mut m.work.de_f,
            ))
        })
    });
    let sup = m.disc.supports.clone();
    g.throughput(Throughput::Elements((sup.lower.len() + sup.de.len()) as u64));
    g.bench_function("support_contact_pair_step", |b| {
        b.iter(|| {
            black_box(sup.accumulate::<false>(
                black_box(&m.state.node_x),
                &m.disc.node_x0,
                &mut m.work.node_f,
                &m.state.de_x,
                &mut m.work.de_f,
            ))
        })
    });
    g.throughput(Throughput::Elements(1));
    g.bench_function("whole_step", |b| b.iter(|| m.step()));
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30).measurement_time(std::time::Duration::from_secs(3));
    targets = kernels
}
criterion_main!(benches);
