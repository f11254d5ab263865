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

use crate::io::sha256_hex;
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
        // a shipped profile given by name: the bytes of its embedded copy
        let bytes = crate::io::read_bytes(&p).ok().or_else(|| {
            crate::wind::io::shipped_by_name(&p).map(|(_, text)| text.as_bytes().to_vec())
        });
        if let Some(bytes) = bytes {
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
