//! Writing a run's files: every file is written to a temporary name in its folder and renamed
//! into place, so a reader never sees half a file and an interrupted run leaves the old one.

use std::fmt::Write as _;
use std::fs;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use shoal_sim::{Metrics, Recording};

/// Writes `contents` to `path` atomically (write a sibling temporary file, then rename).
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<(), String> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp: PathBuf = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut file = fs::File::create(&tmp)?;
        file.write_all(contents)?;
        file.sync_all()?;
        fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = fs::remove_file(&tmp);
        format!("cannot write {}: {e}", path.display())
    })
}

/// `trajectory.csv`: one row per vehicle per recorded frame.
pub fn trajectory_csv(recording: &Recording) -> Result<Vec<u8>, String> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    let header = [
        "t",
        "id",
        "role",
        "x",
        "y",
        "psi",
        "u",
        "v",
        "r",
        "behaviour",
        "formation",
        "delta",
    ];
    writer.write_record(header).map_err(|e| e.to_string())?;
    let mut cell = String::new();
    for frame in &recording.frames {
        let formation = frame
            .formation
            .map(|k| format!("{k:?}").to_lowercase())
            .unwrap_or_default();
        let delta = frame.delta.map(|d| format!("{d:.4}")).unwrap_or_default();
        for v in &frame.vehicles {
            let mut record: Vec<String> = Vec::with_capacity(header.len());
            cell.clear();
            let _ = write!(cell, "{:.2}", frame.time_s);
            record.push(cell.clone());
            record.push(v.id.to_string());
            record.push(v.role.name().to_string());
            for value in [
                v.pose.position.x,
                v.pose.position.y,
                v.pose.heading,
                v.nu.u,
                v.nu.v,
                v.nu.r,
            ] {
                record.push(format!("{value:.4}"));
            }
            record.push(v.behavior.name().to_string());
            record.push(formation.clone());
            record.push(delta.clone());
            writer.write_record(&record).map_err(|e| e.to_string())?;
        }
    }
    writer.into_inner().map_err(|e| e.to_string())
}

/// `metrics.json`, pretty-printed.
pub fn metrics_json(metrics: &Metrics) -> Result<Vec<u8>, String> {
    let mut text = serde_json::to_vec_pretty(metrics).map_err(|e| e.to_string())?;
    text.push(b'\n');
    Ok(text)
}
