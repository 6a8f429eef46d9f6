//! Element colouring for the parallel, deterministic assembly of [`crate::Model`]: the elements
//! grouped so that no two elements of a colour share a node, so the tasks of one colour write
//! disjoint entries of the global vectors and matrices ([`SharedMut`]), and every entry receives
//! its contributions in colour order whatever the thread count.

use crate::mesh::Mesh;
use rayon::prelude::*;

/// Elements per colouring window of the matrix assembly: each element adds `(3 NF)^2` values
/// spread over its nodes' columns (73 kB for a brick), which the next elements sharing those
/// nodes should find in cache (with one colouring of the whole mesh, consecutive phases sweep
/// the whole matrix, and the scatter waited for memory half of its time). A constant, so the
/// phases, and the results, do not depend on the thread count.
pub(crate) const MATRIX_WINDOW: usize = 64;

/// The elements grouped by colour, no two elements of a colour sharing a node: the tasks of a
/// colour write disjoint entries of the global vectors and matrices.
#[derive(Debug)]
pub(crate) struct Colouring {
    /// The elements of colour c are `elements[offsets[c]..offsets[c + 1]]`, increasing.
    offsets: Vec<usize>,
    elements: Vec<usize>,
}

impl Colouring {
    /// Greedy colouring, window by window of `window` consecutive elements: each element takes
    /// the lowest colour that none of the elements of its window sharing one of its nodes has
    /// (on a box mesh, the parities of the cells). The phases are the colours of the first
    /// window, then those of the next one, and so on: a short window keeps the matrix columns
    /// that consecutive phases write in cache, a long one makes longer parallel phases.
    pub(crate) fn greedy(mesh: &Mesh, window: usize) -> Self {
        let (n_el, n_nodes) = (mesh.n_elements(), mesh.n_nodes());
        // the elements of every node (CSR)
        let mut ptr = vec![0usize; n_nodes + 1];
        for &n in mesh.connectivity() {
            ptr[n + 1] += 1;
        }
        for i in 0..n_nodes {
            ptr[i + 1] += ptr[i];
        }
        let mut fill = ptr.clone();
        let mut of_node = vec![0usize; ptr[n_nodes]];
        for el in 0..n_el {
            for &n in mesh.element_nodes(el) {
                of_node[fill[n]] = el;
                fill[n] += 1;
            }
        }
        let mut offsets = vec![0usize];
        let mut elements = Vec::with_capacity(n_el);
        let mut colour = vec![usize::MAX; n_el];
        let window = window.max(1);
        for w0 in (0..n_el).step_by(window) {
            let w1 = (w0 + window).min(n_el);
            // taken[c] == el: colour c is used by a neighbour of el in the window
            let mut taken: Vec<usize> = Vec::new();
            for el in w0..w1 {
                for &n in mesh.element_nodes(el) {
                    for &other in &of_node[ptr[n]..ptr[n + 1]] {
                        if (w0..el).contains(&other) {
                            taken[colour[other]] = el;
                        }
                    }
                }
                let c = (0..taken.len())
                    .find(|&c| taken[c] != el)
                    .unwrap_or(taken.len());
                if c == taken.len() {
                    taken.push(usize::MAX);
                }
                colour[el] = c;
            }
            for c in 0..taken.len() {
                elements.extend((w0..w1).filter(|&el| colour[el] == c));
                offsets.push(elements.len());
            }
        }
        Self { offsets, elements }
    }

    /// Run `f` on every element: colour after colour, the elements of a colour in parallel.
    /// One thread: in order on the calling thread (each entry still gets its elements' terms
    /// colour after colour, so the same bits); more: all the colours in one task of the pool,
    /// so that a caller outside the pool hands the work over once, not once per colour (each
    /// hand-over waits for a sleeping worker: milliseconds on a loaded machine).
    pub(crate) fn for_each(&self, f: impl Fn(usize) + Sync) {
        if rayon::current_num_threads() == 1 {
            self.elements.iter().for_each(|&el| f(el));
            return;
        }
        rayon::scope(|_| {
            for c in self.offsets.windows(2) {
                self.elements[c[0]..c[1]].par_iter().for_each(|&el| f(el));
            }
        });
    }
}

/// A global vector's values shared by the tasks of one colour, which write disjoint entries.
#[derive(Clone, Copy)]
pub(crate) struct SharedMut(pub(crate) *mut f64);

// SAFETY: a plain address; every dereference is an `unsafe` site that relies on the colouring
// (no two tasks of a colour touch the same entry).
unsafe impl Send for SharedMut {}
unsafe impl Sync for SharedMut {}

impl SharedMut {
    /// The address of entry `i` (dereferenced by the caller).
    #[inline(always)]
    pub(crate) fn at(self, i: usize) -> *mut f64 {
        self.0.wrapping_add(i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::element::ElementKind;

    /// Every element in exactly one colour, no two elements of a colour sharing a node, and the
    /// 8 cell parities on a box mesh (a greedy colouring cannot do with fewer: 8 cells share a
    /// node).
    #[test]
    fn colourings_are_conflict_free() {
        let mesh = Mesh::box_mesh([1.0; 3], [5, 4, 3], ElementKind::Brick3843, [0.0; 3]).unwrap();
        for window in [1, 7, 64, mesh.n_elements()] {
            let col = Colouring::greedy(&mesh, window);
            let mut seen = vec![0usize; mesh.n_elements()];
            for c in col.offsets.windows(2) {
                let mut used = vec![false; mesh.n_nodes()];
                for &el in &col.elements[c[0]..c[1]] {
                    seen[el] += 1;
                    for &n in mesh.element_nodes(el) {
                        assert!(!used[n], "node {n} twice in one colour (window {window})");
                        used[n] = true;
                    }
                }
            }
            assert!(seen.iter().all(|&k| k == 1), "window {window}");
        }
        let global = Colouring::greedy(&mesh, mesh.n_elements());
        assert_eq!(global.offsets.len() - 1, 8);
    }
}
