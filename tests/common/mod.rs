//! Helpers shared by the integration tests: where `../shared` is, and small numeric utilities.
#![allow(dead_code)]

use osc::core::Model;
use osc::io::urdf::{load_urdf, RootJoint};
use std::path::PathBuf;

/// The shared data folder: `$OSC_SHARED`, else `../shared` next to the repository.
/// `None` (with a printed reason) when it is absent, so a user's clone still passes.
pub fn shared_dir() -> Option<PathBuf> {
    let dir = match std::env::var_os("OSC_SHARED").filter(|s| !s.is_empty()) {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..").join("shared"),
    };
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("SKIPPED: shared data folder {} not found (set OSC_SHARED to point at it)", dir.display());
        None
    }
}

/// Every `*.urdf` in `$OSC_SHARED/models`, sorted.
pub fn shared_urdfs() -> Vec<PathBuf> {
    let Some(dir) = shared_dir() else { return Vec::new() };
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir.join("models"))
        .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.extension().is_some_and(|x| x == "urdf")).collect())
        .unwrap_or_default();
    v.sort();
    v
}

/// URDF models for the identity tests: every shared URDF with a free flyer, plus (for the fixed
/// base) the Panda, whose root is welded in its file's intent.
pub fn shared_models() -> Vec<(String, Model)> {
    let mut out = Vec::new();
    for p in shared_urdfs() {
        let name = p.file_stem().unwrap().to_string_lossy().to_string();
        for root in [RootJoint::FreeFlyer, RootJoint::Fixed] {
            let m = load_urdf(&p, root).unwrap_or_else(|e| panic!("{e}"));
            out.push((format!("{name} ({root:?})"), m));
        }
    }
    out
}

/// A small deterministic generator (xorshift64*), so tests need no extra crate.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
    pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }
}

/// A random configuration: angles in [−1.5, 1.5] rad, positions in [−1, 1] m, unit quaternions.
pub fn random_configuration(model: &Model, rng: &mut Rng) -> Vec<f64> {
    let mut q = model.neutral();
    for j in model.joints() {
        match j.kind {
            osc::core::JointKind::FreeFlyer => {
                for k in 0..3 {
                    q[j.idx_q + k] = rng.uniform(-1.0, 1.0);
                }
                let quat: Vec<f64> = rng.vec(4, -1.0, 1.0);
                let n = quat.iter().map(|x| x * x).sum::<f64>().sqrt();
                for k in 0..4 {
                    q[j.idx_q + 3 + k] = quat[k] / n;
                }
            }
            osc::core::JointKind::Fixed => {}
            _ => q[j.idx_q] = rng.uniform(-1.5, 1.5),
        }
    }
    q
}

/// `max|a − b| / max(1, max|b|)`: relative to the reference's scale, absolute near zero.
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
}

/// Largest error per quantity over the samples of one reference file.
#[derive(Default)]
pub struct Errors(pub std::collections::BTreeMap<&'static str, f64>);

impl Errors {
    pub fn add(&mut self, what: &'static str, ours: &[f64], theirs: &[f64]) {
        let e = rel_err(ours, theirs);
        let slot = self.0.entry(what).or_insert(0.0);
        *slot = slot.max(e);
    }
}

/// Runs `check` on every JSON in `$OSC_SHARED/<folder>`, prints each file's error table and
/// fails on any error above `tolerance` or any file that cannot be checked. Skips (with a
/// message) when the shared folder is absent.
pub fn check_reference_folder(folder: &str, tolerance: f64, check: impl Fn(&std::path::Path, &std::path::Path) -> Result<Errors, String>) {
    let Some(shared) = shared_dir() else { return };
    let dir = shared.join(folder);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no reference JSON in {}", dir.display());
    let mut failures = Vec::new();
    for file in &files {
        let name = file.file_name().unwrap().to_string_lossy().to_string();
        match check(&shared, file) {
            Err(e) => failures.push(format!("{name}: cannot check: {e}")),
            Ok(errs) => {
                println!("\n{name}: largest relative error per quantity (tolerance {tolerance:e})");
                for (what, e) in &errs.0 {
                    let verdict = if *e <= tolerance { "ok" } else { "FAIL" };
                    println!("  {what:<26} {e:>10.2e}  {verdict}");
                    if *e > tolerance {
                        failures.push(format!("{name}: {what} error {e:e}"));
                    }
                }
            }
        }
    }
    assert!(failures.is_empty(), "reference mismatches:\n{}", failures.join("\n"));
}
