//! A request to stop (`physics::work::interrupt`, what Ctrl-C in the Python package raises)
//! ends a shock-tube run between two steps, as it ends a finite-volume run (issue 49: the
//! gas solvers did not check, so `verify()` waited for its tube groups). In a process of its
//! own: the request is process-wide, and would stop the runs of tests beside it.

use blastlab::lab::tube::TubeSpec;
use blastlab::physics::exact::gas_riemann::GasError;
use blastlab::physics::gas::lagrangian::{run, TubeProblem};

#[test]
fn a_request_to_stop_ends_a_tube_run_between_steps() {
    let spec: TubeSpec = toml::from_str(
        r#"driver = "helium:10bar:2m"
driven = "air:1bar:1.5m"
cells = 2000"#,
    )
    .unwrap();
    let tube = spec.build().unwrap().tube;
    let p = TubeProblem {
        tube,
        t_end: 10e-3,
        gauges: Vec::new(),
    };
    // unasked, the run goes to its end
    let whole = run(&p).unwrap();
    assert!(whole.t_s.last().is_some_and(|t| (t - 10e-3).abs() < 1e-12));
    // asked, it stops at its next check (every 64 steps, the first before step one: at
    // t = 0), not at its end, and says so; not the input's fault
    let e = {
        let _stop = blastlab::physics::work::interrupt();
        run(&p).unwrap_err()
    };
    match &e {
        GasError::Interrupted(i) => assert_eq!(i.t_s, 0.0, "{i:?}"),
        other => panic!("{other}"),
    }
    assert!(!blastlab::error::Blame::is_bad_input(&e));
    // the request withdrawn, runs go to their end again, to the same bits
    assert_eq!(run(&p).unwrap().end_pa, whole.end_pa);
}
