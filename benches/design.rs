//! RPPL and design speed (`cargo bench --bench design`): L_cr of a 100 k-sample measured
//! history, and a 200 x 200 p_sigma-i_L design chart.

use blastlab::physics::design::chart;
use blastlab::physics::load::Load;
use blastlab::physics::rppl::Rppl;
use criterion::{criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let foam = Rppl {
        rho: 384.0,
        sigma0: 0.384e6,
        eps_d: 0.75,
    };
    let n = 100_000;
    let fs = 625e3;
    let fr = Load::Friedlander {
        p: 1.2e6,
        td: 0.15,
        b: 1.2,
    };
    let t: Vec<f64> = (0..n).map(|i| i as f64 / fs).collect();
    let p: Vec<f64> = t
        .iter()
        .map(|&x| fr.at(x) * (1.0 + 0.01 * (x * 2e5).sin()))
        .collect();
    let load = Load::Sampled { t, p };
    c.bench_function("rppl_l_cr_100k_samples", |b| {
        b.iter(|| foam.compaction(&load).expect("rppl"))
    });
    c.bench_function("design_chart_200x200", |b| {
        b.iter(|| chart((1.01, 100.0), (0.01, 2.0), 200, 200))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
