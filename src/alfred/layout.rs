//! A floor plan's layout files: the reachable grid (`FloorPlan<N>-layout.npy`), the
//! receptacles' interaction poses (`-openable.json`) and the object types present
//! (`-objects.json`), and shortest-path distances on the grid.
//!
//! Distances are integer numbers of 0.25 m steps along 4-connected paths over the
//! reachable cells (breadth-first search), so action costs stay exact for every planner.

use std::collections::{BTreeMap, HashMap, VecDeque};
use std::path::{Path, PathBuf};

use super::ids::{GridPose, GRID_STEP};
use super::npy;
use super::Error;

/// The reachable cells of a floor plan, with breadth-first distances between them.
#[derive(Debug, Clone, Default)]
pub struct Grid {
    cells: Vec<(i32, i32)>,
    index: HashMap<(i32, i32), u32>,
}

impl Grid {
    /// A grid from reachable positions in metres (snapped to 0.25 m cells).
    pub fn from_metres(points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        let mut g = Grid::default();
        for (x, z) in points {
            let c = (
                (x / GRID_STEP).round() as i32,
                (z / GRID_STEP).round() as i32,
            );
            if !g.index.contains_key(&c) {
                g.index.insert(c, g.cells.len() as u32);
                g.cells.push(c);
            }
        }
        g
    }

    /// The number of reachable cells.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// True when no cell is reachable.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// True when the cell is reachable.
    pub fn contains(&self, cell: (i32, i32)) -> bool {
        self.index.contains_key(&cell)
    }

    /// The reachable cell nearest to a cell (itself when reachable); `None` on an empty grid.
    pub fn snap(&self, cell: (i32, i32)) -> Option<(i32, i32)> {
        if self.contains(cell) {
            return Some(cell);
        }
        self.cells.iter().copied().min_by_key(|&(x, z)| {
            let (dx, dz) = ((x - cell.0) as i64, (z - cell.1) as i64);
            (dx * dx + dz * dz, x, z)
        })
    }

    /// Steps from `from` to every reachable cell (`u32::MAX` where not connected).
    fn bfs(&self, from: (i32, i32)) -> Vec<u32> {
        let mut dist = vec![u32::MAX; self.cells.len()];
        let Some(&start) = self.index.get(&from) else {
            return dist;
        };
        dist[start as usize] = 0;
        let mut queue = VecDeque::from([start]);
        while let Some(i) = queue.pop_front() {
            let (x, z) = self.cells[i as usize];
            let d = dist[i as usize] + 1;
            for n in [(x + 1, z), (x - 1, z), (x, z + 1), (x, z - 1)] {
                if let Some(&j) = self.index.get(&n) {
                    if dist[j as usize] == u32::MAX {
                        dist[j as usize] = d;
                        queue.push_back(j);
                    }
                }
            }
        }
        dist
    }

    /// The matrix of shortest-path steps between poses. A pose off the grid is snapped to
    /// its nearest reachable cell; where no path exists (a disconnected grid) the
    /// Manhattan distance stands in, and the pair is logged.
    pub fn distances(&self, poses: &[GridPose]) -> Vec<Vec<u32>> {
        let cells: Vec<(i32, i32)> = poses
            .iter()
            .map(|p| self.snap((p.x, p.z)).unwrap_or((p.x, p.z)))
            .collect();
        let mut cache: HashMap<(i32, i32), Vec<u32>> = HashMap::new();
        let mut out = vec![vec![0u32; poses.len()]; poses.len()];
        for (i, a) in cells.iter().enumerate() {
            let from = cache.entry(*a).or_insert_with(|| self.bfs(*a));
            for (j, b) in cells.iter().enumerate() {
                let d = self
                    .index
                    .get(b)
                    .map(|&k| from[k as usize])
                    .unwrap_or(u32::MAX);
                out[i][j] = if d == u32::MAX {
                    log::debug!("no grid path between {a:?} and {b:?}");
                    (a.0 - b.0).unsigned_abs() + (a.1 - b.1).unsigned_abs()
                } else {
                    d
                };
            }
        }
        out
    }
}

/// The three layout files of a floor plan.
#[derive(Debug, Clone, Default)]
pub struct Layout {
    /// `FloorPlan205`.
    pub floor_plan: String,
    /// The reachable grid.
    pub grid: Grid,
    /// Receptacle id -> the pose the agent takes to interact with it.
    pub openable: BTreeMap<String, GridPose>,
    /// Object types present in the floor plan.
    pub object_types: Vec<String>,
}

impl Layout {
    /// Reads `<dir>/<floor_plan>-layout.npy`, `-openable.json` and `-objects.json`.
    /// A missing `-objects.json` is empty; the other two are required.
    pub fn load(dir: &Path, floor_plan: &str) -> Result<Self, Error> {
        let npy_path = dir.join(format!("{floor_plan}-layout.npy"));
        let bytes = read(&npy_path)?;
        let array = npy::read_f64(&bytes).map_err(|message| Error::Layout {
            file: npy_path.clone(),
            message,
        })?;
        if array.shape.len() != 2 || array.shape[1] != 2 {
            return Err(Error::Layout {
                file: npy_path,
                message: format!("expected a (K, 2) array, found shape {:?}", array.shape),
            });
        }
        let grid = Grid::from_metres(array.data.chunks_exact(2).map(|c| (c[0], c[1])));

        let open_path = dir.join(format!("{floor_plan}-openable.json"));
        let raw: BTreeMap<String, Vec<f64>> = parse_json(&open_path)?;
        let mut openable = BTreeMap::new();
        for (id, v) in raw {
            if v.len() < 4 {
                return Err(Error::Json {
                    file: open_path,
                    field: id,
                    message: format!("expected [x, z, rotation, horizon], found {v:?}"),
                });
            }
            openable.insert(id, GridPose::from_metres(v[0], v[1], v[2], v[3]));
        }

        let obj_path = dir.join(format!("{floor_plan}-objects.json"));
        let object_types = if obj_path.is_file() {
            parse_json(&obj_path)?
        } else {
            Vec::new()
        };
        Ok(Layout {
            floor_plan: floor_plan.to_string(),
            grid,
            openable,
            object_types,
        })
    }
}

fn read(path: &PathBuf) -> Result<Vec<u8>, Error> {
    crate::input::read_bytes(path, crate::input::MAX_INPUT_BYTES).map_err(|source| Error::Io {
        path: path.clone(),
        source,
    })
}

fn parse_json<T: serde::de::DeserializeOwned>(path: &PathBuf) -> Result<T, Error> {
    let bytes = read(path)?;
    let de = &mut serde_json::Deserializer::from_slice(&bytes);
    serde_path_to_error::deserialize(de).map_err(|e| Error::Json {
        file: path.clone(),
        field: e.path().to_string(),
        message: e.into_inner().to_string(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(x: i32, z: i32) -> GridPose {
        GridPose {
            x,
            z,
            rotation: 0,
            horizon: 30,
        }
    }

    #[test]
    fn distances_follow_the_grid_around_walls() {
        // A U shape: the direct way from (0,0) to (2,0) is blocked at (1,0).
        let pts = [(0, 0), (0, 1), (1, 1), (2, 1), (2, 0)];
        let g = Grid::from_metres(pts.iter().map(|&(x, z)| (x as f64 * 0.25, z as f64 * 0.25)));
        let d = g.distances(&[pose(0, 0), pose(2, 0), pose(1, 0)]);
        assert_eq!(d[0][1], 4);
        assert_eq!(d[1][0], 4);
        assert_eq!(d[0][0], 0);
        // (1,0) is off the grid: snapped to its nearest reachable cell, ties to the
        // smallest coordinates, (0,0).
        assert_eq!(d[0][2], 0);
        assert_eq!(d[1][2], 4);
    }

    #[test]
    fn disconnected_cells_fall_back_to_manhattan() {
        let g = Grid::from_metres([(0.0, 0.0), (1.0, 1.0)]);
        let d = g.distances(&[pose(0, 0), pose(4, 4)]);
        assert_eq!(d[0][1], 8);
    }
}
