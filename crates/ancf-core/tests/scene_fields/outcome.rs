//! What a run writes: its files (summary.json without its timings) or the error's text.

use ancf_core::output::run_files::RunFiles;
use ancf_core::scene::*;

/// What a run leaves: its files (summary.json without its timings) or the error's text.
#[derive(Debug, PartialEq)]
pub enum Outcome {
    Wrote(Vec<(String, Vec<u8>)>),
    Refused(String),
    Failed(String),
}

fn files(dir: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let name = p.strip_prefix(dir).unwrap().display().to_string();
            let mut bytes = std::fs::read(&p).unwrap();
            if name == "summary.json" {
                let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                let m = v.as_object_mut().unwrap();
                m.retain(|k, _| !(k.contains("time") || k.contains("memory")));
                bytes = v.to_string().into_bytes();
            }
            out.push((name, bytes));
        }
    }
    out.sort();
    out
}

pub fn outcome(t: &toml::Table, tag: &str) -> Outcome {
    let text = toml::to_string(t).unwrap();
    let scene = match Scene::from_toml(&text) {
        Ok(s) => s,
        Err(e) => return Outcome::Refused(e.to_string()),
    };
    let dir = std::env::temp_dir().join(format!("ancf_scene_fields_{}_{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let res = (|| -> ancf_core::Result<()> {
        let mut f = RunFiles::create(&dir, &scene, "scene")?;
        if scene.dynamics.is_some() {
            // the CLI's path: checkpoints every output.checkpoint_every steps
            let files = std::cell::RefCell::new(f);
            let ck_path = dir.join(ancf_core::checkpoint::FILE_NAME);
            let mut save = |ck: ancf_core::checkpoint::Checkpoint| ck.write(&ck_path);
            let plan = ancf_core::scene::CheckpointPlan {
                every: scene.output.checkpoint_every,
                resume: None,
                save: &mut save,
            };
            let rep = scene
                .run_dynamic_checkpointed(
                    &mut |row| files.borrow_mut().row_with(row),
                    &mut |_| false,
                    Some(plan),
                )
                .map_err(|b| b.error)?;
            files.into_inner().finish_dynamic(&rep)?;
        } else {
            let (rep, sol, model) = scene.run_static()?;
            f.finish_static(&rep, &model, &sol.e)?;
        }
        Ok(())
    })();
    let out = match res {
        Ok(()) => Outcome::Wrote(files(&dir)),
        Err(e @ ancf_core::AncfError::Scene(_)) => Outcome::Refused(e.to_string()),
        Err(e) => Outcome::Failed(e.to_string()),
    };
    let _ = std::fs::remove_dir_all(&dir);
    out
}
