//! The advancing front of ball pivoting: closed loops of directed edges with join and glue
//! (Bernardini et al. 1999, sec. 4.2 and 4.4).
//!
//! Every front edge `i -> j` belongs to exactly one mesh triangle `(i, j, o)` (counter-clockwise)
//! and stores the centre of the ball that created it. Edges are linked `prev`/`next` into closed
//! loops. An edge is *active* (still to be pivoted) or *boundary* (pivoting failed; it may be
//! re-activated by a larger radius). Invariant: the front edges are exactly the mesh edges with
//! one triangle, so an undirected edge with two triangles never appears in the front.

use glam::DVec3;

/// Index of an edge slot.
pub type EdgeId = u32;

/// No edge (end of a per-vertex list).
const NONE: EdgeId = EdgeId::MAX;

/// State of a front edge slot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EdgeStatus {
    /// On the front, to be pivoted.
    Active,
    /// On the front, pivoting failed for the current radius.
    Boundary,
    /// Slot free (edge glued away or never used).
    Free,
}

/// One directed front edge.
#[derive(Debug, Clone, Copy)]
pub struct FrontEdge {
    /// Start vertex.
    pub a: u32,
    /// End vertex.
    pub b: u32,
    /// Third vertex of the triangle (a, b, opp).
    pub opp: u32,
    /// Centre of the ball resting on that triangle.
    pub centre: DVec3,
    /// Previous edge of the loop (ends at `a`).
    pub prev: EdgeId,
    /// Next edge of the loop (starts at `b`).
    pub next: EdgeId,
    /// Next front edge that also starts at `a` (the per-vertex list behind [`Front::find`]).
    next_from: EdgeId,
    /// Status.
    pub status: EdgeStatus,
}

impl FrontEdge {
    /// A new active edge `a -> b` of triangle (a, b, opp) with ball `centre`, not yet linked.
    fn active(a: u32, b: u32, opp: u32, centre: DVec3) -> Self {
        Self {
            a,
            b,
            opp,
            centre,
            prev: 0,
            next: 0,
            next_from: NONE,
            status: EdgeStatus::Active,
        }
    }
}

/// The front: edge slots, the front edges leaving each vertex (a list through the slots: a vertex
/// starts about one front edge, so a lookup walks one or two slots and no hash map is needed),
/// per-vertex front-edge counts and the stack of active edges (last in, first pivoted).
#[derive(Debug, Default)]
pub struct Front {
    edges: Vec<FrontEdge>,
    free: Vec<EdgeId>,
    /// First front edge starting at each vertex (`NONE` if none).
    first_from: Vec<EdgeId>,
    /// Batch number in which each slot was last taken by [`Front::pop_active_batch`].
    taken: Vec<u32>,
    /// Batch number in which each slot was last passed over as a neighbour of a taken edge.
    passed: Vec<u32>,
    /// Reused list of the slots passed over by the current batch.
    passed_over: Vec<EdgeId>,
    batches: u32,
    /// Number of front edges incident to each vertex.
    pub count: Vec<u32>,
    active: Vec<EdgeId>,
}

impl Front {
    /// An empty front over `n` vertices.
    pub fn new(n: usize) -> Self {
        Self {
            count: vec![0; n],
            first_from: vec![NONE; n],
            ..Self::default()
        }
    }

    /// The edge in slot `e`.
    pub fn get(&self, e: EdgeId) -> &FrontEdge {
        &self.edges[e as usize]
    }

    /// The front edge `a -> b`, if any.
    pub fn find(&self, a: u32, b: u32) -> Option<EdgeId> {
        let mut e = self.first_from[a as usize];
        while e != NONE {
            let edge = &self.edges[e as usize];
            if edge.b == b {
                return Some(e);
            }
            e = edge.next_from;
        }
        None
    }

    /// True if vertex `v` touches the front.
    pub fn on_front(&self, v: u32) -> bool {
        self.count[v as usize] > 0
    }

    /// Next active edge to pivot.
    pub fn pop_active(&mut self) -> Option<EdgeId> {
        while let Some(e) = self.active.pop() {
            if self.edges[e as usize].status == EdgeStatus::Active {
                return Some(e);
            }
        }
        None
    }

    /// Up to `n` active edges with snapshots, in pop order, into `out` (cleared first).
    /// Each slot appears at most once, and no two taken edges are neighbours on the front.
    ///
    /// A join of edge `i -> j` can only glue away its loop neighbours (the new edge `i -> k`
    /// meets a front edge `k -> i` only if that is the edge before `i -> j`, and `k -> j` meets
    /// `j -> k` only if that is the edge after it), so a batch of neighbours would pivot edges
    /// that an earlier commit of the same batch removes. The active stack holds the newest
    /// edges on top, mostly consecutive along the front: taking them all wasted about 30 % of
    /// the pivots on an evenly sampled torus. An edge next to a taken one is passed over and
    /// put back on the stack (in its order) for a later batch.
    pub fn pop_active_batch(&mut self, n: usize, out: &mut Vec<(EdgeId, FrontEdge)>) {
        out.clear();
        self.batches += 1;
        self.taken.resize(self.edges.len(), 0);
        self.passed.resize(self.edges.len(), 0);
        let mut passed_over = std::mem::take(&mut self.passed_over);
        passed_over.clear();
        while out.len() < n {
            let Some(e) = self.pop_active() else { break };
            let edge = self.edges[e as usize];
            let now = self.batches;
            if self.taken[e as usize] == now || self.passed[e as usize] == now {
                continue;
            }
            if self.taken[edge.prev as usize] == now || self.taken[edge.next as usize] == now {
                self.passed[e as usize] = now;
                passed_over.push(e);
                continue;
            }
            self.taken[e as usize] = now;
            out.push((e, edge));
        }
        self.active.extend(passed_over.iter().rev());
        self.passed_over = passed_over;
    }

    fn alloc(&mut self, mut edge: FrontEdge) -> EdgeId {
        self.count[edge.a as usize] += 1;
        self.count[edge.b as usize] += 1;
        edge.next_from = self.first_from[edge.a as usize];
        let id = if let Some(id) = self.free.pop() {
            self.edges[id as usize] = edge;
            id
        } else {
            self.edges.push(edge);
            (self.edges.len() - 1) as EdgeId
        };
        self.first_from[edge.a as usize] = id;
        self.active.push(id);
        id
    }

    fn release(&mut self, e: EdgeId) {
        let edge = self.edges[e as usize];
        debug_assert_ne!(edge.status, EdgeStatus::Free);
        self.count[edge.a as usize] -= 1;
        self.count[edge.b as usize] -= 1;
        // unlink from the list of edges starting at `a`
        let head = &mut self.first_from[edge.a as usize];
        if *head == e {
            *head = edge.next_from;
        } else {
            let mut at = *head;
            while self.edges[at as usize].next_from != e {
                at = self.edges[at as usize].next_from;
            }
            self.edges[at as usize].next_from = edge.next_from;
        }
        self.edges[e as usize].status = EdgeStatus::Free;
        self.free.push(e);
    }

    fn link(&mut self, from: EdgeId, to: EdgeId) {
        self.edges[from as usize].next = to;
        self.edges[to as usize].prev = from;
    }

    /// Start a new loop from a seed triangle (a, b, c), counter-clockwise, with ball `centre`.
    pub fn seed(&mut self, [a, b, c]: [u32; 3], centre: DVec3) {
        let mk = |a, b, opp| FrontEdge::active(a, b, opp, centre);
        let e0 = self.alloc(mk(a, b, c));
        let e1 = self.alloc(mk(b, c, a));
        let e2 = self.alloc(mk(c, a, b));
        self.link(e0, e1);
        self.link(e1, e2);
        self.link(e2, e0);
    }

    /// Mark edge `e` as boundary for the current radius.
    pub fn set_boundary(&mut self, e: EdgeId) {
        self.edges[e as usize].status = EdgeStatus::Boundary;
    }

    /// Re-activate boundary edge `e` with the ball `centre` of a new radius.
    pub fn reactivate(&mut self, e: EdgeId, centre: DVec3) {
        let edge = &mut self.edges[e as usize];
        edge.status = EdgeStatus::Active;
        edge.centre = centre;
        self.active.push(e);
    }

    /// Boundary edges in slot order.
    pub fn boundary_edges(&self) -> Vec<EdgeId> {
        (0..self.edges.len() as EdgeId)
            .filter(|&e| self.edges[e as usize].status == EdgeStatus::Boundary)
            .collect()
    }

    /// Join: the ball pivoting on `e = i -> j` hit vertex `k`, making triangle (i, k, j) with
    /// ball `centre`. `e` leaves the front, `i -> k` and `k -> j` take its place in the loop, and
    /// each new edge whose opposite twin is on the front is glued away with it.
    pub fn join(&mut self, e: EdgeId, k: u32, centre: DVec3) {
        let old = self.edges[e as usize];
        let (i, j) = (old.a, old.b);
        let (prev, next) = (old.prev, old.next);
        self.release(e);
        let mk = |a, b, opp| FrontEdge::active(a, b, opp, centre);
        let e1 = self.alloc(mk(i, k, j));
        let e2 = self.alloc(mk(k, j, i));
        // A 1-edge loop cannot exist, so prev/next of `e` are other edges unless the loop was
        // a triangle (prev = next is fine).
        self.link(prev, e1);
        self.link(e1, e2);
        self.link(e2, next);
        if let Some(t) = self.find(k, i) {
            self.glue(e1, t);
        }
        if let Some(t) = self.find(j, k) {
            self.glue(e2, t);
        }
    }

    /// Glue: remove the opposite pair `x = a -> b`, `y = b -> a` and reconnect the loops
    /// (merges two loops, splits one, deletes a 2-edge loop, or shrinks a loop).
    fn glue(&mut self, x: EdgeId, y: EdgeId) {
        let ex = self.edges[x as usize];
        let ey = self.edges[y as usize];
        if ex.next == y && ex.prev == y {
            // a 2-edge loop vanishes
        } else if ex.next == y {
            self.link(ex.prev, ey.next);
        } else if ex.prev == y {
            self.link(ey.prev, ex.next);
        } else {
            self.link(ex.prev, ey.next);
            self.link(ey.prev, ex.next);
        }
        self.release(x);
        self.release(y);
    }

    /// Check the loop invariants (tests): links are mutual and consistent with vertices.
    pub fn check(&self) -> Result<(), String> {
        for (id, e) in self.edges.iter().enumerate() {
            if e.status == EdgeStatus::Free {
                continue;
            }
            let n = &self.edges[e.next as usize];
            if n.status == EdgeStatus::Free || n.prev as usize != id || n.a != e.b {
                return Err(format!("edge {id} ({} -> {}) badly linked", e.a, e.b));
            }
        }
        Ok(())
    }
}
