//! Versioned, data-only checkpoints: everything the trajectory depends on and nothing else.
//!
//! Layout: magic `TURNOVER` | schema version (u32 LE) | payload length (u64 LE) | payload
//! (bincode) | CRC-32 of everything before it (u32 LE). The neighbour list is not stored: force
//! sums do not depend on its history (see `neighbors`), and the RNG position is the step counter.

use serde::{Deserialize, Serialize};

use crate::error::CheckpointError;
use crate::lifecycle::random_polarity;
use crate::params::Config;
use crate::simulation::Simulation;
use crate::state::Cells;

const MAGIC: &[u8; 8] = b"TURNOVER";
/// Bump on any change of the payload layout or of the meaning of a stored field. Version 2 added
/// the polarity of each cell; version 1 is still read (see `decode`).
pub const SCHEMA_VERSION: u32 = 2;

#[derive(Serialize, Deserialize)]
struct Payload {
    /// The resolved config as TOML (exact float round trip).
    config: String,
    seed: u64,
    origin: f64,
    step: u64,
    next_id: u64,
    cells: Cells,
}

/// The payload of schema version 1: cells without a polarity.
#[derive(Deserialize)]
struct PayloadV1 {
    config: String,
    seed: u64,
    origin: f64,
    step: u64,
    next_id: u64,
    cells: CellsV1,
}

#[derive(Deserialize)]
struct CellsV1 {
    id: Vec<u64>,
    parent: Vec<i64>,
    clone: Vec<u32>,
    center: Vec<[f64; 2]>,
    angle: Vec<f64>,
    separation: Vec<f64>,
    growth_progress: Vec<f64>,
    growth_rate: Vec<f64>,
    alive: Vec<bool>,
    death_time: Vec<f64>,
    scheduled_death: Vec<f64>,
}

impl PayloadV1 {
    /// A version-1 run had no motility (f_a = 0 before version 2), so its cells' polarity never
    /// mattered; each gets the polarity the fill would have drawn for its id.
    fn upgrade(self) -> Payload {
        let c = self.cells;
        let polarity = c.id.iter().map(|&id| random_polarity(self.seed, id)).collect();
        let cells = Cells {
            id: c.id,
            parent: c.parent,
            clone: c.clone,
            center: c.center,
            angle: c.angle,
            separation: c.separation,
            growth_progress: c.growth_progress,
            growth_rate: c.growth_rate,
            alive: c.alive,
            death_time: c.death_time,
            scheduled_death: c.scheduled_death,
            polarity,
        };
        Payload {
            config: self.config,
            seed: self.seed,
            origin: self.origin,
            step: self.step,
            next_id: self.next_id,
            cells,
        }
    }
}

pub fn encode(sim: &Simulation) -> Vec<u8> {
    let payload = Payload {
        config: sim.config().to_toml(),
        seed: sim.seed(),
        origin: sim.origin(),
        step: sim.step_count(),
        next_id: sim.next_id(),
        cells: sim.cells().clone(),
    };
    let body = bincode::serialize(&payload).expect("plain data always serialises");
    let mut out = Vec::with_capacity(body.len() + 24);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&SCHEMA_VERSION.to_le_bytes());
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(&body);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

pub fn decode(bytes: &[u8]) -> Result<Simulation, CheckpointError> {
    let err = |m: String| CheckpointError(m);
    if bytes.len() < 8 || &bytes[..8] != MAGIC {
        return Err(err("is not a turnover checkpoint (wrong magic bytes)".into()));
    }
    if bytes.len() < 24 {
        return Err(err(format!("is truncated ({} bytes, header and digest need 24)", bytes.len())));
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap());
    if version != SCHEMA_VERSION && version != 1 {
        return Err(err(format!(
            "has schema version {version}; this build of turnover reads versions 1 to {SCHEMA_VERSION} (use the turnover version that wrote it)"
        )));
    }
    let len = u64::from_le_bytes(bytes[12..20].try_into().unwrap());
    let expected = 20u64.saturating_add(len).saturating_add(4);
    if (bytes.len() as u64) < expected {
        return Err(err(format!("is truncated ({} of {expected} bytes)", bytes.len())));
    }
    if (bytes.len() as u64) > expected {
        return Err(err(format!("has {} trailing bytes after its end (corrupted)", bytes.len() as u64 - expected)));
    }
    let end = bytes.len() - 4;
    let stored = u32::from_le_bytes(bytes[end..].try_into().unwrap());
    if crc32fast::hash(&bytes[..end]) != stored {
        return Err(err("is corrupted (CRC-32 digest mismatch)".into()));
    }
    let corrupted = |e: bincode::Error| err(format!("is corrupted (payload: {e})"));
    let body = &bytes[20..end];
    let p: Payload = if version == 1 {
        bincode::deserialize::<PayloadV1>(body).map_err(corrupted)?.upgrade()
    } else {
        bincode::deserialize(body).map_err(corrupted)?
    };
    let config =
        Config::from_toml(&p.config, "checkpoint config").map_err(|e| err(format!("holds an invalid config: {e}")))?;
    check_cells(&p.cells, config.clones.len()).map_err(err)?;
    Simulation::restore(config, p.seed, p.origin, p.step, p.next_id, p.cells)
        .map_err(|e| err(format!("cannot be restored: {e}")))
}

fn check_cells(c: &Cells, n_clones: usize) -> Result<(), String> {
    let n = c.len();
    let lens = [
        c.parent.len(),
        c.clone.len(),
        c.center.len(),
        c.angle.len(),
        c.separation.len(),
        c.growth_progress.len(),
        c.growth_rate.len(),
        c.alive.len(),
        c.death_time.len(),
        c.scheduled_death.len(),
        c.polarity.len(),
    ];
    if lens.iter().any(|&l| l != n) {
        return Err("is inconsistent (cell arrays of different lengths)".into());
    }
    if c.clone.iter().any(|&k| k as usize >= n_clones) {
        return Err("is inconsistent (a clone index outside the config's clones)".into());
    }
    Ok(())
}
