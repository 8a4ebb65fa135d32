//! Cue layouts from their sources: listed, seeded random in a box, or a grid; one variant each.

use super::spec::LayoutSource;
use crate::sim::StreamRng;
use serde::{Deserialize, Serialize};

/// One variant of the study: its index, its id (the folder name under `variants/`) and its cue
/// positions in world metres.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Variant {
    /// 0-based position in the study (sharding and row order use it).
    pub index: usize,
    /// `v000`, `v001`, ...
    pub id: String,
    /// Cue positions, m.
    pub cues: Vec<[f64; 3]>,
}

/// Id of the variant at `index`: `v` and the index with at least three digits.
pub fn variant_id(index: usize) -> String {
    format!("v{index:03}")
}

/// Every variant of the sources, in order.
pub fn variants(sources: &[LayoutSource]) -> Vec<Variant> {
    let layouts: Vec<Vec<[f64; 3]>> = sources.iter().flat_map(layouts_of).collect();
    layouts
        .into_iter()
        .enumerate()
        .map(|(index, cues)| Variant {
            index,
            id: variant_id(index),
            cues,
        })
        .collect()
}

/// Round to the millimetre (layouts print and rerun exactly).
fn mm(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// The layouts one source gives.
pub fn layouts_of(source: &LayoutSource) -> Vec<Vec<[f64; 3]>> {
    match source {
        LayoutSource::Listed(ls) => ls.clone(),
        LayoutSource::Random {
            count,
            cues,
            min,
            max,
            seed,
        } => (0..*count)
            .map(|l| {
                let mut rng = StreamRng::new(*seed, l as u64, 0);
                (0..*cues)
                    .map(|_| std::array::from_fn(|k| mm(min[k] + (max[k] - min[k]) * rng.f64())))
                    .collect()
            })
            .collect(),
        LayoutSource::Grid {
            fixed,
            min,
            max,
            counts,
        } => {
            let at = |k: usize, i: usize| {
                if counts[k] == 1 {
                    mm(0.5 * (min[k] + max[k]))
                } else {
                    mm(min[k] + (max[k] - min[k]) * i as f64 / (counts[k] - 1) as f64)
                }
            };
            let mut out = Vec::new();
            for iz in 0..counts[2] {
                for iy in 0..counts[1] {
                    for ix in 0..counts[0] {
                        let mut l = fixed.clone();
                        l.push([at(0, ix), at(1, iy), at(2, iz)]);
                        out.push(l);
                    }
                }
            }
            out
        }
    }
}
