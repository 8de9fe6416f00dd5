//! Deserialization helpers: fixed-length lists that refuse extra or missing
//! values (serde's arrays ignore the values past their length).

use serde::de::Error;
use serde::{Deserialize, Deserializer};

/// Exactly `N` values, or an error naming `what` and the count found.
pub fn exact<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(
    d: D,
    what: &str,
) -> Result<[T; N], D::Error> {
    let v = Vec::<T>::deserialize(d)?;
    let len = v.len();
    v.try_into()
        .map_err(|_| D::Error::custom(format!("{what} must have exactly {N} values, got {len}")))
}

/// A list of `[x, y]` pairs; a pair with another count is an error naming
/// `what` and the pair's index (from 0).
pub fn pairs<'de, D: Deserializer<'de>>(d: D, what: &str) -> Result<Vec<[f64; 2]>, D::Error> {
    let v = Vec::<Vec<f64>>::deserialize(d)?;
    to_pairs(v, what).map_err(D::Error::custom)
}

/// Checks that every item has two values.
pub fn to_pairs(v: Vec<Vec<f64>>, what: &str) -> Result<Vec<[f64; 2]>, String> {
    v.into_iter()
        .enumerate()
        .map(|(k, p)| match p.as_slice() {
            [x, y] => Ok([*x, *y]),
            _ => Err(format!(
                "{what}: item {k} has {} values; each must be [x, y]",
                p.len()
            )),
        })
        .collect()
}

/// `box = [x0, y0, x1, y1]`, exactly four numbers.
pub fn box4<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[f64; 4]>, D::Error> {
    exact::<D, f64, 4>(d, "`environment.box` = [x0, y0, x1, y1]").map(Some)
}

/// `polygon = [[x, y], ...]`, each vertex exactly two numbers.
pub fn polygon<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<[f64; 2]>>, D::Error> {
    pairs(d, "`environment.polygon`").map(Some)
}

/// `[low, high]`, exactly two numbers.
pub fn range2<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    exact::<D, f64, 2>(d, "`uniform` = [low, high]")
}
