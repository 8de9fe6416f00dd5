//! Deserialization helpers shared by scenario files and density files:
//! fixed-length lists that refuse extra or missing values (serde's arrays
//! ignore the values past their length), and the two halves of a visitor for
//! values written either as a list or as a table.

use serde::de::{Error, MapAccess, SeqAccess};
use serde::{Deserialize, Deserializer};

/// Every element of the list a visitor was given, read as `T`.
pub(crate) fn seq_items<'de, T: Deserialize<'de>, A: SeqAccess<'de>>(
    mut seq: A,
) -> Result<Vec<T>, A::Error> {
    let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(4096));
    while let Some(x) = seq.next_element::<T>()? {
        out.push(x);
    }
    Ok(out)
}

/// The table a visitor was given, read as `T`.
pub(crate) fn map_table<'de, T: Deserialize<'de>, A: MapAccess<'de>>(
    map: A,
) -> Result<T, A::Error> {
    T::deserialize(serde::de::value::MapAccessDeserializer::new(map))
}

/// Exactly `N` values, or an error naming `what` and the count found.
pub(crate) fn exact<'de, D: Deserializer<'de>, T: Deserialize<'de>, const N: usize>(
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
pub(crate) fn pairs<'de, D: Deserializer<'de>>(
    d: D,
    what: &str,
) -> Result<Vec<[f64; 2]>, D::Error> {
    let v = Vec::<Vec<f64>>::deserialize(d)?;
    to_pairs(v, what).map_err(D::Error::custom)
}

/// Checks that every item has two values.
pub(crate) fn to_pairs(v: Vec<Vec<f64>>, what: &str) -> Result<Vec<[f64; 2]>, String> {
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

/// A 2 x 2 matrix `[[a, b], [c, d]]`: exactly two rows of exactly two values,
/// or an error naming `what`.
pub(crate) fn matrix2<'de, D: Deserializer<'de>>(
    d: D,
    what: &str,
) -> Result<[[f64; 2]; 2], D::Error> {
    let rows = Vec::<Vec<f64>>::deserialize(d)?;
    let shape = || {
        D::Error::custom(format!(
            "{what} must be a 2 x 2 matrix [[a, b], [c, d]], got {} row(s) of {:?} value(s)",
            rows.len(),
            rows.iter().map(Vec::len).collect::<Vec<_>>()
        ))
    };
    match rows.as_slice() {
        [r0, r1] => match (r0.as_slice(), r1.as_slice()) {
            ([a, b], [c, e]) => Ok([[*a, *b], [*c, *e]]),
            _ => Err(shape()),
        },
        _ => Err(shape()),
    }
}
