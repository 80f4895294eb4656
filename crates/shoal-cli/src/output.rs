//! Writing a run's files: every file is written to a temporary name in its folder and renamed
//! into place, so a reader never sees half a file and an interrupted run leaves the old one. A
//! run's files are made in memory first and renamed into place together ([`FileSet`]), so a
//! failure while drawing a figure leaves the previous run's set whole; a folder being written
//! is locked ([`OutLock`]) against a second run into it.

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
    let tmp = temporary(dir, &name);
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

/// The temporary name `write_atomic` and [`FileSet`] give `name` in its folder.
fn temporary(dir: &Path, name: &str) -> PathBuf {
    dir.join(format!(".{name}.tmp-{}", std::process::id()))
}

/// Whether process `pid` is running, where the system says (`/proc`); elsewhere assumed so.
fn alive(pid: u32) -> bool {
    let proc = Path::new("/proc");
    !proc.is_dir() || proc.join(pid.to_string()).exists()
}

/// Removes the temporaries that runs killed part-way left in `dir` (a `.NAME.tmp-PID` whose
/// process is gone).
pub fn clean_stale_temporaries(dir: &Path) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let Some((_, pid)) = name.strip_prefix('.').and_then(|n| n.rsplit_once(".tmp-")) else {
            continue;
        };
        if let Ok(pid) = pid.parse::<u32>()
            && pid != std::process::id()
            && !alive(pid)
        {
            let _ = fs::remove_file(entry.path());
        }
    }
}

/// Files written into one folder as a set: all are written to temporaries first, and only when
/// every one is on disk are they renamed into place, one after the other.
#[derive(Debug, Default)]
pub struct FileSet {
    files: Vec<(String, Vec<u8>)>,
}

impl FileSet {
    /// Adds a file of the set.
    pub fn add(&mut self, name: &str, contents: Vec<u8>) {
        self.files.push((name.to_string(), contents));
    }

    /// Writes the set into `dir`. On an error nothing of the set is in place (the folder's
    /// earlier files stay as they were) unless the error came while renaming.
    pub fn commit(self, dir: &Path) -> Result<(), String> {
        fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        clean_stale_temporaries(dir);
        let mut staged = Vec::with_capacity(self.files.len());
        for (name, contents) in &self.files {
            let tmp = temporary(dir, name);
            let written = (|| {
                let mut file = fs::File::create(&tmp)?;
                file.write_all(contents)?;
                file.sync_all()
            })();
            staged.push(tmp);
            if let Err(e) = written {
                for t in &staged {
                    let _ = fs::remove_file(t);
                }
                return Err(format!("cannot write {}: {e}", dir.join(name).display()));
            }
        }
        for ((name, _), tmp) in self.files.iter().zip(&staged) {
            fs::rename(tmp, dir.join(name))
                .map_err(|e| format!("cannot write {}: {e}", dir.join(name).display()))?;
        }
        Ok(())
    }
}

/// A lock file younger than this without a process id in it is one being created, s.
const LOCK_BEING_WRITTEN_S: f64 = 5.0;

/// The lock on an output folder while a run writes into it: the file `.shoal-lock` holding the
/// writer's process id, removed when the lock is dropped. A lock left by a process that is no
/// longer running is taken over.
#[derive(Debug)]
pub struct OutLock {
    path: PathBuf,
}

impl OutLock {
    const NAME: &'static str = ".shoal-lock";

    /// Locks `dir` (which must exist), or says which process holds it.
    pub fn acquire(dir: &Path) -> Result<Self, String> {
        let path = dir.join(Self::NAME);
        for _ in 0..2 {
            match fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut file) => {
                    let _ = write!(file, "{}", std::process::id());
                    return Ok(Self { path });
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let holder = fs::read_to_string(&path)
                        .ok()
                        .and_then(|t| t.trim().parse::<u32>().ok());
                    match holder {
                        Some(pid) if alive(pid) => {
                            return Err(format!(
                                "another shoal (process {pid}) is writing into {}; wait for it, \
                                 or choose another --out",
                                dir.display()
                            ));
                        }
                        // No id yet: another run is creating it this very moment.
                        None if fs::metadata(&path)
                            .and_then(|m| m.modified())
                            .ok()
                            .and_then(|t| t.elapsed().ok())
                            .is_some_and(|age| age.as_secs_f64() < LOCK_BEING_WRITTEN_S) =>
                        {
                            return Err(format!(
                                "another shoal is starting to write into {}; wait for it, or \
                                 choose another --out",
                                dir.display()
                            ));
                        }
                        // Left by a run that was killed: take it over.
                        _ => {
                            let _ = fs::remove_file(&path);
                        }
                    }
                }
                Err(e) => return Err(format!("cannot lock {}: {e}", dir.display())),
            }
        }
        Err(format!("cannot lock {}", dir.display()))
    }
}

impl Drop for OutLock {
    fn drop(&mut self) {
        let _ = fs::remove_file(&self.path);
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_set_that_cannot_be_written_whole_leaves_the_old_one() {
        let dir = std::env::temp_dir().join(format!("shoal-fileset-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        fs::write(dir.join("a.csv"), "old").unwrap();
        let mut set = FileSet::default();
        set.add("a.csv", b"new".to_vec());
        // Its folder does not exist: this file of the set cannot be written.
        set.add("missing/b.svg", b"figure".to_vec());
        assert!(set.commit(&dir).is_err());
        assert_eq!(fs::read_to_string(dir.join("a.csv")).unwrap(), "old");
        let left: Vec<_> = fs::read_dir(&dir).unwrap().flatten().collect();
        assert_eq!(left.len(), 1, "no temporaries left: {left:?}");
        // Whole, it replaces the old set.
        let mut set = FileSet::default();
        set.add("a.csv", b"new".to_vec());
        set.add("b.svg", b"figure".to_vec());
        set.commit(&dir).unwrap();
        assert_eq!(fs::read_to_string(dir.join("a.csv")).unwrap(), "new");
        assert_eq!(fs::read_to_string(dir.join("b.svg")).unwrap(), "figure");
        let _ = fs::remove_dir_all(dir);
    }
}
