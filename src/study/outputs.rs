//! The study's own files, built from the plan and every variant's `result.json`:
//! - `study.csv` ([`super::table`]);
//! - `contact_sheet.png`: every analysed mesh, coloured by its final displacement magnitude on
//!   one viridis scale for all, labelled with its rank, best first;
//! - `plots/<a>_vs_<b>.png`: scatter plots of each pair of the four ranked criteria, the Pareto
//!   front marked;
//! - `best.ron`: the scene of the best variant standing on its best orientation, which reruns
//!   it (`deep-trails run best.ron`);
//! - `summary.json`: provenance, the files, the `study` section {`variants`, `valid`,
//!   `rejected`, `orientations`, `pareto`, `best`} and, apart, `timing` (per-variant seconds).

use super::StudyError;
use super::criteria::Criteria;
use super::runner::{Plan, variant_dir};
use super::table::{Row, csv, rows};
use super::variant::{Shape, VariantResult};
use crate::render::{Camera, Canvas, Colormap, LinePlot, Marker, Shading, View};
use crate::sim::outputs::Files;
use glam::Vec3;
use serde_json::json;
use std::path::Path;
use std::time::Instant;

/// One criterion of the study read from a row.
type Value = fn(&Criteria) -> f64;

/// The four ranked criteria: file-name key, axis label, value.
const AXES: [(&str, &str, Value); 4] = [
    ("area", "area [m^2]", |c| c.area),
    ("max_von_mises", "max von Mises [MPa]", |c| {
        c.max_von_mises / 1e6
    }),
    ("max_displacement", "max displacement [mm]", |c| {
        c.max_displacement * 1e3
    }),
    ("horizontality", "horizontality [% of faces]", |c| {
        c.horizontality
    }),
];

/// Every study file, `summary.json` last.
pub fn study_files(
    out: &Path,
    plan: &Plan,
    results: &[VariantResult],
    threads: usize,
    t0: Instant,
) -> Result<Files, StudyError> {
    let rows = rows(results, &plan.spec.weights);
    let mut files: Files = vec![("study.csv".into(), csv(&rows).into_bytes())];
    let analysed: Vec<&Row> = {
        let mut v: Vec<&Row> = rows.iter().filter(|r| r.ranked.is_some()).collect();
        v.sort_by_key(|r| r.ranked.map_or(usize::MAX, |k| k.rank));
        v
    };
    let mut shapes = Vec::new();
    for r in &analysed {
        let p = variant_dir(out, &r.variant)
            .join(format!("o{}", r.orientation.unwrap_or(0)))
            .join("shape.json");
        let text = std::fs::read_to_string(&p)
            .map_err(|e| StudyError::Io(format!("{}: {e}", p.display())))?;
        let shape: Shape = serde_json::from_str(&text)
            .map_err(|e| StudyError::Io(format!("{}: {e}", p.display())))?;
        shapes.push(shape);
    }
    files.push((
        "contact_sheet.png".into(),
        contact_sheet(&analysed, &shapes),
    ));
    for (i, a) in AXES.iter().enumerate() {
        for (j, b) in AXES.iter().enumerate().skip(i + 1) {
            let name = format!("plots/{}_vs_{}.png", a.0, b.0);
            files.push((name, scatter(&rows, i, j)));
        }
    }
    let best = analysed.first();
    if let Some(b) = best {
        let p = variant_dir(out, &b.variant)
            .join(format!("o{}", b.orientation.unwrap_or(0)))
            .join("scene.ron");
        let scene =
            std::fs::read(&p).map_err(|e| StudyError::Io(format!("{}: {e}", p.display())))?;
        files.push(("best.ron".into(), scene));
    }
    let valid = results.iter().filter(|r| r.reason.is_none()).count();
    let pareto: Vec<String> = rows
        .iter()
        .filter(|r| r.ranked.is_some_and(|k| k.pareto))
        .map(Row::label)
        .collect();
    let mut names: Vec<String> = files.iter().map(|(n, _)| n.clone()).collect();
    names.push("summary.json".into());
    let mut seconds = serde_json::Map::new();
    for r in results {
        let p = variant_dir(out, &r.id).join("timing.json");
        let s = std::fs::read_to_string(&p)
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|v| v.get("seconds").cloned())
            .unwrap_or(serde_json::Value::Null);
        seconds.insert(r.id.clone(), s);
    }
    let summary = json!({
        "schema_version": crate::sim::outputs::SCHEMA_VERSION,
        "version": crate::sim::outputs::version(),
        "scene": {
            "name": plan.name,
            "path": plan.study_path,
            "fnv1a64": plan.study_fnv1a64,
            "base_fnv1a64": plan.base_fnv1a64,
        },
        "files": names,
        "study": {
            "variants": results.len(),
            "valid": valid,
            "rejected": results.len() - valid,
            "orientations": analysed.len(),
            "pareto": pareto,
            "best": best.map(|b| json!({
                "variant": b.variant,
                "orientation": b.orientation,
                "score": b.ranked.map(|k| k.score),
                "scene": "best.ron",
            })),
        },
        "timing": {
            "variant_seconds": seconds,
            "collect_seconds": t0.elapsed().as_secs_f64(),
            "threads": threads,
        },
    });
    let text = serde_json::to_string_pretty(&summary).map_err(|e| StudyError::Io(e.to_string()))?;
    files.push(("summary.json".into(), text.into_bytes()));
    Ok(files)
}

/// Scatter plot of criteria `i` against `j` over the valid rows, the Pareto front in red.
fn scatter(rows: &[Row], i: usize, j: usize) -> Vec<u8> {
    let point = |r: &Row| r.criteria.map(|c| (AXES[i].2(&c), AXES[j].2(&c)));
    let others: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.ranked.is_some_and(|k| !k.pareto))
        .filter_map(point)
        .collect();
    let front: Vec<(f64, f64)> = rows
        .iter()
        .filter(|r| r.ranked.is_some_and(|k| k.pareto))
        .filter_map(point)
        .collect();
    LinePlot::new(&format!("{} vs {}", AXES[j].0, AXES[i].0))
        .x_label(AXES[i].1)
        .y_label(AXES[j].1)
        .size(640, 480)
        .markers("dominated", others, Marker::Dot)
        .markers("Pareto front", front, Marker::Circle)
        .render()
        .to_png_bytes()
}

const TILE: (u32, u32) = (260, 220);
const LABEL_BAND: u32 = 30;

/// Every analysed mesh in rank order, coloured by displacement magnitude on one scale.
fn contact_sheet(rows: &[&Row], shapes: &[Shape]) -> Vec<u8> {
    let n = rows.len().max(1);
    let cols = (n as f64).sqrt().ceil() as u32;
    let lines = (n as u32).div_ceil(cols);
    let top = LABEL_BAND + 44;
    let (w, h) = (cols * TILE.0, lines * TILE.1 + top);
    let mut sheet = Canvas::new(w, h, [255, 255, 255]);
    let umax = shapes
        .iter()
        .map(Shape::max_displacement)
        .fold(0.0, f32::max);
    sheet.text(
        8,
        4,
        "final displacement magnitude [mm], one scale for all; #rank, P: Pareto front",
        [0, 0, 0],
        1,
    );
    sheet.colorbar(
        8,
        30,
        w.saturating_sub(16).min(400),
        10,
        Colormap::Viridis,
        0.0,
        umax * 1e3,
        "mm",
    );
    for (k, (row, shape)) in rows.iter().zip(shapes).enumerate() {
        let tile = tile_canvas(shape, umax);
        let (ox, oy) = ((k as u32 % cols) * TILE.0, top + (k as u32 / cols) * TILE.1);
        for y in 0..tile.height() {
            for x in 0..tile.width() {
                sheet.put_pixel((ox + x) as i64, (oy + y) as i64, tile.pixel(x, y));
            }
        }
        let rank = row.ranked.map_or(0, |r| r.rank);
        let pareto = if row.ranked.is_some_and(|r| r.pareto) {
            " P"
        } else {
            ""
        };
        let label = format!(
            "#{rank} {}{pareto}  {:.2} mm",
            row.label(),
            shape.max_displacement() * 1e3
        );
        sheet.text(ox as i64 + 6, oy as i64 + 4, &label, [0, 0, 0], 1);
        sheet.rect_2d(
            ox as i64,
            oy as i64,
            TILE.0 as i64,
            TILE.1 as i64,
            [200, 200, 200],
        );
    }
    sheet.to_png_bytes()
}

/// One mesh drawn in an isometric view, faces coloured by the mean displacement of their nodes.
fn tile_canvas(s: &Shape, umax: f32) -> Canvas {
    let mut c = Canvas::new(TILE.0, TILE.1 - 16, [255, 255, 255]).with_shading(Shading::LAMBERT);
    let pts: Vec<Vec3> = s.positions.iter().map(|p| Vec3::from_array(*p)).collect();
    if pts.is_empty() {
        return c;
    }
    let (lo, hi) = pts.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(a, b), p| (a.min(*p), b.max(*p)),
    );
    let cam = Camera::fit(lo, hi, View::Iso, c.width(), c.height());
    let mag: Vec<f32> = s
        .displacement
        .iter()
        .map(|d| Vec3::from_array(*d).length())
        .collect();
    for f in &s.faces {
        let tri = f[2] == f[3];
        let k = if tri { 3 } else { 4 };
        let u = f[..k]
            .iter()
            .map(|&v| mag.get(v as usize).copied().unwrap_or(0.0))
            .sum::<f32>()
            / k as f32;
        let colour = Colormap::Viridis.rgb(if umax > 0.0 { u / umax } else { 0.0 });
        let v = f.map(|i| pts.get(i as usize).copied().unwrap_or(Vec3::ZERO));
        if tri {
            c.triangle(&cam, [v[0], v[1], v[2]], colour);
        } else {
            c.quad(&cam, v, colour);
        }
    }
    c
}
