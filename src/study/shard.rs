//! Sharding: `--shard I/N` runs the variants whose index % N == I; `--shard auto` takes I and N
//! from a Slurm job array (`SLURM_ARRAY_TASK_ID`, `SLURM_ARRAY_TASK_COUNT`).

use std::str::FromStr;

/// One shard of a study (0-based `index` of `count`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 0-based shard index.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Default for Shard {
    fn default() -> Self {
        Self { index: 0, count: 1 }
    }
}

impl Shard {
    /// True when the variant at `index` belongs to this shard.
    pub fn owns(&self, index: usize) -> bool {
        index % self.count == self.index
    }

    /// `I/N` with 0 <= I < N.
    pub fn parse(text: &str) -> Result<Self, String> {
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| format!("--shard {text}: expected I/N (0-based I < N) or auto"))?;
        let parse = |s: &str| s.trim().parse::<usize>();
        match (parse(i), parse(n)) {
            (Ok(index), Ok(count)) if count > 0 && index < count => Ok(Self { index, count }),
            _ => Err(format!(
                "--shard {text}: expected I/N with whole numbers, N >= 1 and 0 <= I < N"
            )),
        }
    }

    /// From a Slurm job array: `SLURM_ARRAY_TASK_ID` (0-based with `--array=0-(N-1)`) and
    /// `SLURM_ARRAY_TASK_COUNT`, read through `var`.
    pub fn from_slurm(var: impl Fn(&str) -> Option<String>) -> Result<Self, String> {
        let get = |k: &str| {
            var(k)
                .ok_or_else(|| format!("--shard auto: {k} is not set (not in a Slurm job array?)"))
        };
        let (id, count) = (get("SLURM_ARRAY_TASK_ID")?, get("SLURM_ARRAY_TASK_COUNT")?);
        Self::parse(&format!("{id}/{count}")).map_err(|e| {
            format!("--shard auto: SLURM_ARRAY_TASK_ID={id}, SLURM_ARRAY_TASK_COUNT={count}: {e}")
        })
    }
}

impl FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        if s == "auto" {
            Self::from_slurm(|k| std::env::var(k).ok())
        } else {
            Self::parse(s)
        }
    }
}
