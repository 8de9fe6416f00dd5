//! A uniform bucket grid over the sites, for nearest-first candidate search.

use super::Vec2;

/// Sites bucketed on a uniform grid.
#[derive(Clone, Debug)]
pub struct SiteGrid {
    _private: (),
}

impl SiteGrid {
    /// Buckets the given positions.
    pub fn new(positions: &[Vec2]) -> Self {
        let _ = positions;
        todo!()
    }
}
