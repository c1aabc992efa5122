//! Sparse symmetric matrices on one pattern and their Cholesky factors (faer).
//!
//! Every matrix of the heat method (heat step `M + tL`, the pinned Poisson matrix, the
//! Dirichlet heat step) lives on the same pattern — the vertex graph of the intrinsic
//! triangulation plus the diagonal — so the fill-reducing ordering and symbolic
//! factorization are computed once and shared.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par, Side};

use crate::error::GeodesicError;

/// Lower triangle (row ≥ column) of a symmetric `n × n` pattern in compressed columns,
/// row indices sorted within each column, diagonal first.
#[derive(Debug)]
pub(crate) struct Pattern {
    pub n: usize,
    pub col_ptr: Vec<usize>,
    pub row_idx: Vec<usize>,
}

impl Pattern {
    /// Builds the pattern from off-diagonal pairs (any order, duplicates allowed) plus the
    /// full diagonal.
    pub fn from_pairs(n: usize, pairs: &mut Vec<(u32, u32)>) -> Self {
        pairs.extend((0..n as u32).map(|i| (i, i)));
        // (column, row) with row >= column
        for p in pairs.iter_mut() {
            if p.0 > p.1 {
                *p = (p.1, p.0);
            }
        }
        pairs.sort_unstable();
        pairs.dedup();
        let mut col_ptr = vec![0usize; n + 1];
        for &(c, _) in pairs.iter() {
            col_ptr[c as usize + 1] += 1;
        }
        for i in 0..n {
            col_ptr[i + 1] += col_ptr[i];
        }
        let row_idx = pairs.iter().map(|&(_, r)| r as usize).collect();
        Self {
            n,
            col_ptr,
            row_idx,
        }
    }

    /// Position of entry (i, j) (either order) in the value array.
    #[inline]
    pub fn position(&self, i: usize, j: usize) -> Option<usize> {
        let (c, r) = if i <= j { (i, j) } else { (j, i) };
        let lo = self.col_ptr[c];
        let rows = &self.row_idx[lo..self.col_ptr[c + 1]];
        rows.binary_search(&r).ok().map(|k| lo + k)
    }

    /// Position of the diagonal entry of column `c` (always present, first in its column).
    #[inline]
    pub fn diagonal(&self, c: usize) -> usize {
        self.col_ptr[c]
    }

    fn symbolic(&self) -> SymbolicSparseColMat<usize> {
        SymbolicSparseColMat::new_checked(
            self.n,
            self.n,
            self.col_ptr.clone(),
            None,
            self.row_idx.clone(),
        )
    }
}

/// Shared ordering and symbolic factorization of a [`Pattern`].
#[derive(Debug)]
pub(crate) struct Symbolic {
    pattern: SymbolicSparseColMat<usize>,
    cholesky: SymbolicCholesky<usize>,
}

impl Symbolic {
    pub fn new(pattern: &Pattern) -> Result<Self, GeodesicError> {
        let pattern = pattern.symbolic();
        let cholesky = factorize_symbolic_cholesky(
            pattern.as_ref(),
            Side::Lower,
            SymmetricOrdering::Amd,
            Default::default(),
        )
        .map_err(|e| {
            GeodesicError::Solver(format!(
                "heat method: symbolic Cholesky analysis failed ({e:?})"
            ))
        })?;
        Ok(Self { pattern, cholesky })
    }

    /// Numeric Cholesky factor of the matrix with these lower-triangle `values`.
    pub fn factor(&self, values: &[f64], what: &str) -> Result<Vec<f64>, GeodesicError> {
        let par = Par::rayon(0);
        let mut l_values = vec![0.0f64; self.cholesky.len_val()];
        let mat = SparseColMatRef::new(self.pattern.as_ref(), values);
        let req = self
            .cholesky
            .factorize_numeric_llt_scratch::<f64>(par, Default::default());
        let mut buf = MemBuffer::try_new(req).map_err(|_| {
            GeodesicError::Solver(format!("heat method: out of memory factoring the {what}"))
        })?;
        self.cholesky
            .factorize_numeric_llt::<f64>(
                &mut l_values,
                mat,
                Side::Lower,
                Default::default(),
                par,
                MemStack::new(&mut buf),
                Default::default(),
            )
            .map_err(|e| {
                GeodesicError::Solver(format!(
                    "heat method: the {what} is not positive definite ({e:?}); the mesh may have degenerate triangles — try `gnathos convert --drop-degenerate`"
                ))
            })?;
        Ok(l_values)
    }

    /// Solves `A x = rhs` in place for every column of `rhs`, with `factor` from [`Self::factor`].
    pub fn solve_in_place(&self, factor: &[f64], rhs: MatMut<'_, f64>, par: Par) {
        let k = rhs.ncols();
        let mut buf = MemBuffer::new(self.cholesky.solve_in_place_scratch::<f64>(k, par));
        LltRef::new(&self.cholesky, factor).solve_in_place_with_conj(
            Conj::No,
            rhs,
            par,
            MemStack::new(&mut buf),
        );
    }

    /// Number of stored entries of the Cholesky factor.
    pub fn factor_len(&self) -> usize {
        self.cholesky.len_val()
    }
}
