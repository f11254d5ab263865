//! Provenance of a batch: content hashes of what it was flown with, recorded in
//! `batch.json` and checked by `batch merge`; and duplicate profiles, flown once.
//!
//! `batch.json` holds a `provenance` object:
//! * `vehicle_sha256`: SHA-256 of the vehicle file's bytes (of the embedded
//!   `assets/booster.toml` without `--vehicle`);
//! * `profiles_sha256`: each profile flown (its path as in `batch.csv`) and the SHA-256 of
//!   its bytes;
//! * `profile_set_sha256`: SHA-256 of the lines `PATH<TAB>SHA256<LF>` of every profile of
//!   the whole batch (before `--shard` slicing), in path order.
//!
//! The flight options are in the header's `settings`, which a merge already compares. A
//! merge refuses inputs whose vehicle hashes differ, shards whose profile sets differ, and
//! a profile given with two different contents, naming the field.

use crate::io::input::sha256_hex;
use crate::study::ensemble::output::{self, BatchFiles, BatchHeader};
use crate::study::ensemble::FlightRow;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// What a batch was flown with, by content.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct Provenance {
    /// SHA-256 of the vehicle file.
    pub vehicle_sha256: String,
    /// SHA-256 of the whole batch's list of profiles and their hashes.
    pub profile_set_sha256: String,
    /// The SHA-256 of each profile flown here.
    pub profiles_sha256: BTreeMap<String, String>,
}

/// The profiles of a batch once duplicates are removed.
#[derive(Debug, Clone)]
pub struct ProfileSet {
    /// The profiles to fly, in the order given.
    pub paths: Vec<PathBuf>,
    /// The SHA-256 of each readable profile, by its path key.
    pub hashes: BTreeMap<String, String>,
    /// One note per duplicate left out ("B is the same file as A").
    pub duplicates: Vec<String>,
}

/// Removes the profiles of `paths` (sorted) that are the same file as an earlier one (same
/// canonical path) or have the same bytes; files that cannot be read are kept (their
/// flight fails with the reason).
pub fn dedupe_profiles(paths: Vec<PathBuf>) -> ProfileSet {
    let mut by_canon: BTreeMap<PathBuf, String> = BTreeMap::new();
    let mut by_hash: BTreeMap<String, String> = BTreeMap::new();
    let mut out = ProfileSet {
        paths: Vec::new(),
        hashes: BTreeMap::new(),
        duplicates: Vec::new(),
    };
    for p in paths {
        let key = crate::study::ensemble::path_key(&p);
        if let Ok(c) = std::fs::canonicalize(&p) {
            if let Some(first) = by_canon.get(&c) {
                out.duplicates
                    .push(format!("{key} is the same file as {first}: flown once"));
                continue;
            }
            by_canon.insert(c, key.clone());
        }
        if let Ok(bytes) = crate::io::input::read_bytes(&p) {
            let h = sha256_hex(&bytes);
            if let Some(first) = by_hash.get(&h) {
                out.duplicates
                    .push(format!("{key} has the same content as {first}: flown once"));
                continue;
            }
            by_hash.insert(h.clone(), key.clone());
            out.hashes.insert(key, h);
        }
        out.paths.push(p);
    }
    out
}

/// The hash of a whole set of profiles (path and hash of each, in path order).
pub fn set_hash(hashes: &BTreeMap<String, String>) -> String {
    let mut s = String::new();
    for (k, v) in hashes {
        s.push_str(k);
        s.push('\t');
        s.push_str(v);
        s.push('\n');
    }
    sha256_hex(s.as_bytes())
}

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
