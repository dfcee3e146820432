//! Small dense linear algebra for the articulated model (docs/physics.md §11): a Cholesky
//! factorisation of the generalized mass matrix (symmetric positive definite, at most
//! [`DENSE`] rows) and Gaussian elimination with partial pivoting for the contact rows
//! (sliding friction makes them non-symmetric). Fixed-size arrays: nothing allocates.

// Index loops over small dense matrices read as the algebra does.
#![allow(clippy::needless_range_loop)]

/// Largest system these routines take: the contact rows of 17 nodes (two each) or the
/// velocities of a 16-rod figure (18), whichever is larger.
pub const DENSE: usize = 36;

/// A square matrix of up to [`DENSE`] rows; only the leading `n × n` block is used.
pub type Square = [[f64; DENSE]; DENSE];

/// Factor the leading `n × n` block of the symmetric positive definite `a` in place into
/// L·Lᵀ (L in the lower triangle, diagonal included). False if a pivot is not positive
/// (the matrix is not positive definite, or not finite).
pub fn cholesky<const N: usize>(a: &mut [[f64; N]; N], n: usize) -> bool {
    for j in 0..n {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt(); // the IEEE instruction (correctly rounded), not libm's software square root
        a[j][j] = d;
        let inv = 1.0 / d;
        for i in j + 1..n {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s * inv;
        }
    }
    true
}

/// Solve L·Lᵀ·x = b in place for the factor of [`cholesky`].
pub fn cholesky_solve<const N: usize>(l: &[[f64; N]; N], n: usize, b: &mut [f64]) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * b[k];
        }
        b[i] = s / l[i][i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[k][i] * b[k];
        }
        b[i] = s / l[i][i];
    }
}

/// Solve the leading `n × n` block of `a`·x = b by Gaussian elimination with partial
/// pivoting (the first row with the strictly largest magnitude), overwriting `a` and `b`;
/// x is left in `b`. False if a pivot is zero or not finite.
pub fn solve_general<const N: usize>(a: &mut [[f64; N]; N], n: usize, b: &mut [f64]) -> bool {
    for c in 0..n {
        let mut pivot = c;
        let mut largest = a[c][c].abs();
        for r in c + 1..n {
            if a[r][c].abs() > largest {
                pivot = r;
                largest = a[r][c].abs();
            }
        }
        if largest.is_nan() || largest == 0.0 {
            return false;
        }
        if pivot != c {
            a.swap(pivot, c);
            b.swap(pivot, c);
        }
        let inv = 1.0 / a[c][c];
        for r in c + 1..n {
            let f = a[r][c] * inv;
            if f != 0.0 {
                for k in c + 1..n {
                    a[r][k] -= f * a[c][k];
                }
                b[r] -= f * b[c];
            }
        }
    }
    for r in (0..n).rev() {
        let mut s = b[r];
        for k in r + 1..n {
            s -= a[r][k] * b[k];
        }
        b[r] = s / a[r][r];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_and_elimination_solve_what_they_factor() {
        // A = Bᵀ B + I for a fixed B: symmetric positive definite.
        let n = 7;
        let mut b = [[0.0; DENSE]; DENSE];
        for (i, row) in b.iter_mut().enumerate().take(n) {
            for (j, v) in row.iter_mut().enumerate().take(n) {
                *v = libm::sin((i * 7 + j * 3) as f64 + 0.5);
            }
        }
        let mut a = [[0.0; DENSE]; DENSE];
        for i in 0..n {
            for j in 0..n {
                a[i][j] = (0..n).map(|k| b[k][i] * b[k][j]).sum::<f64>() + if i == j { 1.0 } else { 0.0 };
            }
        }
        let x: Vec<f64> = (0..n).map(|i| i as f64 - 2.5).collect();
        let rhs: Vec<f64> = (0..n).map(|i| (0..n).map(|j| a[i][j] * x[j]).sum()).collect();
        let mut l = a;
        assert!(cholesky(&mut l, n));
        let mut y = rhs.clone();
        cholesky_solve(&l, n, &mut y);
        let mut g = a;
        g[0][1] += 0.3; // no longer symmetric
        let rhs_g: Vec<f64> = (0..n).map(|i| (0..n).map(|j| g[i][j] * x[j]).sum()).collect();
        let mut z = rhs_g.clone();
        assert!(solve_general(&mut g, n, &mut z));
        for i in 0..n {
            assert!((y[i] - x[i]).abs() < 1e-12, "cholesky {i}: {} vs {}", y[i], x[i]);
            assert!((z[i] - x[i]).abs() < 1e-12, "elimination {i}: {} vs {}", z[i], x[i]);
        }
        let mut not_pd = a;
        not_pd[3][3] = -1.0;
        assert!(!cholesky(&mut not_pd, n));
    }
}
