//! Deserialization helpers of scenario files; the generic fixed-length lists
//! live in [`crate::io::de`], shared with density files.

pub(crate) use crate::io::de::{exact, map_table, pairs, seq_items, to_pairs};
use serde::Deserializer;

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
