//! The shock-tube prediction of issue 5: helium at 10 bar (2 m) into air at 1 bar (1.5 m),
//! 2000 cells, 10 ms, WAF and Godunov on the Lagrangian grid (target: under 1 s).

use blastlab::physics::exact::ideal_tube::gas;
use blastlab::physics::gas::lagrangian::{
    run, Area, Column, LeftEnd, Tube, TubeProblem, TubeScheme,
};
use criterion::{criterion_group, criterion_main, Criterion};
use std::time::Duration;

fn tube(scheme: TubeScheme) -> Tube {
    let (he, air) = (gas("helium").unwrap(), gas("air").unwrap());
    Tube {
        column: Column::sections(&[
            (he.at_rest(10e5, 293.15), 2.0, 1143),
            (air.at_rest(1e5, 293.15), 1.5, 857),
        ]),
        area: Area::Uniform,
        scheme,
        cfl: 0.9,
        left: LeftEnd::Wall,
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("tube_10ms_2000_cells");
    g.sample_size(10).measurement_time(Duration::from_secs(12));
    for (name, s) in [("waf", TubeScheme::Waf), ("godunov", TubeScheme::Godunov)] {
        let problem = TubeProblem {
            tube: tube(s),
            t_end: 10e-3,
            gauges: vec![3.455, 3.5],
        };
        let r = run(&problem).unwrap();
        eprintln!(
            "{name}: {} steps, {:.1} M cell updates",
            r.steps,
            r.steps as f64 * 2000.0 / 1e6
        );
        g.bench_function(name, |b| b.iter(|| run(&problem).unwrap()));
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
