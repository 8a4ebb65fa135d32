//! Does the lattice orient the network? One generic three-cue layout, rotated in the field,
//! several seeds per orientation: the junction's offset from the exact Steiner point (in the
//! layout's own frame) and its angles, per orientation. Without a lattice bias the offset
//! is the same in the layout's frame at every orientation, up to the seeds' scatter.

use super::convergence::{check, env_list, run_in, worst_off_120};
use glam::{DMat3, DVec3};

/// The layout with spokes of `spokes` voxels from the Steiner point, 120 degrees apart (so
/// the point is the Fermat point of the three cues), rotated by `theta` degrees about z after
/// a tilt of `tilt` degrees about x, and the rotation; Steiner point at the centre of `dims`.
fn rotated(spokes: &[f64], theta: f64, tilt: f64, dims: [usize; 3]) -> (Vec<DVec3>, DMat3) {
    let rot =
        DMat3::from_rotation_z(theta.to_radians()) * DMat3::from_rotation_x(tilt.to_radians());
    let s = DVec3::new(dims[0] as f64, dims[1] as f64, dims[2] as f64) / 2.0;
    let cues = spokes
        .iter()
        .enumerate()
        .map(|(k, &l)| {
            let a = (90.0 + 120.0 * k as f64).to_radians();
            s + rot * DVec3::new(a.cos(), a.sin(), 0.0) * l
        })
        .collect();
    (cues, rot)
}

/// Mean and standard deviation.
fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (m, var.sqrt())
}

/// `LATTICE_THETAS` (degrees about z, default 0,15,30,45,60,75), `LATTICE_TILT` (degrees
/// about x, default 20: no two cues in one lattice plane), `LATTICE_SPOKES` (voxels, default
/// 18,24,30) and `LATTICE_SEEDS` (default 1,2,3) choose the runs; `STEINER_STUDY_MODEL` etc.
/// as in the convergence study. At the default cue stimulus (30), defaults otherwise: all 18
/// runs pass the strict check, the orientation means spread by 0.81 voxels against a seed
/// scatter of 0.48 for a mean of three seeds, every mean offset 0.4-1.1 voxels; 72 s.
#[test]
#[ignore = "orientation study, about a minute and a half on 2 cores"]
fn lattice_orientation_study() {
    let dims = [80, 80, 56];
    let list = |var: &str, default: &[f64]| env_list(var).unwrap_or_else(|| default.to_vec());
    let thetas = list("LATTICE_THETAS", &[0.0, 15.0, 30.0, 45.0, 60.0, 75.0]);
    let tilt = list("LATTICE_TILT", &[20.0])[0];
    let spokes = list("LATTICE_SPOKES", &[18.0, 24.0, 30.0]);
    let seeds: Vec<u64> = env_list("LATTICE_SEEDS").unwrap_or_else(|| vec![1, 2, 3]);
    let cases: Vec<(f64, u64)> = thetas
        .iter()
        .flat_map(|&t| seeds.iter().map(move |&s| (t, s)))
        .collect();
    let mut rows: Vec<(f64, u64, Option<DVec3>, f64, bool)> = Vec::new();
    for chunk in cases.chunks(3) {
        let handles: Vec<_> = chunk
            .iter()
            .map(|&(theta, seed)| {
                let spokes = spokes.clone();
                std::thread::spawn(move || {
                    let (cues, rot) = rotated(&spokes, theta, tilt, dims);
                    let r = run_in(&cues, seed, dims);
                    let centre = DVec3::new(dims[0] as f64, dims[1] as f64, dims[2] as f64) / 2.0;
                    let junction = r
                        .graph
                        .nodes
                        .iter()
                        .find(|n| n.degree >= 3 && n.cue.is_none())
                        .map(|n| rot.transpose() * (n.position / 0.05 - centre));
                    let worst = worst_off_120(r.junction_angles_deg.iter().flatten());
                    let v = check(&cues, &r);
                    eprintln!(
                        "theta {theta} seed {seed}: junction offset (layout frame, voxels) {junction:.2?}, angles {:.1?}, {v:?}",
                        r.junction_angles_deg
                    );
                    (theta, seed, junction, worst, v.is_ok())
                })
            })
            .collect();
        rows.extend(handles.into_iter().map(|h| h.join().unwrap()));
    }
    // Per orientation: mean offset (layout frame) and its scatter over the seeds.
    let mut means = Vec::new();
    let mut within = Vec::new();
    for &t in &thetas {
        let offs: Vec<DVec3> = rows
            .iter()
            .filter(|r| r.0 == t)
            .filter_map(|r| r.2)
            .collect();
        let worst: Vec<f64> = rows.iter().filter(|r| r.0 == t).map(|r| r.3).collect();
        let passes = rows.iter().filter(|r| r.0 == t && r.4).count();
        let comp = |a: usize| mean_sd(&offs.iter().map(|o| o[a]).collect::<Vec<_>>());
        let (x, y, z) = (comp(0), comp(1), comp(2));
        let m = DVec3::new(x.0, y.0, z.0);
        let (w, _) = mean_sd(&worst);
        eprintln!(
            "theta {t}: offset mean ({:.2}, {:.2}, {:.2}) sd ({:.2}, {:.2}, {:.2}) |mean| {:.2}; worst angle error mean {w:.1} deg; {passes} / {} pass",
            x.0,
            y.0,
            z.0,
            x.1,
            y.1,
            z.1,
            m.length(),
            worst.len()
        );
        means.push(m);
        within.extend(offs.iter().map(|o| *o - m));
    }
    // Between-orientation spread of the mean offsets against the seed scatter of one run's
    // offset (per component, pooled), divided by sqrt(seeds) for a mean.
    let grand = means.iter().sum::<DVec3>() / means.len() as f64;
    let between = (means
        .iter()
        .map(|m| (*m - grand).length_squared())
        .sum::<f64>()
        / (means.len() as f64 - 1.0).max(1.0))
    .sqrt();
    let pooled = (within.iter().map(|d| d.length_squared()).sum::<f64>()
        / (within.len() as f64 - means.len() as f64).max(1.0))
    .sqrt();
    let scatter = pooled / (seeds.len() as f64).sqrt();
    eprintln!(
        "grand mean offset {grand:.2?}; spread of the orientation means {between:.2} voxels; seed scatter of one run {pooled:.2} voxels, of a mean of {} seeds {scatter:.2}",
        seeds.len(),
    );
    // No orientation effect beyond the seeds: the orientation means spread by at most twice
    // the seed scatter of a mean (a two-sigma bound under the hypothesis that the lattice
    // does not orient the network), and each orientation's mean junction lies within 1.5
    // voxels of the Steiner point (the skeleton's quantisation and a half).
    assert!(
        between <= 2.0 * scatter,
        "orientation means spread {between:.2} voxels, seed scatter of a mean {scatter:.2}"
    );
    for (t, m) in thetas.iter().zip(&means) {
        assert!(m.length() <= 1.5, "theta {t}: mean junction offset {m:.2?}");
    }
}
