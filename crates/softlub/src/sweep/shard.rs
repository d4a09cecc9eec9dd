//! How a sweep is split into shards: which chunks shard `K/N` computes, and
//! the chunk size that gives every shard work.
//!
//! A sweep of `R` rows is stored in chunks of `chunk_size` rows (chunk `c`
//! holds rows `c * chunk_size ..`, the last one may be shorter). Shard `K` of
//! `N` (1-based) computes the chunks `c` with `c mod N = K - 1`: chunks are
//! interleaved, so neighbouring chunks, which cost about the same, go to
//! different shards, and the shards' chunk counts differ by at most one.
//!
//! With the default 4096-row chunks a medium sweep has fewer chunks than
//! shards (8241 rows in 8 shards: 3 chunks, 5 idle shards).
//! [`balanced_chunk_size`] picks a smaller chunk size in that case so that
//! every shard gets work. The rows of a sweep do not depend on the chunk
//! size, so the merged `results.csv` is byte-identical to a one-process run
//! whatever chunk size the shards use.

/// Chunks per shard that [`balanced_chunk_size`] aims for when the sweep is
/// small: several chunks each keep the interleaving's cost balance and let a
/// pre-empted shard resume with little lost work.
pub const CHUNKS_PER_SHARD: u64 = 4;

/// The chunks of shard `k` of `n` (1-based `k`) among `chunks` chunks, in
/// increasing order: `c` with `c mod n = k - 1`. Empty when `k` is not in
/// `1..=n`.
pub fn shard_chunks(k: u64, n: u64, chunks: u64) -> impl Iterator<Item = u64> {
    let valid = n >= 1 && (1..=n).contains(&k);
    let start = if valid { k - 1 } else { chunks };
    (start..chunks).step_by(n.max(1) as usize)
}

/// Rows per chunk for a sweep of `rows` rows in `shards` shards: `default`
/// when the sweep has at least [`CHUNKS_PER_SHARD`] chunks of that size per
/// shard, else `floor(rows / (CHUNKS_PER_SHARD * shards))`, at least 1. With
/// this size every shard gets work whenever `rows >= shards`, and the
/// shards' row counts differ by at most one chunk.
pub fn balanced_chunk_size(rows: u64, shards: u64, default: u64) -> u64 {
    let per = rows / shards.max(1).saturating_mul(CHUNKS_PER_SHARD);
    per.clamp(1, default.max(1))
}

/// Rows `[start, end)` of chunk `c` of a sweep of `rows` rows in chunks of
/// `chunk_size` rows.
pub fn chunk_rows(c: u64, chunk_size: u64, rows: u64) -> (u64, u64) {
    let start = c.saturating_mul(chunk_size).min(rows);
    (start, start.saturating_add(chunk_size).min(rows))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn rows_of(k: u64, n: u64, cs: u64, rows: u64) -> u64 {
        let chunks = rows.div_ceil(cs);
        shard_chunks(k, n, chunks)
            .map(|c| {
                let (a, b) = chunk_rows(c, cs, rows);
                b - a
            })
            .sum()
    }

    #[test]
    fn the_issue_case_8241_rows_in_8_shards_keeps_every_shard_busy() {
        // With 4096-row chunks: 3 chunks, shards 4..8 idle.
        assert_eq!(
            (1..=8).filter(|&k| rows_of(k, 8, 4096, 8241) == 0).count(),
            5
        );
        let cs = balanced_chunk_size(8241, 8, 4096);
        assert_eq!(cs, 257); // floor(8241 / 32)
        let sizes: Vec<u64> = (1..=8).map(|k| rows_of(k, 8, cs, 8241)).collect();
        assert!(sizes.iter().all(|&r| r > 0), "{sizes:?}");
        assert_eq!(sizes.iter().sum::<u64>(), 8241);
        // Large sweeps keep the default.
        assert_eq!(balanced_chunk_size(10_000_000, 32, 4096), 4096);
    }

    proptest! {
        /// Every chunk belongs to exactly one shard; chunk counts and row
        /// counts differ by at most one chunk between shards; with the
        /// balanced chunk size every shard has work when rows >= shards.
        #[test]
        fn shards_partition_the_chunks_and_balance(
            rows in 1u64..200_000, cs in 1u64..5000, n in 1u64..64,
        ) {
            let chunks = rows.div_ceil(cs);
            let mut owner = vec![0u32; chunks as usize];
            let mut counts = Vec::new();
            for k in 1..=n {
                let mine: Vec<u64> = shard_chunks(k, n, chunks).collect();
                prop_assert!(mine.windows(2).all(|w| w[0] < w[1]));
                for &c in &mine {
                    owner[c as usize] += 1;
                }
                counts.push(mine.len() as u64);
            }
            prop_assert!(owner.iter().all(|&o| o == 1));
            let (lo, hi) = (*counts.iter().min().unwrap(), *counts.iter().max().unwrap());
            prop_assert!(hi - lo <= 1, "chunk counts {lo}..{hi}");
            let r: Vec<u64> = (1..=n).map(|k| rows_of(k, n, cs, rows)).collect();
            let (lo, hi) = (*r.iter().min().unwrap(), *r.iter().max().unwrap());
            prop_assert!(hi - lo <= cs, "rows {lo}..{hi} with chunk size {cs}");
            prop_assert_eq!(r.iter().sum::<u64>(), rows);

            let b = balanced_chunk_size(rows, n, cs);
            prop_assert!((1..=cs).contains(&b));
            let r: Vec<u64> = (1..=n).map(|k| rows_of(k, n, b, rows)).collect();
            if rows >= n {
                prop_assert!(r.iter().all(|&x| x > 0), "idle shard: {r:?} (chunk size {b})");
            }
            let (lo, hi) = (*r.iter().min().unwrap(), *r.iter().max().unwrap());
            prop_assert!(hi - lo <= b);
        }
    }

    #[test]
    fn out_of_range_shards_have_no_chunks() {
        assert_eq!(shard_chunks(0, 3, 10).count(), 0);
        assert_eq!(shard_chunks(4, 3, 10).count(), 0);
        assert_eq!(shard_chunks(1, 0, 10).count(), 0);
        assert_eq!(shard_chunks(2, 3, 10).collect::<Vec<_>>(), [1, 4, 7]);
    }
}
