//! `batch merge`: the outputs of a batch's shards (or of several batches) combined into
//! the files one run would write, once their provenance agrees.

use crate::study::ensemble::output::{self, BatchFiles, BatchHeader};
use crate::study::ensemble::provenance::{set_hash, Provenance};
use crate::study::ensemble::FlightRow;
use crate::{Error, Result};

/// Merges batches as [`output::merge`] does, after checking their provenance (vehicle
/// hash; for shards the profile-set hash; no profile with two contents); the merged
/// header carries the union of the profiles' hashes.
pub fn merge_checked(mut parts: Vec<BatchFiles>) -> Result<(BatchHeader, Vec<FlightRow>)> {
    let provs: Vec<Option<Provenance>> = parts
        .iter_mut()
        .map(|p| p.header.provenance.take())
        .collect();
    let sources: Vec<String> = parts.iter().map(|p| p.source.clone()).collect();
    let sharded = !parts.is_empty() && parts.iter().all(|p| p.shard.is_some());
    let have = provs.iter().filter(|p| p.is_some()).count();
    if have != 0 && have != provs.len() {
        let i = provs.iter().position(|p| p.is_none()).unwrap_or(0);
        return Err(Error::Input(format!(
            "merge: {} has no provenance in its batch.json (flown by an older lvwind) and the others have: fly it again",
            sources[i]
        )));
    }
    let mut merged: Option<Provenance> = None;
    for (i, p) in provs.iter().enumerate() {
        let Some(p) = p else { continue };
        if merged.is_none() {
            merged = Some(p.clone());
            continue;
        }
        let m = merged.as_mut().expect("set above");
        if p.vehicle_sha256 != m.vehicle_sha256 {
            return Err(Error::Input(format!(
                "merge: {} and {} were not flown alike: vehicle_sha256 {} vs {} (a different vehicle file)",
                sources[i], sources[0], short(&p.vehicle_sha256), short(&m.vehicle_sha256)
            )));
        }
        if sharded && p.profile_set_sha256 != m.profile_set_sha256 {
            return Err(Error::Input(format!(
                "merge: {} and {} are shards of different batches: profile_set_sha256 {} vs {} (different profiles)",
                sources[i], sources[0], short(&p.profile_set_sha256), short(&m.profile_set_sha256)
            )));
        }
        for (k, h) in &p.profiles_sha256 {
            if let Some(other) = m.profiles_sha256.insert(k.clone(), h.clone()) {
                if &other != h {
                    return Err(Error::Input(format!(
                        "merge: profile {k} has two contents: profiles_sha256 {} in {} vs {}",
                        short(h),
                        sources[i],
                        short(&other)
                    )));
                }
            }
        }
    }
    let (mut header, rows) = output::merge(parts)?;
    if let Some(mut m) = merged {
        let union = set_hash(&m.profiles_sha256);
        if sharded {
            if union != m.profile_set_sha256 {
                return Err(Error::Input(format!(
                    "merge: the shards' profiles do not make up their batch: profile_set_sha256 {} recorded, {} from the shards' profiles_sha256",
                    short(&m.profile_set_sha256),
                    short(&union)
                )));
            }
        } else {
            m.profile_set_sha256 = union;
        }
        header.provenance = Some(m);
    }
    Ok((header, rows))
}

fn short(h: &str) -> &str {
    &h[..h.len().min(12)]
}
