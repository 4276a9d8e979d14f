//! A small exact linear-program solver for the reference circles: minimise c . x over free
//! x in R^D (D = 3 or 4) subject to g_i . x >= h_i for many rows i.
//!
//! Why our own: the problems have three or four unknowns and thousands of constraints, which a
//! revised simplex on the dual (D equality rows, one column per constraint, a D x D basis
//! inverted afresh each pivot) solves in microseconds without a general LP crate's setup cost,
//! and the optimal basis *is* the set of contact points the standard asks for. The dual is
//!     maximise h . y  subject to  sum_i y_i g_i = c,  y >= 0,
//! whose optimal basis multipliers are the primal x. Dantzig pricing, with Bland's rule after
//! any degenerate pivot (symmetric lobed profiles tie many points), which rules out cycling.

/// Optimal solution: x, and the D constraints of the optimal basis with their dual weights
/// (a weight > 0 marks a contact; index `usize::MAX` is a row the problem left redundant).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LpSolution<const D: usize> {
    pub x: [f64; D],
    pub active: [usize; D],
    pub weight: [f64; D],
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum LpError {
    /// No y >= 0 combines the rows into c: the primal is unbounded (the points do not
    /// surround the centre, for the circles).
    Infeasible,
    /// The primal has no feasible point (cannot happen for the circle problems).
    Unbounded,
    Iterations(usize),
}

/// The same LP solved by constraint generation: solve on the rows `seed` names, add the most
/// violated of the others, repeat until none is violated, which is then optimal for all rows
/// (the optimum of a relaxation that is feasible for the full problem). The circles' optimum
/// rests on three or four rows among thousands, so the LPs stay tiny and the cost is a few
/// O(m) violation scans. Falls back to the full LP if a subset leaves the problem unbounded.
pub(crate) fn solve_by_generation<const D: usize>(rows: &[[f64; D]], rhs: &[f64], c: [f64; D], seed: &mut Vec<usize>) -> Result<LpSolution<D>, LpError> {
    const ADD_PER_ROUND: usize = 16;
    let m = rows.len();
    seed.sort_unstable();
    seed.dedup();
    let mut sub_rows: Vec<[f64; D]> = Vec::new();
    let mut sub_rhs: Vec<f64> = Vec::new();
    let mut violated: Vec<(f64, usize)> = Vec::new();
    for _ in 0..m {
        sub_rows.clear();
        sub_rhs.clear();
        sub_rows.extend(seed.iter().map(|&i| rows[i]));
        sub_rhs.extend(seed.iter().map(|&i| rhs[i]));
        let sol = match solve(&sub_rows, &sub_rhs, c) {
            Ok(s) => s,
            Err(LpError::Infeasible) => return solve(rows, rhs, c),
            Err(e) => return Err(e),
        };
        violated.clear();
        for i in 0..m {
            let slack = dot(&rows[i], &sol.x) - rhs[i];
            if slack < -TOL_FEASIBLE {
                violated.push((slack, i));
            }
        }
        if violated.is_empty() {
            let active = sol.active.map(|k| if k == usize::MAX { k } else { seed[k] });
            return Ok(LpSolution { x: sol.x, active, weight: sol.weight });
        }
        if violated.len() > ADD_PER_ROUND {
            violated.select_nth_unstable_by(ADD_PER_ROUND, |a, b| a.0.total_cmp(&b.0));
            violated.truncate(ADD_PER_ROUND);
        }
        seed.extend(violated.iter().map(|v| v.1));
        seed.sort_unstable();
        seed.dedup();
    }
    Err(LpError::Iterations(m))
}

/// Scale of the data the tolerances are set for: callers normalise their rows to O(1).
const TOL_PRICE: f64 = 1e-11;
const TOL_PIVOT: f64 = 1e-11;
const TOL_FEASIBLE: f64 = 1e-12;

pub(crate) fn solve<const D: usize>(rows: &[[f64; D]], rhs: &[f64], c: [f64; D]) -> Result<LpSolution<D>, LpError> {
    let m = rows.len();
    // Flip equality rows so the right-hand side is >= 0 and the artificial basis is feasible.
    let mut sign = [1.0; D];
    let mut b = [0.0; D];
    for j in 0..D {
        if c[j] < 0.0 {
            sign[j] = -1.0;
        }
        b[j] = sign[j] * c[j];
    }
    let column = |k: usize| -> [f64; D] {
        let mut a = [0.0; D];
        if k < m {
            for j in 0..D {
                a[j] = sign[j] * rows[k][j];
            }
        } else {
            a[k - m] = 1.0;
        }
        a
    };
    let mut basis: [usize; D] = std::array::from_fn(|j| m + j);
    let max_iter = 50 * (m + D);
    let mut iterations = 0;
    let mut last_degenerate = false;

    for phase in [1, 2] {
        let cost = |k: usize| -> f64 {
            match (phase, k < m) {
                (1, true) => 0.0,
                (1, false) => -1.0,
                (_, true) => rhs[k],
                (_, false) => 0.0,
            }
        };
        loop {
            iterations += 1;
            if iterations > max_iter {
                return Err(LpError::Iterations(iterations));
            }
            let binv = invert(&basis.map(column)).ok_or(LpError::Infeasible)?;
            let y = mat_vec(&binv, &b);
            let mut pi = [0.0; D];
            for r in 0..D {
                let cb = cost(basis[r]);
                for j in 0..D {
                    pi[j] += cb * binv[r][j];
                }
            }
            // Pricing over the real columns only: artificials never re-enter.
            let mut entering = None;
            let mut best = TOL_PRICE;
            for k in 0..m {
                if basis.contains(&k) {
                    continue;
                }
                let a = column(k);
                let d = cost(k) - dot(&pi, &a);
                if d > best {
                    entering = Some(k);
                    if last_degenerate {
                        break;
                    }
                    best = d;
                }
            }
            let Some(k) = entering else {
                if phase == 1 {
                    let infeasibility: f64 = (0..D).filter(|&r| basis[r] >= m).map(|r| y[r]).sum();
                    if infeasibility > 1e-9 {
                        return Err(LpError::Infeasible);
                    }
                    drive_out_artificials(&mut basis, m, &column)?;
                } else {
                    let mut x = [0.0; D];
                    for j in 0..D {
                        x[j] = sign[j] * pi[j];
                    }
                    let active = basis.map(|k| if k < m { k } else { usize::MAX });
                    return Ok(LpSolution { x, active, weight: y });
                }
                break;
            };
            let w = mat_vec(&binv, &column(k));
            let mut leave = None;
            let mut ratio = f64::INFINITY;
            for r in 0..D {
                if w[r] > TOL_PIVOT {
                    let t = y[r].max(0.0) / w[r];
                    let better = t < ratio - 1e-15 || (t <= ratio + 1e-15 && leave.is_some_and(|l: usize| basis[r] < basis[l]));
                    if leave.is_none() || better {
                        leave = Some(r);
                        ratio = t;
                    }
                }
            }
            let Some(r) = leave else {
                return Err(LpError::Unbounded);
            };
            last_degenerate = ratio <= 1e-14;
            basis[r] = k;
        }
    }
    unreachable!("phase 2 returns or errs")
}

/// After phase 1, swaps basic artificials (at zero level) for real columns, so phase 2 cannot
/// lift them off zero.
fn drive_out_artificials<const D: usize>(basis: &mut [usize; D], m: usize, column: &dyn Fn(usize) -> [f64; D]) -> Result<(), LpError> {
    for r in 0..D {
        if basis[r] < m {
            continue;
        }
        let binv = invert(&basis.map(column)).ok_or(LpError::Infeasible)?;
        let replacement = (0..m).filter(|k| !basis.contains(k)).find(|&k| dot(&binv[r], &column(k)).abs() > 1e-9);
        match replacement {
            Some(k) => basis[r] = k,
            None => return Err(LpError::Infeasible),
        }
    }
    Ok(())
}

fn dot<const D: usize>(a: &[f64; D], b: &[f64; D]) -> f64 {
    (0..D).map(|j| a[j] * b[j]).sum()
}

fn mat_vec<const D: usize>(a: &[[f64; D]; D], v: &[f64; D]) -> [f64; D] {
    std::array::from_fn(|r| dot(&a[r], v))
}

/// Inverse of the matrix whose *columns* are `cols`, by Gauss-Jordan with partial pivoting.
fn invert<const D: usize>(cols: &[[f64; D]; D]) -> Option<[[f64; D]; D]> {
    let mut a: [[f64; D]; D] = std::array::from_fn(|r| std::array::from_fn(|c| cols[c][r]));
    let mut inv: [[f64; D]; D] = std::array::from_fn(|r| std::array::from_fn(|c| if r == c { 1.0 } else { 0.0 }));
    for col in 0..D {
        let p = (col..D).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[p][col].abs() < 1e-13 {
            return None;
        }
        a.swap(col, p);
        inv.swap(col, p);
        let d = a[col][col];
        for c in 0..D {
            a[col][c] /= d;
            inv[col][c] /= d;
        }
        for r in 0..D {
            if r != col {
                let f = a[r][col];
                if f != 0.0 {
                    for c in 0..D {
                        a[r][c] -= f * a[col][c];
                        inv[r][c] -= f * inv[col][c];
                    }
                }
            }
        }
    }
    Some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smallest_enclosing_interval_of_a_linear_model() {
        // minimise R s.t. u_i . d + R >= rho_i for three directions 120 deg apart: the circle
        // through three points is the answer, with all three active.
        let dirs: Vec<[f64; 3]> = (0..3)
            .map(|i| {
                let a = 2.0 * std::f64::consts::PI * i as f64 / 3.0;
                [a.cos(), a.sin(), 1.0]
            })
            .collect();
        let rho = [1.0, 0.0, 0.0];
        let s = solve(&dirs, &rho, [0.0, 0.0, 1.0]).unwrap();
        for (g, h) in dirs.iter().zip(rho) {
            assert!((dot(g, &s.x) - h).abs() < 1e-12);
        }
        assert!(s.weight.iter().all(|&w| w > 0.0));
    }

    #[test]
    fn points_on_one_side_leave_the_problem_unbounded() {
        let rows = [[1.0, 0.0, 1.0], [0.9, 0.1, 1.0], [0.8, -0.2, 1.0]];
        assert_eq!(solve(&rows, &[0.0, 0.0, 0.0], [0.0, 0.0, 1.0]).unwrap_err(), LpError::Infeasible);
    }
}
