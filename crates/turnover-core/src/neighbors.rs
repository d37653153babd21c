//! Node-level Verlet lists built from a cell list (bins of side >= 2R + skin): O(N) per build,
//! rebuilt only when some node moved more than skin/2 or the node set changed. The per-node
//! displacement test runs only when the sum of the steps' largest displacements (an upper bound
//! that the integrator reports, `note_moved`) could exceed skin/2.
//!
//! Each node's neighbours are stored in ascending node index. Force sums therefore visit the
//! contacting pairs in an order that depends only on the current state, not on when the list
//! was built, which makes trajectories independent of the list's history (checkpoint/resume).

use rayon::prelude::*;

use crate::domain::{Domain, Vec2};

/// Nodes per parallel build task; fixed so that work splitting never depends on thread count.
const CHUNK: usize = 1024;

/// The displacement test is skipped while the proven drift is below this fraction of skin/2;
/// the margin covers round-off in the summed bounds and in the node positions.
const DRIFT_MARGIN: f64 = 0.99;

/// Square bins of side >= `cutoff` over the domain (periodic axes wrap, the disk's edge bins
/// take anything beyond them): the neighbourhood of a point is its bin and the adjacent ones.
#[derive(Clone, Debug)]
pub(crate) struct Grid {
    origin: Vec2,
    width: Vec2,
    counts: [usize; 2],
    periodic: [bool; 2],
}

impl Grid {
    pub(crate) fn new(domain: &Domain, cutoff: f64) -> Grid {
        let periodic_axis = |len: f64| {
            let n = ((len / cutoff).floor() as usize).max(1);
            (len / n as f64, n)
        };
        match *domain {
            Domain::Periodic1D { length } => {
                let (w, n) = periodic_axis(length);
                Grid { origin: [0.0, 0.0], width: [w, 1.0], counts: [n, 1], periodic: [true, false] }
            }
            Domain::Periodic2D { size } => {
                let (wx, nx) = periodic_axis(size[0]);
                let (wy, ny) = periodic_axis(size[1]);
                Grid { origin: [0.0, 0.0], width: [wx, wy], counts: [nx, ny], periodic: [true, true] }
            }
            Domain::Disk { radius } => {
                // nodes pressed past the wall stay within a node diameter of it; anything further
                // out is clamped into the edge bins, which keeps the search correct
                let half = radius + 1.0;
                let n = ((2.0 * half / cutoff).floor() as usize).max(1);
                let w = 2.0 * half / n as f64;
                Grid { origin: [-half, -half], width: [w, w], counts: [n, n], periodic: [false, false] }
            }
        }
    }

    /// Number of bins.
    pub(crate) fn len(&self) -> usize {
        self.counts[0] * self.counts[1]
    }

    fn axis_index(&self, x: f64, a: usize) -> usize {
        let k = ((x - self.origin[a]) / self.width[a]).floor();
        let n = self.counts[a] as i64;
        let k = if self.periodic[a] { (k as i64).rem_euclid(n) } else { (k as i64).clamp(0, n - 1) };
        k as usize
    }

    /// The bin of a wrapped position.
    pub(crate) fn cell_of(&self, x: Vec2) -> [usize; 2] {
        [self.axis_index(x[0], 0), if self.counts[1] > 1 { self.axis_index(x[1], 1) } else { 0 }]
    }

    pub(crate) fn flat(&self, c: [usize; 2]) -> usize {
        c[1] * self.counts[0] + c[0]
    }

    /// The (up to 9) bins adjacent to c, each once.
    pub(crate) fn adjacent(&self, c: [usize; 2], out: &mut Vec<usize>) {
        out.clear();
        let dy_range: &[i64] = if self.counts[1] > 1 { &[-1, 0, 1] } else { &[0] };
        for &dy in dy_range {
            for dx in [-1i64, 0, 1] {
                let mut k = [0usize; 2];
                let mut inside = true;
                for (a, d) in [(0, dx), (1, dy)] {
                    let n = self.counts[a] as i64;
                    let v = c[a] as i64 + d;
                    if self.periodic[a] {
                        k[a] = v.rem_euclid(n) as usize;
                    } else if (0..n).contains(&v) {
                        k[a] = v as usize;
                    } else {
                        inside = false;
                    }
                }
                let f = self.flat(k);
                if inside && !out.contains(&f) {
                    out.push(f);
                }
            }
        }
    }
}

/// Full (both-direction) Verlet list over nodes; nodes 2i and 2i+1 belong to cell i and are
/// never listed as each other's neighbours.
#[derive(Clone, Debug)]
pub struct NeighborList {
    cutoff: f64,
    half_skin: f64,
    start: Vec<usize>,
    list: Vec<u32>,
    reference: Vec<Vec2>,
    /// Upper bound of how far any node has moved from `reference`.
    drift: f64,
    valid: bool,
    builds: u64,
    carries: u64,
}

impl NeighborList {
    /// `contact` is the interaction range 2R.
    pub fn new(contact: f64, skin: f64) -> Self {
        NeighborList {
            cutoff: contact + skin,
            half_skin: 0.5 * skin,
            start: vec![0],
            list: Vec::new(),
            reference: Vec::new(),
            drift: 0.0,
            valid: false,
            builds: 0,
            carries: 0,
        }
    }

    pub fn invalidate(&mut self) {
        self.valid = false;
    }

    /// How many times the list was built.
    pub fn builds(&self) -> u64 {
        self.builds
    }

    /// Neighbours of node a, ascending.
    #[inline]
    pub fn of(&self, a: usize) -> &[u32] {
        &self.list[self.start[a]..self.start[a + 1]]
    }

    /// Nodes of the last build or carry-over; every listed index is below it.
    #[inline]
    pub fn node_count(&self) -> usize {
        self.start.len() - 1
    }

    /// Every node has moved by at most `bound` since the last call (an upper bound, e.g. the
    /// largest displacement of one Euler step); lets `ensure` skip its per-node test.
    pub fn note_moved(&mut self, bound: f64) {
        self.drift += bound;
    }

    /// Carry the list over to a new node set after divisions and removals, without a rebuild:
    /// new node n takes the place (position, reference position, neighbours) of old node
    /// `source[n]`; old nodes no new node comes from were removed. Node n then lists every new
    /// node, other than its cell's, that comes from a neighbour of `source[n]` or from either node
    /// of its cell, ascending. A daughter's nodes start where the mother's were, so the list is
    /// valid under the same skin test as if they had been the mother's all along.
    pub fn carry_over(&mut self, source: &[u32]) {
        if !self.valid {
            return;
        }
        let old_count = self.node_count();
        // children of each old node, in ascending new index
        let mut child_start = vec![0usize; old_count + 1];
        for &o in source {
            child_start[o as usize + 1] += 1;
        }
        for o in 0..old_count {
            child_start[o + 1] += child_start[o];
        }
        let mut fill = child_start.clone();
        let mut children = vec![0u32; source.len()];
        for (n, &o) in source.iter().enumerate() {
            children[fill[o as usize]] = n as u32;
            fill[o as usize] += 1;
        }
        let children_of = |o: usize| &children[child_start[o]..child_start[o + 1]];
        let mut start = Vec::with_capacity(source.len() + 1);
        let mut list = Vec::with_capacity(self.list.len() + 8 * (source.len().saturating_sub(old_count) + 1));
        start.push(0);
        for (n, &o) in source.iter().enumerate() {
            let o = o as usize;
            let first = list.len();
            let cell = n / 2;
            // the mother's other node is not in its list (same cell) but is a daughter's neighbour
            for &from in self.of(o).iter().chain(&[(o & !1) as u32, (o | 1) as u32]) {
                list.extend(children_of(from as usize).iter().filter(|&&m| m as usize / 2 != cell));
            }
            list[first..].sort_unstable();
            start.push(list.len());
        }
        self.reference = source.iter().map(|&o| self.reference[o as usize]).collect();
        self.start = start;
        self.list = list;
        self.carries += 1;
    }

    /// How many times the list was carried over a division or removal instead of rebuilt.
    pub fn carries(&self) -> u64 {
        self.carries
    }

    /// Rebuild if needed; returns whether it rebuilt. Whether and when the list is rebuilt never
    /// changes a force (see the module doc), only the cost.
    pub fn ensure(&mut self, nodes: &[Vec2], domain: &Domain) -> bool {
        if self.valid && nodes.len() == self.reference.len() {
            if self.drift <= DRIFT_MARGIN * self.half_skin {
                return false;
            }
            let largest = nodes
                .par_iter()
                .zip(self.reference.par_iter())
                .map(|(x, r)| {
                    let d = domain.min_image([x[0] - r[0], x[1] - r[1]]);
                    let d2 = d[0] * d[0] + d[1] * d[1];
                    if d2.is_nan() {
                        f64::INFINITY
                    } else {
                        d2
                    }
                })
                .reduce(|| 0.0, f64::max);
            if largest <= self.half_skin * self.half_skin {
                self.drift = largest.sqrt();
                return false;
            }
        }
        self.build(nodes, domain);
        true
    }

    fn build(&mut self, nodes: &[Vec2], domain: &Domain) {
        let grid = Grid::new(domain, self.cutoff);
        let n_bins = grid.len();
        // counting sort of nodes into bins; stable, so each bin lists nodes in ascending order
        let bin_of: Vec<usize> = nodes.par_iter().map(|&x| grid.flat(grid.cell_of(domain.wrap(x)))).collect();
        let mut bin_start = vec![0usize; n_bins + 1];
        for &b in &bin_of {
            bin_start[b + 1] += 1;
        }
        for b in 0..n_bins {
            bin_start[b + 1] += bin_start[b];
        }
        let mut fill = bin_start.clone();
        let mut bin_nodes = vec![0u32; nodes.len()];
        for (a, &b) in bin_of.iter().enumerate() {
            bin_nodes[fill[b]] = a as u32;
            fill[b] += 1;
        }
        let cut2 = self.cutoff * self.cutoff;
        let parts: Vec<(Vec<usize>, Vec<u32>)> = (0..nodes.len().div_ceil(CHUNK))
            .into_par_iter()
            .map(|chunk| {
                let lo = chunk * CHUNK;
                let hi = (lo + CHUNK).min(nodes.len());
                let mut counts = Vec::with_capacity(hi - lo);
                let mut list = Vec::new();
                let mut bins = Vec::with_capacity(9);
                for a in lo..hi {
                    let first = list.len();
                    grid.adjacent(grid.cell_of(domain.wrap(nodes[a])), &mut bins);
                    for &b in &bins {
                        for &j in &bin_nodes[bin_start[b]..bin_start[b + 1]] {
                            if j as usize / 2 == a / 2 {
                                continue;
                            }
                            let x = nodes[a];
                            let y = nodes[j as usize];
                            let d = domain.min_image([x[0] - y[0], x[1] - y[1]]);
                            if d[0] * d[0] + d[1] * d[1] < cut2 {
                                list.push(j);
                            }
                        }
                    }
                    list[first..].sort_unstable();
                    counts.push(list.len() - first);
                }
                (counts, list)
            })
            .collect();
        self.start.clear();
        self.start.push(0);
        self.list.clear();
        for (counts, list) in parts {
            for c in counts {
                let last = *self.start.last().unwrap();
                self.start.push(last + c);
            }
            self.list.extend_from_slice(&list);
        }
        self.reference.clear();
        self.reference.extend_from_slice(nodes);
        self.drift = 0.0;
        self.valid = true;
        self.builds += 1;
    }
}
