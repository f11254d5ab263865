//! Dispersed batches: every flight of a batch with a vehicle of its own, drawn from a
//! dispersions file ([`crate::study::dispersion`]).
//!
//! # Pairing, order and determinism
//!
//! * `cross`: every sample against every profile, P x N flights, in the order of the sorted
//!   profiles and, for each, samples 0 to N - 1;
//! * `one-to-one`: sample j with the j-th profile of the sorted list, N flights for N
//!   profiles (the classical Monte Carlo, a vehicle and a wind per flight).
//!
//! Sample j's values are drawn from its own random stream (seed, j), so they do not depend
//! on which flights a thread or a shard takes. Shard I of N is the flights at positions p
//! with p mod N = I of the list above. Each sample's vehicle is prepared once, when its
//! first flight needs it, shared by its flights and dropped after its last: the flights are
//! flown sample by sample so that few vehicles are alive at a time, and the rows are
//! returned in the list's order.

use super::fly::{fly_profile, BatchSettings};
use super::output::{DispersionRecord, ParameterRecord};
use super::rows::{path_key, FlightRow};
use crate::study::Dispersions;
use crate::{Error, Result};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// How the dispersed vehicles meet the profiles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pairing {
    /// Every sample against every profile.
    Cross,
    /// Sample j with the j-th profile.
    OneToOne,
}

impl Pairing {
    /// The name, as `--pairing` takes it and `batch.json` records it.
    pub fn name(self) -> &'static str {
        match self {
            Pairing::Cross => "cross",
            Pairing::OneToOne => "one-to-one",
        }
    }
}

/// The interval of the analysed times of the flexible-loop gain margin (s), as
/// `lvwind stability` analyses by default.
pub const LOOP_MARGIN_EVERY_S: f64 = 10.0;

/// A dispersed batch: the dispersions, the seed, the number of samples and the pairing.
#[derive(Debug, Clone)]
pub struct DispersedBatch {
    /// The validated dispersions file.
    pub dispersions: Dispersions,
    /// The seed of the draws.
    pub seed: u64,
    /// The number of dispersed vehicles.
    pub samples: u64,
    /// How they meet the profiles.
    pub pairing: Pairing,
    /// Also compute each vehicle's flexible-loop gain margin
    /// ([`crate::linear::smallest_flexible_gain_margin_db`], calm air, every
    /// [`LOOP_MARGIN_EVERY_S`]).
    pub loop_margins: bool,
}

impl DispersedBatch {
    /// What `batch.json` records of this batch: the dispersions file's name `file` and the
    /// SHA-256 of its bytes `bytes`, the seed, the samples, the pairing and each
    /// parameter's distribution in words.
    pub fn record(&self, file: &str, bytes: &[u8]) -> DispersionRecord {
        DispersionRecord {
            file: file.to_string(),
            sha256: crate::io::sha256_hex(bytes),
            seed: self.seed,
            samples: self.samples,
            pairing: self.pairing.name().into(),
            loop_margins: self.loop_margins,
            parameters: self
                .dispersions
                .parameters
                .iter()
                .map(|p| ParameterRecord {
                    key: p.key.clone(),
                    distribution: p.describe(),
                })
                .collect(),
        }
    }

    /// The flights of the batch over the sorted profiles `paths`: (profile, sample) in the
    /// batch's order. With `one-to-one` the number of samples must equal the number of
    /// profiles.
    pub fn flights(&self, paths: &[PathBuf]) -> Result<Vec<(PathBuf, u64)>> {
        use crate::io::{MAX_DISPERSED_FLIGHTS, MAX_DISPERSED_SAMPLES};
        if self.samples == 0 || self.samples > MAX_DISPERSED_SAMPLES {
            return Err(Error::Input(format!(
                "--samples {}: give 1 to {MAX_DISPERSED_SAMPLES} dispersed vehicles",
                self.samples
            )));
        }
        let flights = match self.pairing {
            Pairing::Cross => (paths.len() as u64).saturating_mul(self.samples),
            Pairing::OneToOne => self.samples,
        };
        if flights > MAX_DISPERSED_FLIGHTS {
            return Err(Error::Input(format!(
                "--samples {} against {} profiles: {flights} flights, at most {MAX_DISPERSED_FLIGHTS} in one batch (shard it, or fly fewer)",
                self.samples,
                paths.len()
            )));
        }
        match self.pairing {
            Pairing::Cross => Ok(paths
                .iter()
                .flat_map(|p| (0..self.samples).map(move |j| (p.clone(), j)))
                .collect()),
            Pairing::OneToOne => {
                if paths.len() as u64 != self.samples {
                    return Err(Error::Input(format!(
                        "--pairing one-to-one: {} profiles and {} samples: give as many samples as profiles (or leave --samples out)",
                        paths.len(),
                        self.samples
                    )));
                }
                Ok(paths.iter().cloned().zip(0..self.samples).collect())
            }
        }
    }
}

/// A sample's vehicle once prepared: the vehicle, its values and its loop margin.
struct Prepared {
    vehicle: crate::vehicle::Vehicle,
    loop_margin: Option<std::result::Result<Option<f64>, String>>,
}

enum Slot {
    Waiting,
    Ready(Arc<Prepared>),
    Failed(String),
    Done,
}

struct SampleSlot {
    slot: Slot,
    remaining: usize,
}

fn prepare(b: &DispersedBatch, values: &[f64], settings: &BatchSettings) -> Slot {
    match b.dispersions.vehicle(values) {
        Ok(vehicle) => {
            let loop_margin = b.loop_margins.then(|| {
                crate::linear::smallest_flexible_gain_margin_db(
                    &vehicle,
                    &settings.flight,
                    LOOP_MARGIN_EVERY_S,
                )
                .map_err(|e| e.to_string())
            });
            Slot::Ready(Arc::new(Prepared {
                vehicle,
                loop_margin,
            }))
        }
        Err(e) => Slot::Failed(format!(
            "dispersed vehicle: {}",
            crate::io::one_line(&e.to_string())
        )),
    }
}

/// Flies the dispersed `flights` (profile, sample), as [`DispersedBatch::flights`] lists
/// them or a shard of them, on `jobs` threads (0: one per core); the rows in the order of
/// `flights`, each with its sample and values. A sample whose combination of values makes
/// no valid vehicle gives failed rows with the reason; the others go on.
pub fn fly_dispersed(
    batch: &DispersedBatch,
    flights: &[(PathBuf, u64)],
    settings: &BatchSettings,
    jobs: usize,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<FlightRow>> {
    let pool = crate::io::worker_pool(jobs)?;
    let mut count: BTreeMap<u64, usize> = BTreeMap::new();
    for (_, j) in flights {
        *count.entry(*j).or_default() += 1;
    }
    let slots: BTreeMap<u64, Mutex<SampleSlot>> = count
        .into_iter()
        .map(|(j, n)| {
            (
                j,
                Mutex::new(SampleSlot {
                    slot: Slot::Waiting,
                    remaining: n,
                }),
            )
        })
        .collect();
    // flown sample by sample, so that few vehicles are alive at once
    let mut order: Vec<usize> = (0..flights.len()).collect();
    order.sort_by_key(|&i| (flights[i].1, i));
    let fly = |i: usize| -> FlightRow {
        let (path, j) = &flights[i];
        let values = batch.dispersions.sample(batch.seed, *j);
        let cell = &slots[j];
        let got = {
            let mut s = cell.lock().unwrap_or_else(|p| p.into_inner());
            if matches!(s.slot, Slot::Waiting) {
                s.slot = prepare(batch, &values, settings);
            }
            match &s.slot {
                Slot::Ready(p) => Ok(Arc::clone(p)),
                Slot::Failed(m) => Err(m.clone()),
                Slot::Waiting | Slot::Done => Err("internal error (a bug in lvwind): a sample's vehicle dropped before its last flight".into()),
            }
        };
        let mut row = match &got {
            Ok(p) => {
                let mut row = fly_profile(&p.vehicle, path, settings);
                match (&mut row.result, &p.loop_margin) {
                    (Ok(peaks), Some(Ok(m))) => peaks.flexible_loop_gain_margin_db = *m,
                    (Ok(_), Some(Err(e))) => row.warnings.push(format!(
                        "the flexible loop's gain margin could not be computed: {}",
                        crate::io::one_line(e)
                    )),
                    _ => {}
                }
                row
            }
            Err(m) => FlightRow {
                profile: path_key(path),
                result: Err(m.clone()),
                warnings: Vec::new(),
                untrusted: false,
                sample: None,
                parameters: Vec::new(),
            },
        };
        drop(got);
        {
            let mut s = cell.lock().unwrap_or_else(|p| p.into_inner());
            s.remaining -= 1;
            if s.remaining == 0 {
                s.slot = Slot::Done;
            }
        }
        row.sample = Some(*j);
        row.parameters = values;
        progress();
        row
    };
    let flown: Vec<(usize, FlightRow)> =
        pool.install(|| order.par_iter().map(|&i| (i, fly(i))).collect());
    let mut rows: Vec<Option<FlightRow>> = vec![None; flights.len()];
    for (i, r) in flown {
        rows[i] = Some(r);
    }
    Ok(rows
        .into_iter()
        .map(|r| r.expect("every flight flown once"))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn batch(samples: u64, pairing: Pairing) -> DispersedBatch {
        let dispersions = Dispersions::parse(
            crate::study::dispersion::EXAMPLE,
            "d.toml",
            crate::vehicle::DEFAULT_BOOSTER_TOML,
            "booster.toml",
        )
        .unwrap();
        DispersedBatch {
            dispersions,
            seed: 1,
            samples,
            pairing,
            loop_margins: false,
        }
    }

    #[test]
    fn the_flights_are_listed_profile_by_sample_and_bounded() {
        let paths: Vec<PathBuf> = ["a", "b"].iter().map(PathBuf::from).collect();
        let f = batch(3, Pairing::Cross).flights(&paths).unwrap();
        let got: Vec<(&str, u64)> = f.iter().map(|(p, j)| (p.to_str().unwrap(), *j)).collect();
        assert_eq!(
            got,
            [("a", 0), ("a", 1), ("a", 2), ("b", 0), ("b", 1), ("b", 2)]
        );
        let f = batch(2, Pairing::OneToOne).flights(&paths).unwrap();
        assert_eq!(f, vec![(paths[0].clone(), 0), (paths[1].clone(), 1)]);
        assert!(batch(3, Pairing::OneToOne).flights(&paths).is_err());
        // 11 profiles x 1,000,000 samples: more flights than one batch may hold, refused
        // before the list is made
        let many: Vec<PathBuf> = (0..11).map(|i| PathBuf::from(i.to_string())).collect();
        let e = batch(1_000_000, Pairing::Cross).flights(&many).unwrap_err();
        assert!(
            e.to_string().contains("11000000 flights, at most 10000000"),
            "{e}"
        );
        assert!(batch(0, Pairing::Cross).flights(&paths).is_err());
    }
}
