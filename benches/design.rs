//! RPPL and design speed (`cargo bench --bench design`): L_cr of a 100 k-sample measured
//! history, and a 200 x 200 p_sigma-i_L design chart.

use blastlab::physics::design::{assess, chart, Structure};
use blastlab::physics::load::Load;
use blastlab::physics::rppl::Rppl;
use blastlab::report::design_charts::design_charts;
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
    let load = Load::sampled(t, p);
    c.bench_function("rppl_l_cr_100k_samples", |b| {
        b.iter(|| foam.compaction(&load).expect("rppl"))
    });
    c.bench_function("design_chart_200x200", |b| {
        b.iter(|| chart((1.01, 100.0), (0.01, 2.0), 200, 200))
    });
    // the three SVG charts of `blastlab design --svg` for the seed's five threats
    let foam = Rppl {
        rho: 60.0,
        sigma0: 3.27e6,
        eps_d: 0.5,
    };
    let st = Structure {
        k: 5.38e8,
        m: 193.53,
        yc: 0.01,
        sigma_as: Some(3.27e6),
    };
    let blasts = [
        (6e6, 3.3e3),
        (7.7e6, 3.0e3),
        (5e6, 2.8e3),
        (10e6, 2.5e3),
        (9e6, 2.0e3),
    ];
    let rows: Vec<_> = blasts
        .iter()
        .map(|&(p, i)| assess(&foam, &st, 1.0, p, i))
        .collect();
    let req = rows.iter().map(|r| r.l_cr_m).fold(0.0, f64::max);
    c.bench_function("design_svg_charts", |b| {
        b.iter(|| design_charts(&foam, &st, &blasts, &rows, req))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
