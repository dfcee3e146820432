//! Eigen-decomposition of a symmetric matrix: Householder tridiagonalisation followed by
//! the implicit QL algorithm (`tred2`/`tql2` of EISPACK, as in JAMA). Plain `f64`
//! arithmetic and libm `sqrt`/`hypot`, so it is deterministic natively and in WebAssembly.
//! CMA-ES uses it for its covariance matrix (n ≈ 300 for the study's genomes).

// Index loops mirror EISPACK's code; negated comparisons are deliberate (they are true for
// NaN, which must count as failure).
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

/// Eigen-decomposition of the symmetric `n × n` row-major matrix `a`: eigenvalues in
/// ascending order and the matching orthonormal eigenvectors as the *columns* of a
/// row-major matrix. `None` if `a` has a non-finite entry or QL does not converge.
pub fn symmetric_eigen(a: &[f64], n: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    if a.len() != n * n || a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    if n == 0 {
        return Some((Vec::new(), Vec::new()));
    }
    // `a` is symmetric, so it is its own transpose: tred2/tql2 work on Vᵀ (see `at`).
    let mut v = a.to_vec();
    let mut d = vec![0.0; n];
    let mut e = vec![0.0; n];
    tred2(n, &mut v, &mut d, &mut e);
    if !tql2(n, &mut v, &mut d, &mut e) {
        return None;
    }
    // Sort ascending, moving the eigenvector columns along.
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&i, &j| d[i].partial_cmp(&d[j]).unwrap_or(core::cmp::Ordering::Equal));
    let values: Vec<f64> = idx.iter().map(|&i| d[i]).collect();
    let mut vectors = vec![0.0; n * n];
    for (col, &src) in idx.iter().enumerate() {
        for r in 0..n {
            vectors[r * n + col] = v[src * n + r];
        }
    }
    if values.iter().chain(&vectors).any(|x| !x.is_finite()) {
        return None;
    }
    Some((values, vectors))
}

/// Householder reduction to tridiagonal form (EISPACK tred2, via JAMA). On return `v`
/// holds the orthogonal transformation, `d` the diagonal and `e[1..]` the off-diagonal.
fn tred2(n: usize, v: &mut [f64], d: &mut [f64], e: &mut [f64]) {
    // Element (i, j) of V lives at j·n + i: the storage holds Vᵀ, so the inner loops
    // (which walk down columns of V) run along contiguous memory.
    let at = |i: usize, j: usize| j * n + i;
    for j in 0..n {
        d[j] = v[at(n - 1, j)];
    }
    for i in (1..n).rev() {
        let mut scale = 0.0;
        let mut h = 0.0;
        for k in 0..i {
            scale += d[k].abs();
        }
        if scale == 0.0 {
            e[i] = d[i - 1];
            for j in 0..i {
                d[j] = v[at(i - 1, j)];
                v[at(i, j)] = 0.0;
                v[at(j, i)] = 0.0;
            }
        } else {
            for k in 0..i {
                d[k] /= scale;
                h += d[k] * d[k];
            }
            let mut f = d[i - 1];
            let mut g = libm::sqrt(h);
            if f > 0.0 {
                g = -g;
            }
            e[i] = scale * g;
            h -= f * g;
            d[i - 1] = f - g;
            for x in e.iter_mut().take(i) {
                *x = 0.0;
            }
            for j in 0..i {
                f = d[j];
                v[at(j, i)] = f;
                g = e[j] + v[at(j, j)] * f;
                for k in j + 1..i {
                    g += v[at(k, j)] * d[k];
                    e[k] += v[at(k, j)] * f;
                }
                e[j] = g;
            }
            f = 0.0;
            for j in 0..i {
                e[j] /= h;
                f += e[j] * d[j];
            }
            let hh = f / (h + h);
            for j in 0..i {
                e[j] -= hh * d[j];
            }
            for j in 0..i {
                f = d[j];
                g = e[j];
                for k in j..i {
                    v[at(k, j)] -= f * e[k] + g * d[k];
                }
                d[j] = v[at(i - 1, j)];
                v[at(i, j)] = 0.0;
            }
        }
        d[i] = h;
    }
    // Accumulate transformations.
    for i in 0..n - 1 {
        v[at(n - 1, i)] = v[at(i, i)];
        v[at(i, i)] = 1.0;
        let h = d[i + 1];
        if h != 0.0 {
            for k in 0..=i {
                d[k] = v[at(k, i + 1)] / h;
            }
            for j in 0..=i {
                let mut g = 0.0;
                for k in 0..=i {
                    g += v[at(k, i + 1)] * v[at(k, j)];
                }
                for k in 0..=i {
                    v[at(k, j)] -= g * d[k];
                }
            }
        }
        for k in 0..=i {
            v[at(k, i + 1)] = 0.0;
        }
    }
    for j in 0..n {
        d[j] = v[at(n - 1, j)];
        v[at(n - 1, j)] = 0.0;
    }
    v[at(n - 1, n - 1)] = 1.0;
    e[0] = 0.0;
}

/// Symmetric tridiagonal QL with implicit shifts (EISPACK tql2, via JAMA). False if an
/// eigenvalue needs more than 64 iterations (not seen on finite input).
fn tql2(n: usize, v: &mut [f64], d: &mut [f64], e: &mut [f64]) -> bool {
    // As in `tred2`, `v` holds Vᵀ.
    for i in 1..n {
        e[i - 1] = e[i];
    }
    e[n - 1] = 0.0;
    let mut f = 0.0;
    let mut tst1: f64 = 0.0;
    let eps = f64::EPSILON;
    for l in 0..n {
        tst1 = tst1.max(d[l].abs() + e[l].abs());
        let mut m = l;
        while m < n - 1 && e[m].abs() > eps * tst1 {
            m += 1;
        }
        if m > l {
            let mut iter = 0;
            loop {
                iter += 1;
                if iter > 64 {
                    return false;
                }
                // Implicit shift.
                let mut g = d[l];
                let mut p = (d[l + 1] - g) / (2.0 * e[l]);
                let mut r = libm::hypot(p, 1.0);
                if p < 0.0 {
                    r = -r;
                }
                d[l] = e[l] / (p + r);
                d[l + 1] = e[l] * (p + r);
                let dl1 = d[l + 1];
                let mut h = g - d[l];
                for x in d.iter_mut().take(n).skip(l + 2) {
                    *x -= h;
                }
                f += h;
                // Implicit QL transformation.
                p = d[m];
                let mut c = 1.0;
                let mut c2 = c;
                let mut c3 = c;
                let el1 = e[l + 1];
                let mut s = 0.0;
                let mut s2 = 0.0;
                for i in (l..m).rev() {
                    c3 = c2;
                    c2 = c;
                    s2 = s;
                    g = c * e[i];
                    h = c * p;
                    r = libm::hypot(p, e[i]);
                    e[i + 1] = s * r;
                    s = e[i] / r;
                    c = p / r;
                    p = c * d[i] - s * g;
                    d[i + 1] = h + s * (c * g + s * d[i]);
                    // Accumulate the transformation: columns i and i + 1 of V are rows of
                    // the stored Vᵀ.
                    let (head, tail) = v.split_at_mut((i + 1) * n);
                    for (vi, vi1) in head[i * n..].iter_mut().zip(&mut tail[..n]) {
                        let t = *vi1;
                        *vi1 = s * *vi + c * t;
                        *vi = c * *vi - s * t;
                    }
                }
                p = -s * s2 * c3 * el1 * e[l] / dl1;
                e[l] = s * p;
                d[l] = c * p;
                if !(e[l].abs() > eps * tst1) {
                    break;
                }
            }
        }
        d[l] += f;
        e[l] = 0.0;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Rng;

    fn random_symmetric(n: usize, seed: u64) -> Vec<f64> {
        let mut rng = Rng::new(seed);
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in i..n {
                let x = rng.normal();
                a[i * n + j] = x;
                a[j * n + i] = x;
            }
        }
        a
    }

    fn check_decomposition(a: &[f64], n: usize, tol: f64) {
        let (vals, vecs) = symmetric_eigen(a, n).expect("decomposes");
        assert!(vals.windows(2).all(|w| w[0] <= w[1]), "ascending");
        let scale = a.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for i in 0..n {
            for j in 0..n {
                // A·v_j = λ_j·v_j, and VᵀV = I.
                let av: f64 = (0..n).map(|k| a[i * n + k] * vecs[k * n + j]).sum();
                assert!((av - vals[j] * vecs[i * n + j]).abs() < tol * scale, "A v != λ v at ({i},{j})");
                let dot: f64 = (0..n).map(|k| vecs[k * n + i] * vecs[k * n + j]).sum();
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((dot - want).abs() < tol, "not orthonormal at ({i},{j}): {dot}");
            }
        }
    }

    #[test]
    fn eigen_solver_on_random_and_degenerate_matrices() {
        for (n, seed) in [(1, 0), (2, 1), (7, 2), (40, 3)] {
            check_decomposition(&random_symmetric(n, seed), n, 1e-10);
        }
        // Diagonal with repeated eigenvalues, zero matrix, rank one.
        let mut diag = vec![0.0; 25];
        for (i, v) in [3.0, 1.0, 3.0, -2.0, 1.0].iter().enumerate() {
            diag[i * 5 + i] = *v;
        }
        check_decomposition(&diag, 5, 1e-12);
        let (vals, _) = symmetric_eigen(&diag, 5).unwrap();
        assert_eq!(vals, vec![-2.0, 1.0, 1.0, 3.0, 3.0]);
        check_decomposition(&[0.0; 16], 4, 1e-12);
        let u = [1.0, 2.0, -1.0, 0.5];
        let r1: Vec<f64> = (0..16).map(|k| u[k / 4] * u[k % 4]).collect();
        check_decomposition(&r1, 4, 1e-12);
        let (vals, _) = symmetric_eigen(&r1, 4).unwrap();
        assert!((vals[3] - 6.25).abs() < 1e-12 && vals[0].abs() < 1e-12);
        assert!(symmetric_eigen(&[f64::NAN], 1).is_none());
    }

    #[test]
    fn eigen_solver_at_genome_size() {
        // The BSR genome of Mr. Star-Man has 290 genes.
        let n = 290;
        check_decomposition(&random_symmetric(n, 9), n, 1e-9);
    }
}
