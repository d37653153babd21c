//! Versioned, data-only checkpoints: everything the trajectory depends on and nothing else.
//!
//! Layout: magic `TURNOVER` | schema version (u32 LE) | payload length (u64 LE) | payload
//! (bincode) | CRC-32 of everything before it (u32 LE). The neighbour list is not stored: force
//! sums do not depend on its history (see `neighbors`), and the RNG position is the step counter.

use serde::{Deserialize, Serialize};

use crate::error::CheckpointError;
use crate::params::Config;
use crate::simulation::Simulation;
use crate::state::Cells;

const MAGIC: &[u8; 8] = b"TURNOVER";
/// Bump on any change of the payload layout or of the meaning of a stored field.
pub const SCHEMA_VERSION: u32 = 1;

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
    if version != SCHEMA_VERSION {
        return Err(err(format!(
            "has schema version {version}; this build of turnover reads version {SCHEMA_VERSION} (use the turnover version that wrote it)"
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
    let p: Payload = bincode::deserialize(&bytes[20..end]).map_err(|e| err(format!("is corrupted (payload: {e})")))?;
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
    ];
    if lens.iter().any(|&l| l != n) {
        return Err("is inconsistent (cell arrays of different lengths)".into());
    }
    if c.clone.iter().any(|&k| k as usize >= n_clones) {
        return Err("is inconsistent (a clone index outside the config's clones)".into());
    }
    Ok(())
}
