//! Root bracketing by bisection, and minimisation in two parameters by Nelder-Mead (reflection 1, expansion 2, contraction
//! 1/2, shrink 1/2), for the small least-squares fits (Friedlander pulses, foam envelopes)
//! whose remaining parameters are linear and solved in closed form inside the objective.

/// Minimise `f` from `start`, with initial steps `step`; stops when the simplex's values
/// agree to `rel_tol` or after `max_iter` iterations. Returns (argmin, min).
pub fn nelder_mead_2d(
    f: impl Fn([f64; 2]) -> f64,
    start: [f64; 2],
    step: [f64; 2],
    rel_tol: f64,
    max_iter: usize,
) -> ([f64; 2], f64) {
    let mut simplex = [
        start,
        [start[0] + step[0], start[1]],
        [start[0], start[1] + step[1]],
    ];
    let mut vals = simplex.map(&f);
    for _ in 0..max_iter {
        let mut idx = [0, 1, 2];
        idx.sort_by(|&a, &b| vals[a].total_cmp(&vals[b]));
        simplex = idx.map(|i| simplex[i]);
        vals = idx.map(|i| vals[i]);
        if (vals[2] - vals[0]).abs() <= rel_tol * vals[0].abs().max(1e-300) {
            break;
        }
        let c = [
            (simplex[0][0] + simplex[1][0]) / 2.0,
            (simplex[0][1] + simplex[1][1]) / 2.0,
        ];
        let pt = |t: f64| {
            [
                c[0] + t * (simplex[2][0] - c[0]),
                c[1] + t * (simplex[2][1] - c[1]),
            ]
        };
        let r = pt(-1.0);
        let fr = f(r);
        if fr < vals[0] {
            let e = pt(-2.0);
            let fe = f(e);
            (simplex[2], vals[2]) = if fe < fr { (e, fe) } else { (r, fr) };
        } else if fr < vals[1] {
            (simplex[2], vals[2]) = (r, fr);
        } else {
            let k = pt(0.5);
            let fk = f(k);
            if fk < vals[2] {
                (simplex[2], vals[2]) = (k, fk);
            } else {
                for s in 1..3 {
                    simplex[s] = [
                        (simplex[0][0] + simplex[s][0]) / 2.0,
                        (simplex[0][1] + simplex[s][1]) / 2.0,
                    ];
                    vals[s] = f(simplex[s]);
                }
            }
        }
    }
    let i = (0..3)
        .min_by(|&a, &b| vals[a].total_cmp(&vals[b]))
        .unwrap_or(0);
    (simplex[i], vals[i])
}

/// The point where `f` changes from positive (at `lo`) to non-positive (at `hi`), bisected to
/// round-off (at most 200 halvings). Callers bracket the root first.
pub fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    #[test]
    fn bisects_to_round_off() {
        let r = super::bisect(|x| 2.0 - x * x, 0.0, 2.0);
        assert!((r - 2f64.sqrt()).abs() < 4e-16);
    }

    #[test]
    fn finds_the_rosenbrock_minimum() {
        let f = |v: [f64; 2]| (1.0 - v[0]).powi(2) + 100.0 * (v[1] - v[0] * v[0]).powi(2);
        let (x, fx) = super::nelder_mead_2d(f, [-1.2, 1.0], [0.1, 0.1], 1e-15, 5000);
        assert!(
            (x[0] - 1.0).abs() < 1e-5 && (x[1] - 1.0).abs() < 1e-5 && fx < 1e-10,
            "{x:?}"
        );
    }
}
