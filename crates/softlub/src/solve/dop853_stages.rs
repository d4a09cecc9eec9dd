//! DOP853 stage combinations with only the nonzero coefficients of [`A`],
//! written out so that each stage compiles to straight-line vector code
//! (the coefficients are read from the table; constant indices fold).
//! Generated from the sparsity of `dop853_tableau::A`.

use super::dop853_tableau::{A, E3, E5};

/// `y + h * sum_j A[s][j] k[j]` for stage `s` in 1..16 (stage 12 is the
/// 8th-order solution).
#[inline(always)]
pub(super) fn stage_state<const N: usize>(
    s: usize,
    y: &[f64; N],
    k: &[[f64; N]; 16],
    h: f64,
) -> [f64; N] {
    match s {
        1 => std::array::from_fn(|i| y[i] + h * (A[1][0] * k[0][i])),
        2 => std::array::from_fn(|i| y[i] + h * (A[2][0] * k[0][i] + A[2][1] * k[1][i])),
        3 => std::array::from_fn(|i| y[i] + h * (A[3][0] * k[0][i] + A[3][2] * k[2][i])),
        4 => std::array::from_fn(|i| {
            y[i] + h * (A[4][0] * k[0][i] + A[4][2] * k[2][i] + A[4][3] * k[3][i])
        }),
        5 => std::array::from_fn(|i| {
            y[i] + h * (A[5][0] * k[0][i] + A[5][3] * k[3][i] + A[5][4] * k[4][i])
        }),
        6 => std::array::from_fn(|i| {
            y[i] + h
                * (A[6][0] * k[0][i] + A[6][3] * k[3][i] + A[6][4] * k[4][i] + A[6][5] * k[5][i])
        }),
        7 => std::array::from_fn(|i| {
            y[i] + h
                * (A[7][0] * k[0][i]
                    + A[7][3] * k[3][i]
                    + A[7][4] * k[4][i]
                    + A[7][5] * k[5][i]
                    + A[7][6] * k[6][i])
        }),
        8 => std::array::from_fn(|i| {
            y[i] + h
                * (A[8][0] * k[0][i]
                    + A[8][3] * k[3][i]
                    + A[8][4] * k[4][i]
                    + A[8][5] * k[5][i]
                    + A[8][6] * k[6][i]
                    + A[8][7] * k[7][i])
        }),
        9 => std::array::from_fn(|i| {
            y[i] + h
                * (A[9][0] * k[0][i]
                    + A[9][3] * k[3][i]
                    + A[9][4] * k[4][i]
                    + A[9][5] * k[5][i]
                    + A[9][6] * k[6][i]
                    + A[9][7] * k[7][i]
                    + A[9][8] * k[8][i])
        }),
        10 => std::array::from_fn(|i| {
            y[i] + h
                * (A[10][0] * k[0][i]
                    + A[10][3] * k[3][i]
                    + A[10][4] * k[4][i]
                    + A[10][5] * k[5][i]
                    + A[10][6] * k[6][i]
                    + A[10][7] * k[7][i]
                    + A[10][8] * k[8][i]
                    + A[10][9] * k[9][i])
        }),
        11 => std::array::from_fn(|i| {
            y[i] + h
                * (A[11][0] * k[0][i]
                    + A[11][3] * k[3][i]
                    + A[11][4] * k[4][i]
                    + A[11][5] * k[5][i]
                    + A[11][6] * k[6][i]
                    + A[11][7] * k[7][i]
                    + A[11][8] * k[8][i]
                    + A[11][9] * k[9][i]
                    + A[11][10] * k[10][i])
        }),
        12 => std::array::from_fn(|i| {
            y[i] + h
                * (A[12][0] * k[0][i]
                    + A[12][5] * k[5][i]
                    + A[12][6] * k[6][i]
                    + A[12][7] * k[7][i]
                    + A[12][8] * k[8][i]
                    + A[12][9] * k[9][i]
                    + A[12][10] * k[10][i]
                    + A[12][11] * k[11][i])
        }),
        13 => std::array::from_fn(|i| {
            y[i] + h
                * (A[13][0] * k[0][i]
                    + A[13][6] * k[6][i]
                    + A[13][7] * k[7][i]
                    + A[13][8] * k[8][i]
                    + A[13][9] * k[9][i]
                    + A[13][10] * k[10][i]
                    + A[13][11] * k[11][i]
                    + A[13][12] * k[12][i])
        }),
        14 => std::array::from_fn(|i| {
            y[i] + h
                * (A[14][0] * k[0][i]
                    + A[14][5] * k[5][i]
                    + A[14][6] * k[6][i]
                    + A[14][7] * k[7][i]
                    + A[14][10] * k[10][i]
                    + A[14][11] * k[11][i]
                    + A[14][12] * k[12][i]
                    + A[14][13] * k[13][i])
        }),
        15 => std::array::from_fn(|i| {
            y[i] + h
                * (A[15][0] * k[0][i]
                    + A[15][5] * k[5][i]
                    + A[15][6] * k[6][i]
                    + A[15][7] * k[7][i]
                    + A[15][8] * k[8][i]
                    + A[15][12] * k[12][i]
                    + A[15][13] * k[13][i]
                    + A[15][14] * k[14][i])
        }),
        _ => unreachable!("DOP853 has stages 1..16"),
    }
}

/// The 5th- and 3rd-order error estimates of component `i` (before the factor h).
#[inline(always)]
pub(super) fn error_terms<const N: usize>(k: &[[f64; N]; 16], i: usize) -> (f64, f64) {
    (
        E5[0] * k[0][i]
            + E5[5] * k[5][i]
            + E5[6] * k[6][i]
            + E5[7] * k[7][i]
            + E5[8] * k[8][i]
            + E5[9] * k[9][i]
            + E5[10] * k[10][i]
            + E5[11] * k[11][i],
        E3[0] * k[0][i]
            + E3[5] * k[5][i]
            + E3[6] * k[6][i]
            + E3[7] * k[7][i]
            + E3[8] * k[8][i]
            + E3[9] * k[9][i]
            + E3[10] * k[10][i]
            + E3[11] * k[11][i],
    )
}
