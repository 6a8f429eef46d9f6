//! The scene's identity across a restart: its canonical JSON (what a checkpoint stores), the
//! hash of its comparable form, and the diff that names the fields a resumed run found changed
//! ([`Checkpoint::check_scene`]). The scene's business, kept here so that [`crate::checkpoint`]
//! (the file format, used by the integrators) does not depend on the scene.

use super::Scene;
use crate::checkpoint::Checkpoint;
use crate::error::{AncfError, Result};

/// The scene's JSON with sorted keys (serde_json's maps are ordered): what a checkpoint stores
/// (a resumed run without a scene file runs it).
pub fn canonical_json(scene: &Scene) -> Result<String> {
    let v: serde_json::Value = serde_json::from_str(&scene.to_json()?)
        .map_err(|e| AncfError::Scene(format!("scene JSON: {e}")))?;
    Ok(v.to_string())
}

/// The form of a canonical scene JSON that is hashed and compared: without
/// `output.checkpoint_every` (a resumed run may checkpoint at another rate).
pub fn comparable_json(canonical: &str) -> Result<String> {
    let mut v: serde_json::Value = serde_json::from_str(canonical)
        .map_err(|e| AncfError::Scene(format!("scene JSON: {e}")))?;
    if let Some(o) = v.get_mut("output").and_then(|o| o.as_object_mut()) {
        o.remove("checkpoint_every");
    }
    Ok(v.to_string())
}

/// FNV-1a (64 bits) of the text, as 16 hex digits.
pub fn scene_hash(json: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in json.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// What a checkpoint of `scene` stores of it: its canonical JSON and the [`scene_hash`] of its
/// comparable form.
pub(super) fn checkpoint_identity(scene: &Scene) -> Result<(String, String)> {
    let json = canonical_json(scene)?;
    let hash = scene_hash(&comparable_json(&json)?);
    Ok((json, hash))
}

/// The fields that differ between two scenes' JSON, as `path: old -> new` (`dynamics.dt: 0.001
/// -> 0.002`, `probe[1]: absent -> {...}`), in path order.
pub fn scene_changes(old: &str, new: &str) -> Result<Vec<String>> {
    let parse = |s: &str| -> Result<serde_json::Value> {
        serde_json::from_str(s).map_err(|e| AncfError::Scene(format!("scene JSON: {e}")))
    };
    let mut out = Vec::new();
    diff_values("", &parse(old)?, &parse(new)?, &mut out);
    Ok(out)
}

fn diff_values(path: &str, a: &serde_json::Value, b: &serde_json::Value, out: &mut Vec<String>) {
    use serde_json::Value;
    let join = |k: &str| {
        if path.is_empty() {
            k.to_string()
        } else {
            format!("{path}.{k}")
        }
    };
    let show = |v: Option<&Value>| v.map_or("absent".to_string(), |v| v.to_string());
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let keys: std::collections::BTreeSet<&String> = x.keys().chain(y.keys()).collect();
            for k in keys {
                match (x.get(k), y.get(k)) {
                    (Some(p), Some(q)) => diff_values(&join(k), p, q, out),
                    (p, q) => out.push(format!("{}: {} -> {}", join(k), show(p), show(q))),
                }
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            for i in 0..x.len().max(y.len()) {
                let p = format!("{path}[{i}]");
                match (x.get(i), y.get(i)) {
                    (Some(u), Some(w)) => diff_values(&p, u, w, out),
                    (u, w) => out.push(format!("{p}: {} -> {}", show(u), show(w))),
                }
            }
        }
        _ if a != b => out.push(format!("{path}: {a} -> {b}")),
        _ => {}
    }
}

impl Checkpoint {
    /// Refuse to continue this checkpoint with `scene` if it changed, naming the changed fields:
    /// `cannot resume: the scene changed (dynamics.dt: 0.001 -> 0.002)`.
    pub fn check_scene(&self, scene: &Scene) -> Result<()> {
        let now = comparable_json(&canonical_json(scene)?)?;
        let then = comparable_json(&self.scene)?;
        if scene_hash(&now) == self.scene_hash && now == then {
            return Ok(());
        }
        let changes = scene_changes(&then, &now)?;
        Err(AncfError::Scene(format!(
            "cannot resume: the scene changed ({})",
            if changes.is_empty() {
                "its canonical form differs".to_string()
            } else {
                changes.join("; ")
            }
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changes_name_the_paths() {
        let c = scene_changes(
            r#"{"dynamics":{"dt":0.001},"probe":[{"a":1}]}"#,
            r#"{"dynamics":{"dt":0.002},"probe":[{"a":1},{"b":2}]}"#,
        )
        .unwrap();
        assert_eq!(
            c,
            vec![
                "dynamics.dt: 0.001 -> 0.002".to_string(),
                "probe[1]: absent -> {\"b\":2}".to_string()
            ]
        );
    }
}
