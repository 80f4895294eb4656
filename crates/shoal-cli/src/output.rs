//! Writing a run's files: every file is written to a temporary name in its folder and renamed
//! into place, so a reader never sees half a file and an interrupted run leaves the old one. A
//! run's files are made in memory first and renamed into place together ([`FileSet`]), so a
//! failure while drawing a figure leaves the previous run's set whole; a folder being written
//! is locked ([`OutLock`]) against a second run into it.

use std::fmt::Write as _;
use std::fs;
use std::io::{BufWriter, Write as _};
use std::path::{Path, PathBuf};

use shoal_sim::record::FrameSink;
use shoal_sim::{Frame, Metrics, Recording, Scenario};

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
    /// Files already on disk under their temporary name (a streamed trajectory).
    staged: Vec<Staged>,
}

impl FileSet {
    /// Adds a file of the set.
    pub fn add(&mut self, name: &str, contents: Vec<u8>) {
        self.files.push((name.to_string(), contents));
    }

    /// Adds a file of the set that was written as the run went ([`TrajectoryStream`]).
    pub fn add_staged(&mut self, staged: Staged) {
        self.staged.push(staged);
    }

    /// Writes the set into `dir`. On an error nothing of the set is in place (the folder's
    /// earlier files stay as they were) unless the error came while renaming.
    pub fn commit(mut self, dir: &Path) -> Result<(), String> {
        fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        clean_stale_temporaries(dir);
        for (name, contents) in &self.files {
            let tmp = temporary(dir, name);
            let written = (|| {
                let mut file = fs::File::create(&tmp)?;
                file.write_all(contents)?;
                file.sync_all()
            })();
            // Staged at once, so that a failure removes it with the others.
            self.staged.push(Staged {
                name: name.clone(),
                tmp: Some(tmp),
            });
            if let Err(e) = written {
                return Err(format!("cannot write {}: {e}", dir.join(name).display()));
            }
        }
        for staged in &mut self.staged {
            let target = dir.join(&staged.name);
            if let Some(tmp) = &staged.tmp {
                fs::rename(tmp, &target)
                    .map_err(|e| format!("cannot write {}: {e}", target.display()))?;
            }
            // In place: nothing to remove any more.
            staged.tmp = None;
        }
        Ok(())
    }
}

/// A file of a set on disk under its temporary name, removed if the set is never committed.
#[derive(Debug)]
pub struct Staged {
    name: String,
    /// Its temporary path, until it is renamed into place.
    tmp: Option<PathBuf>,
}

impl Drop for Staged {
    fn drop(&mut self) {
        if let Some(tmp) = &self.tmp {
            let _ = fs::remove_file(tmp);
        }
    }
}

/// `trajectory.csv` written as the run goes, so that a run's memory does not grow with its
/// duration: a temporary file in the run's folder, renamed into place with the rest of the set
/// ([`FileSet::add_staged`]) or removed if the set is not written.
pub struct TrajectoryStream {
    writer: Option<csv::Writer<BufWriter<fs::File>>>,
    tmp: PathBuf,
    error: Option<String>,
}

impl TrajectoryStream {
    /// Starts `dir/trajectory.csv` (the folder is made if missing) with its header.
    pub fn create(dir: &Path) -> Result<Self, String> {
        fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let tmp = temporary(dir, "trajectory.csv");
        let target = dir.join("trajectory.csv");
        let file = fs::File::create(&tmp)
            .map_err(|e| format!("cannot write {}: {e}", target.display()))?;
        let mut writer = csv::Writer::from_writer(BufWriter::new(file));
        let mut stream = Self {
            writer: None,
            tmp,
            error: None,
        };
        writer
            .write_record(TRAJECTORY_HEADER)
            .map_err(|e| format!("cannot write {}: {e}", target.display()))?;
        stream.writer = Some(writer);
        Ok(stream)
    }

    /// Ends the file: everything on disk, or the first error met while writing.
    pub fn finish(mut self) -> Result<Staged, String> {
        let target = self
            .tmp
            .parent()
            .unwrap_or(Path::new("."))
            .join("trajectory.csv");
        if let Some(e) = self.error.take() {
            return Err(format!("cannot write {}: {e}", target.display()));
        }
        let writer = self.writer.take();
        let synced = (|| -> Result<(), String> {
            let Some(writer) = writer else {
                return Ok(());
            };
            let file = writer
                .into_inner()
                .map_err(|e| e.to_string())?
                .into_inner()
                .map_err(|e| e.to_string())?;
            file.sync_all().map_err(|e| e.to_string())
        })();
        synced.map_err(|e| format!("cannot write {}: {e}", target.display()))?;
        Ok(Staged {
            name: "trajectory.csv".to_string(),
            tmp: Some(std::mem::take(&mut self.tmp)),
        })
    }
}

impl FrameSink for TrajectoryStream {
    fn frame(&mut self, frame: &Frame) {
        if self.error.is_some() {
            return;
        }
        if let Some(writer) = self.writer.as_mut()
            && let Err(e) = write_frame_rows(writer, frame)
        {
            self.error = Some(e.to_string());
        }
    }
}

impl Drop for TrajectoryStream {
    fn drop(&mut self) {
        // Not finished (the run failed): no half file is left behind. `finish` empties the
        // path, and removing an empty path does nothing.
        if !self.tmp.as_os_str().is_empty() {
            self.writer = None;
            let _ = fs::remove_file(&self.tmp);
            // And the folder, if the stream made it and nothing else is in it.
            if let Some(dir) = self.tmp.parent() {
                let _ = fs::remove_dir(dir);
            }
        }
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

/// The columns of `trajectory.csv`.
const TRAJECTORY_HEADER: [&str; 12] = [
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

/// `trajectory.csv`: one row per vehicle per recorded frame.
pub fn trajectory_csv(recording: &Recording) -> Result<Vec<u8>, String> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer
        .write_record(TRAJECTORY_HEADER)
        .map_err(|e| e.to_string())?;
    for frame in &recording.frames {
        write_frame_rows(&mut writer, frame).map_err(|e| e.to_string())?;
    }
    writer.into_inner().map_err(|e| e.to_string())
}

/// The rows of one frame of `trajectory.csv`, one per vehicle.
fn write_frame_rows<W: std::io::Write>(
    writer: &mut csv::Writer<W>,
    frame: &Frame,
) -> csv::Result<()> {
    let formation = frame
        .formation
        .map(|k| format!("{k:?}").to_lowercase())
        .unwrap_or_default();
    let delta = frame.delta.map(|d| format!("{d:.4}")).unwrap_or_default();
    let mut time = String::new();
    let _ = write!(time, "{:.2}", frame.time_s);
    for v in &frame.vehicles {
        let mut record: Vec<String> = Vec::with_capacity(TRAJECTORY_HEADER.len());
        record.push(time.clone());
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
        // A lost vehicle decides nothing: its latest behaviour is not what it does.
        record.push(if v.lost { "lost" } else { v.behavior.name() }.to_string());
        record.push(formation.clone());
        record.push(delta.clone());
        writer.write_record(&record)?;
    }
    Ok(())
}

/// `metrics.json`, pretty-printed.
pub fn metrics_json(metrics: &Metrics) -> Result<Vec<u8>, String> {
    let mut text = serde_json::to_vec_pretty(metrics).map_err(|e| e.to_string())?;
    text.push(b'\n');
    Ok(text)
}

/// `world.json`: the world as it was run (the file's obstacles and any generated ones), the
/// goal and the vehicles' starts, so that other tools can draw a run without parsing RON or
/// re-running a generator. Obstacles carry their ids as the messages number them; each has
/// its exact shape and a closed outline (a circle sampled at 64 points). World frame, metres;
/// angles in radians counter-clockwise from +x, as in `trajectory.csv`.
pub fn world_json(scenario: &Scenario) -> Result<Vec<u8>, String> {
    let obstacles: Vec<WorldObstacle> = scenario
        .world
        .obstacles()
        .iter()
        .enumerate()
        .map(|(id, obstacle)| WorldObstacle::of(id, obstacle))
        .collect();
    let vehicles = scenario
        .vehicles
        .iter()
        .map(|v| WorldVehicle {
            id: v.id,
            role: v.role.name(),
            start: [v.start.position.x, v.start.position.y],
            start_heading_rad: v.start.heading,
        })
        .collect();
    let world = WorldFile {
        scenario: &scenario.name,
        frame: "world frame: x and y in metres, angles in radians counter-clockwise from +x",
        goal: [scenario.goal.x, scenario.goal.y],
        vehicles,
        obstacles,
    };
    // Compact: a generated field's outlines run to thousands of points.
    let mut text = serde_json::to_vec(&world).map_err(|e| e.to_string())?;
    text.push(b'\n');
    Ok(text)
}

/// Points on a circle's outline in `world.json`.
const CIRCLE_OUTLINE_POINTS: usize = 64;

#[derive(serde::Serialize)]
struct WorldFile<'a> {
    scenario: &'a str,
    frame: &'static str,
    goal: [f64; 2],
    vehicles: Vec<WorldVehicle>,
    obstacles: Vec<WorldObstacle>,
}

#[derive(serde::Serialize)]
struct WorldVehicle {
    id: usize,
    role: &'static str,
    start: [f64; 2],
    start_heading_rad: f64,
}

#[derive(serde::Serialize)]
struct WorldObstacle {
    id: usize,
    #[serde(flatten)]
    shape: WorldShape,
    outline: Vec<[f64; 2]>,
}

#[derive(serde::Serialize)]
#[serde(tag = "shape", rename_all = "lowercase")]
enum WorldShape {
    Circle {
        center: [f64; 2],
        radius: f64,
    },
    Rect {
        center: [f64; 2],
        size: [f64; 2],
        rotation_rad: f64,
    },
    Polygon {
        vertices: Vec<[f64; 2]>,
    },
}

impl WorldObstacle {
    fn of(id: usize, obstacle: &shoal_sim::shoal_geom::Obstacle) -> Self {
        use shoal_sim::shoal_geom::ObstacleShape;
        let xy = |p: &shoal_sim::shoal_geom::DVec2| [p.x, p.y];
        let shape = match obstacle.shape() {
            ObstacleShape::Circle { center, radius } => WorldShape::Circle {
                center: xy(center),
                radius: *radius,
            },
            ObstacleShape::Rect {
                center,
                half_extents,
                rotation,
            } => WorldShape::Rect {
                center: xy(center),
                size: [2.0 * half_extents.x, 2.0 * half_extents.y],
                rotation_rad: *rotation,
            },
            ObstacleShape::Polygon { vertices } => WorldShape::Polygon {
                vertices: vertices.iter().map(xy).collect(),
            },
        };
        Self {
            id,
            shape,
            outline: obstacle
                .outline(CIRCLE_OUTLINE_POINTS)
                .iter()
                .map(xy)
                .collect(),
        }
    }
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
