//! The best few candidate moves of a neighbourhood scan.

/// The `k` smallest values offered, with their items, smallest first
/// (earlier offers win ties).
#[derive(Debug, Clone)]
pub struct TopK<T> {
    k: usize,
    items: Vec<(f64, T)>,
}

impl<T: Copy> TopK<T> {
    /// Keeps at most `k` items.
    pub fn new(k: usize) -> TopK<T> {
        TopK {
            k,
            items: Vec::with_capacity(k + 1),
        }
    }

    /// Forgets every item.
    pub fn clear(&mut self) {
        self.items.clear();
    }

    /// Offers an item.
    #[inline]
    pub fn push(&mut self, value: f64, item: T) {
        if self.k == 0 || (self.items.len() == self.k && value >= self.items[self.k - 1].0) {
            return;
        }
        let at = self.items.partition_point(|(v, _)| *v <= value);
        self.items.insert(at, (value, item));
        self.items.truncate(self.k);
    }

    /// The items kept, smallest first.
    pub fn items(&self) -> &[(f64, T)] {
        &self.items
    }
}
