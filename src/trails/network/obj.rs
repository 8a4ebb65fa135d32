//! The network graph as Wavefront OBJ polylines (`v` vertices, one `l` element per branch),
//! for Rhino, Blender and ParaView.

use std::path::Path;

use crate::io::{WriteError, write_atomic_with};

use super::NetworkGraph;

/// Write `graph`'s branch polylines to `path` (world coordinates, metres) atomically.
pub fn write_obj(path: &Path, graph: &NetworkGraph) -> Result<(), WriteError> {
    write_atomic_with(path, |w| {
        writeln!(w, "# deep-trails network: {} branches", graph.branches.len())?;
        writeln!(w, "o network")?;
        let mut next = 1usize;
        for b in &graph.branches {
            for p in &b.polyline {
                writeln!(w, "v {} {} {}", p.x, p.y, p.z)?;
            }
            let ids: Vec<String> = (next..next + b.polyline.len()).map(|i| i.to_string()).collect();
            writeln!(w, "l {}", ids.join(" "))?;
            next += b.polyline.len();
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::super::NetworkBranch;
    use super::*;
    use glam::DVec3;

    #[test]
    fn writes_one_line_element_per_branch() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("net.obj");
        let graph = NetworkGraph {
            nodes: Vec::new(),
            branches: vec![
                NetworkBranch {
                    from: 0,
                    to: 1,
                    length: 1.0,
                    polyline: vec![DVec3::ZERO, DVec3::X],
                },
                NetworkBranch {
                    from: 1,
                    to: 2,
                    length: 2.0,
                    polyline: vec![DVec3::X, DVec3::new(1.0, 1.0, 0.0), DVec3::new(1.0, 2.0, 0.5)],
                },
            ],
        };
        write_obj(&path, &graph).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text.lines().filter(|l| l.starts_with("v ")).count(), 5);
        let lines: Vec<&str> = text.lines().filter(|l| l.starts_with("l ")).collect();
        assert_eq!(lines, vec!["l 1 2", "l 3 4 5"]);
        assert!(text.contains("v 1 2 0.5"));
    }
}
