//! Checkpoints of dynamic runs (issue 21): everything a run needs to continue **bitwise
//! identical** to the uninterrupted run, and its file format.
//!
//! A checkpoint is taken after an accepted step (its observer call done) and holds:
//! - the scheme's state ([`SchemeState`]): for generalized-alpha t, q, q', q'', the acceleration
//!   variable `a`, lambda, the next step size h, the counters, and the **arguments the
//!   factorized iteration matrix was assembled at** ([`JacobianArgs`]: the iterate q, q', lambda,
//!   t and `c_K`, `c_C`); the matrix itself is not stored: a resumed run re-assembles and
//!   re-factorizes it there (assembly and factorization are deterministic), so the modified
//!   Newton of the resumed run takes the same iterates. That factorization is not counted
//!   (the counters of a resumed run equal the uninterrupted run's). For central differences
//!   t, q, q', q'' and the energy scale of the stability check;
//! - the running integrals of the system ([`SystemState`]: load work, dissipated energy and the
//!   powers at the last state);
//! - what the scene's observer carries between steps ([`ObserverState`]: the step number, the
//!   largest violation, the last energies, the wall-force history of [`crate::scene::walls`]);
//! - what the output folder holds ([`OutputState`]: rows and bytes of `probes.csv`, the frames
//!   of `series.pvd` / `bodies.pvd`), so a resumed run truncates the files to the checkpoint
//!   and appends;
//! - the scene as canonical JSON (sorted keys, overrides applied) and its hash: a resumed run
//!   refuses a changed scene naming the changed fields ([`Checkpoint::check_scene`]). The
//!   scene's canonical form, hash and diff are the scene's business: [`crate::scene::canonical`]
//!   (this module knows no scene, so the scene's run can use it without an import circle).
//!
//! Wall times and their split restart with each run.
//!
//! **File format** (version [`FORMAT_VERSION`]): the 8 magic bytes [`MAGIC`], the format version
//! (u32, little endian), the payload's length (u64, LE), the payload (CBOR of [`Checkpoint`]:
//! f64 kept exactly) and the CRC-32 of the payload (u32, LE). [`Checkpoint::write`] writes a
//! temporary file and renames it, so a kill mid-write leaves the previous checkpoint.

use crate::error::{AncfError, Result};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The first 8 bytes of a checkpoint file.
pub const MAGIC: &[u8; 8] = b"ANCFCKPT";
/// The version of the file format this build reads and writes.
pub const FORMAT_VERSION: u32 = 1;
/// The file name in a run's output folder.
pub const FILE_NAME: &str = "checkpoint.bin";

/// Where the factorized iteration matrix of generalized-alpha was assembled.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JacobianArgs {
    /// The Newton iterate q it was assembled at.
    pub q: Vec<f64>,
    /// The iterate's velocity q'.
    pub v: Vec<f64>,
    /// The iterate's multipliers.
    pub lambda: Vec<f64>,
    /// The time of the step it was assembled for.
    pub t: f64,
    /// The weight `c_K` of the stiffness.
    pub c_k: f64,
    /// The weight `c_C` of the damping.
    pub c_c: f64,
}

/// The counters of a run (the summary's), carried across a restart.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Counters {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected_steps: usize,
    /// Newton iterations.
    pub newton_iterations: usize,
    /// Factorizations of the iteration matrix.
    pub factorizations: usize,
    /// Krylov iterations.
    pub linear_iterations: usize,
    /// The smallest step the rejection reached.
    pub smallest_step: f64,
    /// Time of the last accepted step.
    pub t_final: f64,
}

/// The generalized-alpha scheme between two steps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AlphaState {
    /// Time of the accepted state.
    pub t: f64,
    /// Reduced coordinates.
    pub q: Vec<f64>,
    /// Their velocities.
    pub v: Vec<f64>,
    /// The true accelerations q''.
    pub acc: Vec<f64>,
    /// The scheme's acceleration variable `a`.
    pub a: Vec<f64>,
    /// Lagrange multipliers.
    pub lambda: Vec<f64>,
    /// The step size the next step tries.
    pub h: f64,
    /// The arguments of the factorized iteration matrix (None: stale, the next iteration
    /// assembles one).
    pub jacobian: Option<JacobianArgs>,
    /// The automatic solver choice fell back from Krylov to the direct solver.
    pub force_direct: bool,
    /// The direct solver of a symmetric matrix switched from Cholesky to LU (a matrix was not
    /// positive definite): LU from the start on resume.
    pub general_lu: bool,
    /// The Newton policy's contraction rate of a freshly factorized iteration matrix (what its
    /// next refactorization decision assumes; None: the policy's prior). A file without it
    /// reads as None.
    #[serde(default)]
    pub fresh_rate: Option<f64>,
    /// The steps and iterations on the iteration matrix so far (the Newton policy's
    /// [`MatrixCycle`](crate::integrator::generalized_alpha::MatrixCycle)). A file without
    /// it reads as a matrix assembled just now.
    #[serde(default)]
    pub matrix_cycle: [usize; 2],
}

/// The central-difference scheme between two steps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExplicitState {
    /// Time.
    pub t: f64,
    /// Reduced coordinates.
    pub q: Vec<f64>,
    /// Their velocities.
    pub v: Vec<f64>,
    /// The accelerations at (q, t).
    pub a: Vec<f64>,
    /// The energy scale of the stability check (the initial state's).
    pub scale: f64,
}

/// The state of one of the two schemes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Scheme {
    /// Implicit generalized-alpha.
    GeneralizedAlpha(AlphaState),
    /// Explicit central differences.
    CentralDifference(ExplicitState),
}

/// The running integrals a [`crate::integrator::SecondOrderSystem`] keeps between states.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct SystemState {
    /// Work of the scaled loads since t = 0 (trapezoidal).
    pub load_work: f64,
    /// Energy dissipated by the viscous stress since t = 0 (trapezoidal).
    pub dissipated: f64,
    /// (load power, viscous power) at the last recorded state.
    pub last_power: (f64, f64),
}

/// What an integrator hands out at a checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SchemeState {
    /// The scheme's own state.
    pub scheme: Scheme,
    /// The counters so far.
    pub counters: Counters,
    /// The system's running integrals.
    pub system: SystemState,
}

/// The wall-force bookkeeping of [`crate::scene::walls::WallForces`] between steps.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct WallState {
    /// `(t, M e')` at the last two recorded states.
    pub previous: Vec<(f64, Vec<f64>)>,
    /// `M e''` at the last state from the difference of the velocities (a run with bodies);
    /// zeros where the reduced equations of motion give it (solved for each row from `q_net`).
    pub m_accel: Vec<f64>,
    /// `Q_int - Q_ext` at the last state.
    pub q_net: Vec<f64>,
    /// (boundary term at t = 0, integrand at the last state, integral so far).
    pub work: Option<(f64, f64, f64)>,
    /// The wall work at the last state.
    pub work_now: f64,
}

/// What the scene's run carries between steps besides the integrator.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ObserverState {
    /// The next step's number (the accepted steps so far).
    pub step: usize,
    /// Largest constraint violation so far.
    pub max_violation: f64,
    /// (kinetic, strain) energy at the last state.
    pub last_energies: (f64, f64),
    /// The walls' force history.
    pub walls: WallState,
}

/// What the output folder holds at the checkpoint.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct OutputState {
    /// Rows of `probes.csv` (without the header).
    pub rows: usize,
    /// Length of `probes.csv` in bytes (header included).
    pub csv_bytes: u64,
    /// The time of the last row.
    pub t_last: Option<f64>,
    /// The frames of `series.pvd` (time, file).
    pub frames: Vec<(f64, String)>,
    /// The frames of `bodies.pvd`.
    pub body_frames: Vec<(f64, String)>,
}

/// Everything a run continues from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The scene as canonical JSON ([`crate::scene::canonical::canonical_json`]).
    pub scene: String,
    /// [`crate::scene::canonical::scene_hash`] of the
    /// [`crate::scene::canonical::comparable_json`] of `scene`.
    pub scene_hash: String,
    /// The scene's name in `summary.json` (the file's path).
    pub scene_name: String,
    /// The integrator's state.
    pub state: SchemeState,
    /// The scene observer's state.
    pub observer: ObserverState,
    /// The output folder's state (None: a run without files).
    pub output: Option<OutputState>,
}

impl Checkpoint {
    /// The file's bytes: magic, version, payload length, payload, CRC-32.
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        let mut payload = Vec::new();
        ciborium::into_writer(self, &mut payload)
            .map_err(|e| AncfError::Input(format!("cannot encode the checkpoint: {e}")))?;
        let mut out = Vec::with_capacity(payload.len() + 24);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        out.extend_from_slice(&payload);
        out.extend_from_slice(&crc32fast::hash(&payload).to_le_bytes());
        Ok(out)
    }

    /// Parse the bytes of the file `file` (named in the errors): a wrong magic, another format
    /// version, a truncated file or a bad checksum is an [`AncfError::Input`] saying which.
    pub fn from_bytes(bytes: &[u8], file: &str) -> Result<Self> {
        let bad = |what: String| {
            Err(AncfError::Input(format!(
                "{file} is not a usable checkpoint: {what}"
            )))
        };
        if bytes.len() < 8 || &bytes[..8] != MAGIC {
            return bad(format!(
                "it does not start with the magic bytes {:?} (not an ancf checkpoint)",
                std::str::from_utf8(MAGIC).unwrap_or("")
            ));
        }
        if bytes.len() < 20 {
            return bad(format!(
                "truncated ({} bytes, the header has 20)",
                bytes.len()
            ));
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        if version != FORMAT_VERSION {
            return bad(format!(
                "format version {version}, this build reads version {FORMAT_VERSION}"
            ));
        }
        let len = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
        let want = 20u64.saturating_add(len).saturating_add(4);
        if (bytes.len() as u64) != want {
            return bad(format!(
                "truncated or padded ({} bytes, the header announces {want})",
                bytes.len()
            ));
        }
        let payload = &bytes[20..20 + len as usize];
        let stored = u32::from_le_bytes(bytes[bytes.len() - 4..].try_into().expect("4 bytes"));
        let crc = crc32fast::hash(payload);
        if crc != stored {
            return bad(format!(
                "bad checksum (CRC-32 {crc:08x}, the file says {stored:08x}): the file is damaged"
            ));
        }
        ciborium::from_reader(payload).or_else(|e| bad(format!("cannot decode the payload: {e}")))
    }

    /// Write to `path` atomically: `path.tmp`, then a rename over `path`.
    pub fn write(&self, path: &Path) -> Result<()> {
        let bytes = self.to_bytes()?;
        let tmp = path.with_extension("bin.tmp");
        let io =
            |e: std::io::Error| AncfError::Input(format!("cannot write {}: {e}", path.display()));
        {
            use std::io::Write;
            let mut f = std::fs::File::create(&tmp).map_err(io)?;
            f.write_all(&bytes).map_err(io)?;
            f.sync_all().map_err(io)?;
        }
        std::fs::rename(&tmp, path).map_err(io)
    }

    /// Read the checkpoint file `path` ([`Checkpoint::from_bytes`]).
    pub fn read(path: &Path) -> Result<Self> {
        let bytes = std::fs::read(path)
            .map_err(|e| AncfError::Input(format!("cannot read {}: {e}", path.display())))?;
        Self::from_bytes(&bytes, &path.display().to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Checkpoint {
        Checkpoint {
            scene: "{\"a\":1}".into(),
            scene_hash: "0123456789abcdef".into(),
            scene_name: "s.toml".into(),
            state: SchemeState {
                scheme: Scheme::CentralDifference(ExplicitState {
                    t: 0.1,
                    q: vec![0.1 + 0.2, -1e-300, f64::MAX, 1.0 / 3.0],
                    v: vec![std::f64::consts::PI],
                    a: vec![],
                    scale: 7.0,
                }),
                counters: Counters::default(),
                system: SystemState::default(),
            },
            observer: ObserverState::default(),
            output: None,
        }
    }

    #[test]
    fn round_trip_is_exact() {
        let c = sample();
        let back = Checkpoint::from_bytes(&c.to_bytes().unwrap(), "x").unwrap();
        assert_eq!(back, c);
        let Scheme::CentralDifference(e) = &back.state.scheme else {
            panic!()
        };
        assert_eq!(e.q[0].to_bits(), (0.1f64 + 0.2).to_bits());
    }

    #[test]
    fn damaged_files_are_named_errors() {
        let b = sample().to_bytes().unwrap();
        let msg = |bytes: &[u8]| {
            Checkpoint::from_bytes(bytes, "ck.bin")
                .unwrap_err()
                .to_string()
        };
        assert!(
            msg(&b[..b.len() - 3]).contains("truncated"),
            "{}",
            msg(&b[..b.len() - 3])
        );
        let mut m = b.clone();
        m[0] = b'X';
        assert!(msg(&m).contains("magic"));
        let mut v = b.clone();
        v[8] = 9;
        assert!(msg(&v).contains("format version 9"));
        let mut c = b.clone();
        c[30] ^= 1;
        assert!(msg(&c).contains("checksum"));
        assert!(msg(&c).contains("ck.bin"));
    }
}
