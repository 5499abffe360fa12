//! Small dense matrices of rational functions, exact: products, the
//! solution of a linear system, and the characteristic polynomial.
//!
//! A scheme's amplification matrix has a handful of rows, so the plain
//! algorithms are the right ones: Gauss–Jordan elimination with a pivot
//! whose nonzero-ness the sign engine certifies, and the Faddeev–LeVerrier
//! recurrence for `det(λI − G)`, whose result is then checked by
//! Cayley–Hamilton (`p(G) = 0` exactly), so a slip in the recurrence could
//! not pass unnoticed.

use crate::algebra::context::{Context, RatFun, TooLarge};
use crate::algebra::sign::SignSet;
use rug::Rational;

/// Why a matrix operation failed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MatrixError {
    /// The expressions grew beyond the work limit.
    TooLarge,
    /// No pivot could be certified nonzero (the system may be singular).
    Singular(usize),
}

impl From<TooLarge> for MatrixError {
    fn from(_: TooLarge) -> Self {
        MatrixError::TooLarge
    }
}

/// An `n × m` matrix of rational functions, row-major.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Matrix {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Entries, row by row.
    pub entries: Vec<RatFun>,
}

impl Matrix {
    /// The zero matrix.
    pub fn zero(rows: usize, cols: usize) -> Matrix {
        Matrix {
            rows,
            cols,
            entries: vec![RatFun::constant(Rational::new()); rows * cols],
        }
    }

    /// The identity.
    pub fn identity(n: usize) -> Matrix {
        let mut m = Matrix::zero(n, n);
        for i in 0..n {
            m.entries[i * n + i] = RatFun::constant(Rational::from(1));
        }
        m
    }

    /// Entry `(i, j)`.
    pub fn at(&self, i: usize, j: usize) -> &RatFun {
        &self.entries[i * self.cols + j]
    }

    fn set(&mut self, i: usize, j: usize, v: RatFun) {
        self.entries[i * self.cols + j] = v;
    }

    /// `self · other`.
    pub fn mul(&self, cx: &Context, other: &Matrix) -> Result<Matrix, TooLarge> {
        let mut out = Matrix::zero(self.rows, other.cols);
        for i in 0..self.rows {
            for j in 0..other.cols {
                let mut acc = RatFun::constant(Rational::new());
                for k in 0..self.cols {
                    let p = cx.mul(self.at(i, k), other.at(k, j))?;
                    acc = cx.add(&acc, &p)?;
                }
                out.set(i, j, acc);
            }
        }
        Ok(out)
    }

    /// `self + c·I`.
    fn add_scalar(&self, cx: &Context, c: &RatFun) -> Result<Matrix, TooLarge> {
        let mut out = self.clone();
        for i in 0..self.rows {
            let v = cx.add(self.at(i, i), c)?;
            out.set(i, i, v);
        }
        Ok(out)
    }

    fn trace(&self, cx: &Context) -> Result<RatFun, TooLarge> {
        let mut acc = RatFun::constant(Rational::new());
        for i in 0..self.rows {
            acc = cx.add(&acc, self.at(i, i))?;
        }
        Ok(acc)
    }

    /// `X` with `self · X = rhs`, by Gauss–Jordan elimination; each pivot is
    /// certified nonzero by the sign engine, else [`MatrixError::Singular`]
    /// names the column.
    pub fn solve(&self, cx: &Context, rhs: &Matrix) -> Result<Matrix, MatrixError> {
        let n = self.rows;
        let mut a = self.clone();
        let mut b = rhs.clone();
        for col in 0..n {
            let pivot = (col..n)
                .find(|&r| cx.sign(a.at(r, col)).within(SignSet::NONZERO))
                .ok_or(MatrixError::Singular(col))?;
            if pivot != col {
                for j in 0..n {
                    a.entries.swap(pivot * n + j, col * n + j);
                }
                for j in 0..b.cols {
                    b.entries.swap(pivot * b.cols + j, col * b.cols + j);
                }
            }
            let p = a.at(col, col).clone();
            for j in 0..n {
                let v = cx.div(a.at(col, j), &p)?;
                a.set(col, j, v);
            }
            for j in 0..b.cols {
                let v = cx.div(b.at(col, j), &p)?;
                b.set(col, j, v);
            }
            for r in 0..n {
                if r == col || a.at(r, col).is_zero() {
                    continue;
                }
                let f = a.at(r, col).clone();
                for j in 0..n {
                    let v = cx.sub(a.at(r, j), &cx.mul(&f, a.at(col, j))?)?;
                    a.set(r, j, v);
                }
                for j in 0..b.cols {
                    let v = cx.sub(b.at(r, j), &cx.mul(&f, b.at(col, j))?)?;
                    b.set(r, j, v);
                }
            }
        }
        Ok(b)
    }

    /// The coefficients `c_0, …, c_n` of `det(λI − self) = Σ c_k λ^k`
    /// (`c_n = 1`), by the Faddeev–LeVerrier recurrence.
    pub fn characteristic_polynomial(&self, cx: &Context) -> Result<Vec<RatFun>, TooLarge> {
        let n = self.rows;
        let mut c = vec![RatFun::constant(Rational::new()); n + 1];
        c[n] = RatFun::constant(Rational::from(1));
        let mut m = Matrix::zero(n, n);
        for k in 1..=n {
            // M_k = G·M_{k−1} + c_{n−k+1}·I; c_{n−k} = −tr(G·M_k)/k.
            m = self.mul(cx, &m)?.add_scalar(cx, &c[n - k + 1])?;
            let t = self.mul(cx, &m)?.trace(cx)?;
            let q = RatFun::constant(Rational::from((-1, k as i64)));
            c[n - k] = cx.mul(&t, &q)?;
        }
        Ok(c)
    }

    /// Whether `Σ c_k·self^k` is exactly the zero matrix (Cayley–Hamilton).
    pub fn annihilated_by(&self, cx: &Context, c: &[RatFun]) -> Result<bool, TooLarge> {
        let n = self.rows;
        // Horner: ((c_n·G + c_{n−1})·G + …) + c_0.
        let mut acc = Matrix::zero(n, n);
        for coefficient in c.iter().rev() {
            acc = acc.mul(cx, self)?.add_scalar(cx, coefficient)?;
        }
        Ok(acc.entries.iter().all(RatFun::is_zero))
    }
}
