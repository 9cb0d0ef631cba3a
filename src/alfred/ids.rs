//! ALFRED's identifiers: object ids (`Sink|+00.00|+00.89|-01.44|SinkBasin`), interaction
//! locations (`loc|-11|5|1|45`), and their spelling as PDDL names.
//!
//! ```
//! use roblm::alfred::ids::{ObjectId, GridPose, pddl_name, alfred_name};
//! let id = ObjectId::parse("Sink|+00.00|+00.89|-01.44|SinkBasin").unwrap();
//! assert_eq!(id.type_name, "SinkBasin");
//! assert_eq!(id.position, [0.0, 0.89, -1.44]);
//! let loc = GridPose::parse("loc|-11|5|1|45").unwrap();
//! assert_eq!((loc.x, loc.z, loc.rotation, loc.horizon), (-11, 5, 1, 45));
//! assert_eq!(loc.metres(), (-2.75, 1.25));
//! let name = pddl_name("Apple|+00.25|-01.00|+02.50");
//! assert_eq!(alfred_name(&name), "Apple|+00.25|-01.00|+02.50");
//! ```

/// An AI2-THOR object id: the type, the position (metres) and, for sub-objects and
/// slices, the part after the position.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectId {
    /// The whole id.
    pub id: String,
    /// The type the id stands for: the sub-object's for `Sink|...|SinkBasin`, the
    /// whole object's for slices (`Potato|...|PotatoSliced_7` is a `Potato`).
    pub type_name: String,
    /// (x, y, z) in metres.
    pub position: [f64; 3],
    /// The suffix after the position (`SinkBasin`, `PotatoSliced_7`), if any.
    pub part: Option<String>,
}

impl ObjectId {
    /// Parses an id; `None` when it is not `Type|x|y|z[|part]` with coordinates within
    /// [`MAX_COORDINATE`](super::dataset::MAX_COORDINATE) metres.
    pub fn parse(id: &str) -> Option<Self> {
        let mut it = id.split('|');
        let base = it.next()?.to_string();
        let mut p = [0.0f64; 3];
        for v in &mut p {
            let x: f64 = it.next()?.parse().ok()?;
            // `inf`, `NaN` and `1e308` parse as numbers, but no room has them.
            if !(x.is_finite() && x.abs() <= super::dataset::MAX_COORDINATE) {
                return None;
            }
            *v = x;
        }
        let part = it.next().map(str::to_string);
        if it.next().is_some() || base.is_empty() {
            return None;
        }
        let type_name = match &part {
            Some(s) if s.contains("Sliced") || s.contains("Cracked") => base.clone(),
            Some(s) => s.clone(),
            None => base.clone(),
        };
        Some(ObjectId {
            id: id.to_string(),
            type_name,
            position: p,
            part,
        })
    }

    /// The id AI2-THOR gives an object of `type_name` at `position` (two decimals, signed).
    pub fn format(type_name: &str, position: [f64; 3]) -> String {
        let f = |v: f64| {
            let v = (v * 100.0).round() / 100.0;
            let v = if v == 0.0 { 0.0 } else { v };
            format!("{v:+06.2}")
        };
        format!(
            "{}|{}|{}|{}",
            type_name,
            f(position[0]),
            f(position[1]),
            f(position[2])
        )
    }
}

/// An interaction pose on the 0.25 m grid: `loc|x|z|rotation|horizon`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GridPose {
    /// x in grid steps.
    pub x: i32,
    /// z in grid steps.
    pub z: i32,
    /// Heading in quarter turns (0..4; 1 = 90 degrees).
    pub rotation: i32,
    /// Camera pitch in degrees.
    pub horizon: i32,
}

/// Metres per grid step.
pub const GRID_STEP: f64 = 0.25;

impl GridPose {
    /// Parses `loc|x|z|rotation|horizon`.
    pub fn parse(text: &str) -> Option<Self> {
        let mut it = text.split('|');
        if it.next()? != "loc" {
            return None;
        }
        let mut v = [0i32; 4];
        for x in &mut v {
            *x = it.next()?.trim().parse().ok()?;
        }
        if it.next().is_some() {
            return None;
        }
        Some(GridPose {
            x: v[0],
            z: v[1],
            rotation: v[2].rem_euclid(4),
            horizon: v[3],
        })
    }

    /// The pose nearest to a metric pose (x, z in metres, rotation and horizon in degrees).
    pub fn from_metres(x: f64, z: f64, rotation_deg: f64, horizon_deg: f64) -> Self {
        GridPose {
            x: (x / GRID_STEP).round() as i32,
            z: (z / GRID_STEP).round() as i32,
            rotation: ((rotation_deg / 90.0).round() as i32).rem_euclid(4),
            horizon: horizon_deg.round() as i32,
        }
    }

    /// (x, z) in metres.
    pub fn metres(&self) -> (f64, f64) {
        (self.x as f64 * GRID_STEP, self.z as f64 * GRID_STEP)
    }

    /// Heading in degrees.
    pub fn rotation_deg(&self) -> f64 {
        self.rotation as f64 * 90.0
    }

    /// `loc|x|z|rotation|horizon`.
    pub fn alfred(&self) -> String {
        format!(
            "loc|{}|{}|{}|{}",
            self.x, self.z, self.rotation, self.horizon
        )
    }
}

/// An ALFRED id spelled as a PDDL name, the way ALFRED's own problems do:
/// `|` `_bar_`, `+` `_plus_`, `-` `_minus_`, `.` `_dot_`, `,` `_comma_`.
pub fn pddl_name(id: &str) -> String {
    let mut out = String::with_capacity(id.len() * 2);
    for c in id.chars() {
        match c {
            '|' => out.push_str("_bar_"),
            '+' => out.push_str("_plus_"),
            '-' => out.push_str("_minus_"),
            '.' => out.push_str("_dot_"),
            ',' => out.push_str("_comma_"),
            c if c.is_ascii_alphanumeric() || c == '_' => out.push(c),
            c => out.push_str(&format!("_u{:x}_", c as u32)),
        }
    }
    out
}

/// The inverse of [`pddl_name`] (case-insensitive on the escapes).
pub fn alfred_name(name: &str) -> String {
    const ESCAPES: [(&str, char); 5] = [
        ("_bar_", '|'),
        ("_plus_", '+'),
        ("_minus_", '-'),
        ("_dot_", '.'),
        ("_comma_", ','),
    ];
    let mut out = String::with_capacity(name.len());
    let mut rest = name;
    'outer: while !rest.is_empty() {
        for (esc, c) in ESCAPES {
            if rest.len() >= esc.len()
                && rest.is_char_boundary(esc.len())
                && rest[..esc.len()].eq_ignore_ascii_case(esc)
            {
                out.push(c);
                rest = &rest[esc.len()..];
                continue 'outer;
            }
        }
        let mut chars = rest.chars();
        if let Some(c) = chars.next() {
            out.push(c);
        }
        rest = chars.as_str();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_ids_like_ai2thor() {
        assert_eq!(
            ObjectId::format("AlarmClock", [-1.35281, 1.2357, -0.649]),
            "AlarmClock|-01.35|+01.24|-00.65"
        );
        assert_eq!(
            ObjectId::format("Box", [-0.001, 0.0, 12.5]),
            "Box|+00.00|+00.00|+12.50"
        );
    }

    #[test]
    fn slices_keep_the_whole_type() {
        let id = ObjectId::parse("Potato|-04.17|+00.96|+02.53|PotatoSliced_7").unwrap();
        assert_eq!(id.type_name, "Potato");
        assert_eq!(id.part.as_deref(), Some("PotatoSliced_7"));
        assert!(ObjectId::parse("Potato|x|1|2").is_none());
        assert!(ObjectId::parse("Potato|1|2").is_none());
    }

    #[test]
    fn locations_round_trip() {
        let l = GridPose::parse("loc|-3|7|3|60").unwrap();
        assert_eq!(l.alfred(), "loc|-3|7|3|60");
        assert_eq!(GridPose::from_metres(-0.75, 1.75, 270.0, 60.0), l);
        assert!(GridPose::parse("loc|1|2|3").is_none());
        assert_eq!(alfred_name(&pddl_name("loc|-3|7|3|60")), "loc|-3|7|3|60");
        assert_eq!(
            pddl_name("loc|-3|7|3|60"),
            "loc_bar__minus_3_bar_7_bar_3_bar_60"
        );
    }
}
