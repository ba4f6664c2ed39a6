//! Colouring of work chunks for race-free, order-fixed parallel accumulation.
//!
//! A chunk is a list of items (elements, bonds) and the entities (nodes, DEs) its items write
//! to. Chunks that write to no common entity may run at the same time; a greedy colouring in
//! chunk order gives each chunk the smallest colour not taken by an earlier chunk it shares an
//! entity with. Running colour after colour, every entity then receives its contributions in an
//! order fixed by the chunks alone, so the sums do not depend on how many threads run them.

/// Colour of each chunk, given the entities each chunk writes.
pub fn colour_chunks<I>(chunks: I) -> Vec<usize>
where
    I: IntoIterator<Item = Vec<u32>>,
{
    let chunks: Vec<Vec<u32>> = chunks.into_iter().collect();
    let n_entities = chunks.iter().flatten().map(|&e| e as usize + 1).max().unwrap_or(0);
    // chunks that wrote each entity so far
    let mut writers: Vec<Vec<u32>> = vec![vec![]; n_entities];
    let mut colour = vec![0usize; chunks.len()];
    let mut taken = vec![];
    for (k, entities) in chunks.iter().enumerate() {
        taken.clear();
        for &e in entities {
            for &other in &writers[e as usize] {
                taken.push(colour[other as usize]);
            }
        }
        taken.sort_unstable();
        taken.dedup();
        colour[k] = (0..).find(|c| taken.binary_search(c).is_err()).expect("a free colour");
        for &e in entities {
            let w = &mut writers[e as usize];
            if w.last() != Some(&(k as u32)) {
                w.push(k as u32);
            }
        }
    }
    colour
}
