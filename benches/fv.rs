//! Finite-volume speed (`cargo bench --bench fv`): cement-384, 100 cells, a 10 ms blast, on
//! one core; cell updates per second are the figure (BENCHMARKS.md). The last case breaks in
//! tension (issue 29).

use blastlab::physics::fv::{self, Distal, Drive, Foam, Limiter, Problem, Scheme};
use blastlab::physics::load::Load;
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn cement_blast(scheme: Scheme) -> Problem {
    let m = blastlab::lab::materials::resolve("cement-384").expect("library");
    let env = m.envelope.expect("cement-384 has an envelope");
    Problem {
        foam: Foam::new(env, m.rho_kg_m3).expect("cement-384"),
        length_m: 0.1,
        cells: 100,
        cfl: 0.6,
        scheme,
        // a shock-tube blast of the seed's range (Sec 5.4): 2 MPa, 6 ms positive phase
        drive: Drive::Pressure(Load::Friedlander {
            p: 2e6,
            td: 6e-3,
            b: 1.5,
        }),
        distal: Distal::Fixed,
        initial_stress: 0.0,
        t_end: 10e-3,
        profile_times: vec![],
        xt_rows: 0,
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("fv_cement384_100cells_10ms");
    for (name, scheme) in [
        ("waf_vanleer", Scheme::Waf(Limiter::VanLeer)),
        ("godunov", Scheme::Godunov),
    ] {
        let p = cement_blast(scheme);
        let updates = fv::run(&p).expect("run").stats.cell_updates;
        g.throughput(Throughput::Elements(updates));
        g.bench_function(name, |b| b.iter(|| fv::run(&p).expect("run")));
    }
    // the same blast on a foam that cannot pull (issue 29): 80 kPa, a fifth of its
    // crushing stress; the bar cracks and lets go of the wall
    let mut p = cement_blast(Scheme::Waf(Limiter::VanLeer));
    p.foam = p.foam.with_tension(blastlab::physics::material::Tension {
        strength_pa: 80e3,
        crushed_strain: 0.05,
        bond_pa: None,
    });
    let updates = fv::run(&p).expect("run").stats.cell_updates;
    g.throughput(Throughput::Elements(updates));
    g.bench_function("waf_vanleer_tension_80kpa", |b| {
        b.iter(|| fv::run(&p).expect("run"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
