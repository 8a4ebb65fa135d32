//! Results of a run and their files: `nodout.csv`, `glstat.csv`, a `.vtu` + `.pvd` time series
//! (VTK XML, ASCII) and the `fe` section of `summary.json`.

use crate::io::{WriteError, write_atomic, write_atomic_with};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;

/// One output sample of the whole model.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Time in s.
    pub time: f64,
    /// Nodal displacement in m.
    pub displacement: Vec<[f64; 3]>,
    /// Von Mises stress at the bottom integration point per element, Pa.
    pub vm_bottom: Vec<f64>,
    /// Von Mises stress at the top integration point per element, Pa.
    pub vm_top: Vec<f64>,
    /// Largest effective plastic strain per element.
    pub plastic_strain: Vec<f64>,
    /// Eroded flag per element.
    pub eroded: Vec<bool>,
}

/// One row of `glstat.csv` (energies in J).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlstatRow {
    /// Time in s.
    pub time: f64,
    /// Kinetic energy.
    pub kinetic: f64,
    /// Internal energy.
    pub internal: f64,
    /// Hourglass energy.
    pub hourglass: f64,
    /// External work.
    pub external_work: f64,
    /// Time step in s.
    pub dt: f64,
    /// Energy removed by damping.
    pub damping: f64,
}

/// The `fe` object of `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FeSummary {
    /// Node count.
    pub nodes: usize,
    /// Element count.
    pub elements: usize,
    /// Cycles run (dynamic relaxation included).
    pub time_steps: u64,
    /// Of which dynamic-relaxation cycles.
    pub relaxation_cycles: u64,
    /// Last time step in s.
    pub dt: f64,
    /// Simulated end time in s.
    pub end_time: f64,
    /// Largest nodal displacement magnitude over all samples in m.
    pub max_displacement: f64,
    /// Largest von Mises stress (top or bottom) over all samples in Pa.
    pub max_von_mises: f64,
    /// Element cycles per wall-clock second (machine dependent).
    pub element_cycles_per_second: f64,
    /// Added mass from DT2MS over the physical mass.
    pub added_mass_fraction: f64,
    /// Eroded elements at the end.
    pub eroded: usize,
    /// |KE + IE + HG + damping - external work| / external work over the transient.
    pub energy_balance_error: f64,
    /// Final displacement of each history node (id -> [ux, uy, uz]) in m.
    pub final_displacement: BTreeMap<String, [f64; 3]>,
}

/// Everything a run produces.
#[derive(Debug, Clone, PartialEq)]
pub struct FeResults {
    /// Node ids in index order.
    pub node_ids: Vec<u32>,
    /// Initial positions in m.
    pub positions: Vec<[f64; 3]>,
    /// Element ids.
    pub elem_ids: Vec<u32>,
    /// Element connectivity as node indices.
    pub connectivity: Vec<[u32; 4]>,
    /// Output samples.
    pub frames: Vec<Frame>,
    /// History-node rows (time, node id, displacement).
    pub nodout: Vec<(f64, u32, [f64; 3])>,
    /// Energy rows.
    pub glstat: Vec<GlstatRow>,
    /// Summary.
    pub summary: FeSummary,
}

fn num(x: f64) -> std::io::Result<String> {
    if x.is_finite() {
        Ok(format!("{x:e}"))
    } else {
        Err(std::io::Error::other(
            "refusing to write a non-finite value",
        ))
    }
}

impl FeResults {
    /// Displacement of node `id` in the last frame.
    pub fn final_displacement_of(&self, id: u32) -> Option<[f64; 3]> {
        let i = self.node_ids.iter().position(|&n| n == id)?;
        Some(self.frames.last()?.displacement[i])
    }

    /// Write `nodout.csv`: `time,node,ux,uy,uz`.
    pub fn write_nodout(&self, path: &Path) -> Result<(), WriteError> {
        write_atomic_with(path, |w| self.nodout_to(w))
    }

    /// Write `glstat.csv`: `time,kinetic,internal,hourglass,external_work,time_step,damping`.
    pub fn write_glstat(&self, path: &Path) -> Result<(), WriteError> {
        write_atomic_with(path, |w| self.glstat_to(w))
    }

    /// Write one `.vtu` per frame into `dir` and the `.pvd` collection `dir/<stem>.pvd`.
    pub fn write_vtk_series(&self, dir: &Path, stem: &str) -> Result<(), WriteError> {
        for (k, f) in self.frames.iter().enumerate() {
            write_atomic_with(&dir.join(Self::frame_name(stem, k)), |w| {
                self.write_vtu(w, f)
            })?;
        }
        write_atomic(&dir.join(format!("{stem}.pvd")), self.pvd(stem).as_bytes())
    }

    /// The same files in memory, as (name, bytes): `nodout.csv`, `glstat.csv`, `<stem>.pvd`
    /// and its `.vtu` frames (for callers that write everything at once, such as scene runs).
    pub fn files(&self, stem: &str) -> std::io::Result<Vec<(String, Vec<u8>)>> {
        let mut out = Vec::with_capacity(self.frames.len() + 3);
        let mut buf = Vec::new();
        self.nodout_to(&mut buf)?;
        out.push(("nodout.csv".to_string(), std::mem::take(&mut buf)));
        self.glstat_to(&mut buf)?;
        out.push(("glstat.csv".to_string(), std::mem::take(&mut buf)));
        for (k, f) in self.frames.iter().enumerate() {
            self.write_vtu(&mut buf, f)?;
            out.push((Self::frame_name(stem, k), std::mem::take(&mut buf)));
        }
        out.push((format!("{stem}.pvd"), self.pvd(stem).into_bytes()));
        Ok(out)
    }

    fn nodout_to(&self, w: &mut dyn Write) -> std::io::Result<()> {
        writeln!(w, "time,node,ux,uy,uz")?;
        for (t, n, d) in &self.nodout {
            writeln!(
                w,
                "{},{n},{},{},{}",
                num(*t)?,
                num(d[0])?,
                num(d[1])?,
                num(d[2])?
            )?;
        }
        Ok(())
    }

    fn glstat_to(&self, w: &mut dyn Write) -> std::io::Result<()> {
        writeln!(
            w,
            "time,kinetic,internal,hourglass,external_work,time_step,damping"
        )?;
        for r in &self.glstat {
            let v = [
                r.time,
                r.kinetic,
                r.internal,
                r.hourglass,
                r.external_work,
                r.dt,
                r.damping,
            ];
            let s: Vec<String> = v.iter().map(|x| num(*x)).collect::<Result<_, _>>()?;
            writeln!(w, "{}", s.join(","))?;
        }
        Ok(())
    }

    fn frame_name(stem: &str, k: usize) -> String {
        format!("{stem}_{k:05}.vtu")
    }

    fn pvd(&self, stem: &str) -> String {
        let mut pvd = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n",
        );
        for (k, f) in self.frames.iter().enumerate() {
            pvd.push_str(&format!(
                "<DataSet timestep=\"{:e}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                f.time,
                Self::frame_name(stem, k)
            ));
        }
        pvd.push_str("</Collection>\n</VTKFile>\n");
        pvd
    }

    fn write_vtu(&self, w: &mut dyn Write, f: &Frame) -> std::io::Result<()> {
        let n = self.positions.len();
        let ne = self.connectivity.len();
        writeln!(w, "<?xml version=\"1.0\"?>")?;
        writeln!(
            w,
            "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">"
        )?;
        writeln!(
            w,
            "<UnstructuredGrid>\n<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{ne}\">"
        )?;
        writeln!(
            w,
            "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">"
        )?;
        for (p, d) in self.positions.iter().zip(&f.displacement) {
            writeln!(
                w,
                "{} {} {}",
                num(p[0] + d[0])?,
                num(p[1] + d[1])?,
                num(p[2] + d[2])?
            )?;
        }
        writeln!(w, "</DataArray>\n</Points>\n<Cells>")?;
        writeln!(
            w,
            "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">"
        )?;
        let mut offsets = Vec::with_capacity(ne);
        let mut off = 0;
        for c in &self.connectivity {
            if c[2] == c[3] {
                writeln!(w, "{} {} {}", c[0], c[1], c[2])?;
                off += 3;
            } else {
                writeln!(w, "{} {} {} {}", c[0], c[1], c[2], c[3])?;
                off += 4;
            }
            offsets.push(off);
        }
        writeln!(
            w,
            "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">"
        )?;
        for o in offsets {
            writeln!(w, "{o}")?;
        }
        writeln!(
            w,
            "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">"
        )?;
        for c in &self.connectivity {
            writeln!(w, "{}", if c[2] == c[3] { 5 } else { 9 })?;
        }
        writeln!(
            w,
            "</DataArray>\n</Cells>\n<PointData Vectors=\"displacement\">"
        )?;
        writeln!(
            w,
            "<DataArray type=\"Float64\" Name=\"displacement\" NumberOfComponents=\"3\" format=\"ascii\">"
        )?;
        for d in &f.displacement {
            writeln!(w, "{} {} {}", num(d[0])?, num(d[1])?, num(d[2])?)?;
        }
        writeln!(
            w,
            "</DataArray>\n</PointData>\n<CellData Scalars=\"von_mises_top\">"
        )?;
        for (name, vals) in [
            ("von_mises_top", &f.vm_top),
            ("von_mises_bottom", &f.vm_bottom),
            ("plastic_strain", &f.plastic_strain),
        ] {
            writeln!(
                w,
                "<DataArray type=\"Float64\" Name=\"{name}\" format=\"ascii\">"
            )?;
            for v in vals {
                writeln!(w, "{}", num(*v)?)?;
            }
            writeln!(w, "</DataArray>")?;
        }
        writeln!(
            w,
            "<DataArray type=\"UInt8\" Name=\"eroded\" format=\"ascii\">"
        )?;
        for e in &f.eroded {
            writeln!(w, "{}", u8::from(*e))?;
        }
        writeln!(
            w,
            "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>"
        )?;
        Ok(())
    }

    /// The `{"fe": {...}}` document.
    pub fn summary_json(&self) -> serde_json::Value {
        serde_json::json!({ "fe": self.summary })
    }
}
