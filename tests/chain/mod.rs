//! The chain from cues to an analysed shell: sheet remeshing of constructed clouds against their
//! analytic surfaces, and trails -> planes -> quad shell -> structure at test size on the
//! flagship's cue layout and on seeded other layouts.

mod fold;
mod layouts;
mod sheet;

use deep_trails::mesh::MeshReport;

/// Smallest share of elements within every default quality threshold an FE-ready shell has [%].
pub const MIN_PASSING_PCT: f64 = 95.0;

/// Assert the shell is FE-ready: one component, no non-manifold edge or vertex, all quads, at
/// least [`MIN_PASSING_PCT`] of the elements within every default quality threshold, none
/// inverted.
pub fn assert_fe_ready(r: &MeshReport, what: &str) {
    let q = &r.quality;
    assert_eq!(r.components, 1, "{what}: components {r:#?}");
    assert_eq!(r.nonmanifold_edges, 0, "{what}: non-manifold edges");
    assert_eq!(r.nonmanifold_vertices, 0, "{what}: non-manifold vertices");
    assert!(
        r.quads > 0 && r.triangles == 0,
        "{what}: all quads ({} triangles)",
        r.triangles
    );
    assert!(
        q.passing_pct >= MIN_PASSING_PCT,
        "{what}: {:.1} % within the thresholds, {MIN_PASSING_PCT} % needed: {q:#?}",
        q.passing_pct
    );
    assert_eq!(q.inverted, 0, "{what}: inverted elements");
}
