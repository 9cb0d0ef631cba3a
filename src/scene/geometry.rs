//! Geometry between scene nodes (nalgebra): the displacement from one node to another,
//! its length, its height difference and its bearing in the agent's heading frame.
//!
//! AI2-THOR axes: y is up; a heading of 0 degrees faces +z and 90 faces +x, so the
//! bearing of a displacement `d` is `atan2(d.x, d.z)`.
//!
//! Values are snapped to a nanometre / nano-degree grid so that positions that differ
//! by floating-point noise (`0.3 - 0.2`) land on the same side of a threshold, and the
//! text built from them is stable.
//!
//! ```
//! use nalgebra::Point3;
//! use roblm::scene::geometry::Spatial;
//! let s = Spatial::between(&Point3::new(0.0, 1.0, 0.0), &Point3::new(1.0, 0.5, 0.0), 0.0);
//! assert_eq!(s.bearing, 90.0); // +x is to the right of an agent facing +z
//! assert!(s.rise < 0.0);
//! ```

use nalgebra::{Point3, Vector3};

/// The resolution values are snapped to.
const GRID: f64 = 1e9;

/// Rounds to the snapping grid (and turns `-0.0` into `0.0`).
pub fn snap(x: f64) -> f64 {
    let v = (x * GRID).round() / GRID;
    if v == 0.0 {
        0.0
    } else {
        v
    }
}

/// Bearing of `d` in degrees in `[0, 360)`, relative to a heading of `yaw` degrees.
pub fn relative_bearing(d: &Vector3<f64>, yaw: f64) -> f64 {
    let absolute = d.x.atan2(d.z).to_degrees();
    let b = snap((absolute - yaw).rem_euclid(360.0));
    if b >= 360.0 {
        0.0
    } else {
        b
    }
}

/// The spatial relation of an edge `u -> v`, measured in the agent's heading frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spatial {
    /// `|p_v - p_u|` in metres (snapped).
    pub distance: f64,
    /// `(p_v - p_u).y` in metres (snapped): the height of `v` above `u`.
    pub rise: f64,
    /// Bearing of `p_v - p_u` in degrees in `[0, 360)` relative to the agent's heading.
    pub bearing: f64,
}

impl Spatial {
    /// The relation from `from` to `to` for an agent heading `agent_yaw` degrees.
    pub fn between(from: &Point3<f64>, to: &Point3<f64>, agent_yaw: f64) -> Spatial {
        Spatial::of_displacement(&(to - from), agent_yaw)
    }

    /// The relation of a displacement `d` for an agent heading `agent_yaw` degrees.
    pub fn of_displacement(d: &Vector3<f64>, agent_yaw: f64) -> Spatial {
        Spatial {
            distance: snap(d.norm()),
            rise: snap(d.y),
            bearing: relative_bearing(d, agent_yaw),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bearings_follow_ai2thor_axes() {
        let at = |x: f64, z: f64, yaw: f64| relative_bearing(&Vector3::new(x, 0.0, z), yaw);
        assert_eq!(at(0.0, 1.0, 0.0), 0.0);
        assert_eq!(at(1.0, 0.0, 0.0), 90.0);
        assert_eq!(at(0.0, -1.0, 0.0), 180.0);
        assert_eq!(at(-1.0, 0.0, 0.0), 270.0);
        assert_eq!(at(1.0, 1.0, 0.0), 45.0);
        // The agent's heading rotates the frame.
        assert_eq!(at(1.0, 0.0, 90.0), 0.0);
        assert_eq!(at(0.0, 1.0, 90.0), 270.0);
        assert_eq!(at(0.0, 1.0, -90.0), 90.0);
        assert_eq!(at(0.0, 1.0, 720.0), 0.0);
    }

    #[test]
    fn noise_snaps_onto_the_grid() {
        let s = Spatial::between(
            &Point3::new(0.2, 0.0, 0.0),
            &Point3::new(0.3, 0.0, 0.0),
            0.0,
        );
        assert_eq!(s.distance, 0.1);
        assert_eq!(snap(-1e-12), 0.0);
        assert!(snap(-1e-12).is_sign_positive());
        // Just below a full turn wraps to 0.
        assert_eq!(relative_bearing(&Vector3::new(-1e-12, 0.0, 1.0), 0.0), 0.0);
    }
}
