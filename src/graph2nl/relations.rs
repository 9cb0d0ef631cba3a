//! The mapping table from geometry to words and symbols: distance, pitch and yaw
//! relations, each with its verbose word and its one-letter condensed symbol.
//!
//! | relation | rule on `d = p_v - p_u` | word | symbol |
//! |---|---|---|---|
//! | distance | `|d| > 5` | `distant` | `a` |
//! | | `> 4` | `far` | `b` |
//! | | `> 3` | `reachable` | `c` |
//! | | `> 2` | `near` | `d` |
//! | | `> 1` | `close` | `e` |
//! | | `> 0.5` | `closer` | `f` |
//! | | `> 0.1` | `next` | `g` |
//! | | otherwise | `in` | `h` |
//! | yaw | bearing in `[45, 135)` | `right` | `i` |
//! | | `[135, 225)` | `back` | `j` |
//! | | `[225, 315)` | `left` | `k` |
//! | | otherwise | `front` | `l` |
//! | pitch | `d.y >= 0` | `above` | `m` |
//! | | `d.y < 0` | `below` | `n` |
//!
//! The bearing is `atan2(d.x, d.z)` in degrees minus the agent's yaw, modulo 360
//! (see [`crate::scene::geometry`]). An edge is written `<distance> <pitch> <yaw>`:
//! `closer below left` or condensed `fnk`.
//!
//! ```
//! use roblm::graph2nl::relations::Relation;
//! use roblm::scene::geometry::Spatial;
//! let r = Relation::of(&Spatial { distance: 0.7, rise: -0.3, bearing: 270.0 });
//! assert_eq!(r.words(), "closer below left");
//! assert_eq!(r.symbols(), "fnk");
//! ```

use std::fmt;

use crate::scene::geometry::Spatial;

/// How far `v` is from `u`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Distance {
    /// More than 5 m.
    Distant,
    /// More than 4 m.
    Far,
    /// More than 3 m.
    Reachable,
    /// More than 2 m.
    Near,
    /// More than 1 m.
    Close,
    /// More than 0.5 m.
    Closer,
    /// More than 0.1 m.
    Next,
    /// At most 0.1 m.
    In,
}

impl Distance {
    /// All values, farthest first.
    pub const ALL: [Distance; 8] = [
        Distance::Distant,
        Distance::Far,
        Distance::Reachable,
        Distance::Near,
        Distance::Close,
        Distance::Closer,
        Distance::Next,
        Distance::In,
    ];

    /// The lower bounds (exclusive) in metres, in [`Distance::ALL`] order; `In` has none.
    pub const LOWER_BOUNDS: [f64; 7] = [5.0, 4.0, 3.0, 2.0, 1.0, 0.5, 0.1];

    /// The relation for a distance in metres.
    pub fn of(metres: f64) -> Distance {
        Distance::LOWER_BOUNDS
            .iter()
            .position(|&bound| metres > bound)
            .map_or(Distance::In, |i| Distance::ALL[i])
    }

    /// The verbose word.
    pub fn word(self) -> &'static str {
        [
            "distant",
            "far",
            "reachable",
            "near",
            "close",
            "closer",
            "next",
            "in",
        ][self as usize]
    }

    /// The condensed symbol.
    pub fn symbol(self) -> char {
        (b'a' + self as u8) as char
    }
}

/// Whether `v` is above or below `u`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Pitch {
    /// `d.y >= 0`.
    Above,
    /// `d.y < 0`.
    Below,
}

impl Pitch {
    /// Both values.
    pub const ALL: [Pitch; 2] = [Pitch::Above, Pitch::Below];

    /// The relation for a height difference in metres.
    pub fn of(rise: f64) -> Pitch {
        if rise >= 0.0 {
            Pitch::Above
        } else {
            Pitch::Below
        }
    }

    /// The verbose word.
    pub fn word(self) -> &'static str {
        ["above", "below"][self as usize]
    }

    /// The condensed symbol.
    pub fn symbol(self) -> char {
        (b'm' + self as u8) as char
    }
}

/// Where `v` lies from `u`, in the agent's heading frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Yaw {
    /// Bearing in `[45, 135)`.
    Right,
    /// Bearing in `[135, 225)`.
    Back,
    /// Bearing in `[225, 315)`.
    Left,
    /// Bearing in `[315, 360)` or `[0, 45)`.
    Front,
}

impl Yaw {
    /// All values.
    pub const ALL: [Yaw; 4] = [Yaw::Right, Yaw::Back, Yaw::Left, Yaw::Front];

    /// The relation for a bearing in degrees (any value; taken modulo 360).
    pub fn of(bearing: f64) -> Yaw {
        let b = bearing.rem_euclid(360.0);
        if (45.0..135.0).contains(&b) {
            Yaw::Right
        } else if (135.0..225.0).contains(&b) {
            Yaw::Back
        } else if (225.0..315.0).contains(&b) {
            Yaw::Left
        } else {
            Yaw::Front
        }
    }

    /// The verbose word.
    pub fn word(self) -> &'static str {
        ["right", "back", "left", "front"][self as usize]
    }

    /// The condensed symbol.
    pub fn symbol(self) -> char {
        (b'i' + self as u8) as char
    }
}

/// The three relations of one edge.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Relation {
    /// Distance.
    pub distance: Distance,
    /// Pitch.
    pub pitch: Pitch,
    /// Yaw.
    pub yaw: Yaw,
}

impl Relation {
    /// The relation of an edge's geometry.
    pub fn of(s: &Spatial) -> Relation {
        Relation {
            distance: Distance::of(s.distance),
            pitch: Pitch::of(s.rise),
            yaw: Yaw::of(s.bearing),
        }
    }

    /// `closer below left`.
    pub fn words(&self) -> String {
        let mut out = String::new();
        self.write_words(&mut out);
        out
    }

    /// `fnk`.
    pub fn symbols(&self) -> String {
        let mut out = String::new();
        self.write_symbols(&mut out);
        out
    }

    /// Appends `closer below left`.
    pub fn write_words(&self, out: &mut String) {
        out.push_str(self.distance.word());
        out.push(' ');
        out.push_str(self.pitch.word());
        out.push(' ');
        out.push_str(self.yaw.word());
    }

    /// Appends `fnk`.
    pub fn write_symbols(&self, out: &mut String) {
        out.push(self.distance.symbol());
        out.push(self.pitch.symbol());
        out.push(self.yaw.symbol());
    }
}

impl fmt::Display for Relation {
    /// The verbose form; `{:#}` gives the condensed one.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if f.alternate() {
            f.write_str(&self.symbols())
        } else {
            f.write_str(&self.words())
        }
    }
}

/// The 14 condensed symbols `a`..`n`, for registering as special tokens.
pub fn symbol_tokens() -> Vec<String> {
    (b'a'..=b'n').map(|c| (c as char).to_string()).collect()
}

/// The 64 condensed triples (`ami` .. `hnl`: 8 distances x 2 pitches x 4 yaws), in
/// distance, pitch, yaw order, for registering as special tokens.
pub fn triple_tokens() -> Vec<String> {
    let mut out = Vec::with_capacity(64);
    for distance in Distance::ALL {
        for pitch in Pitch::ALL {
            for yaw in Yaw::ALL {
                out.push(
                    Relation {
                        distance,
                        pitch,
                        yaw,
                    }
                    .symbols(),
                );
            }
        }
    }
    out
}

/// The 14 verbose words, in symbol order (`distant` .. `below`).
pub fn word_tokens() -> Vec<&'static str> {
    let mut out: Vec<&'static str> = Distance::ALL.iter().map(|d| d.word()).collect();
    out.extend(Yaw::ALL.iter().map(|y| y.word()));
    out.extend(Pitch::ALL.iter().map(|p| p.word()));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_edges_belong_to_the_nearer_band() {
        let cases = [
            (5.000_000_001, Distance::Distant),
            (5.0, Distance::Far),
            (4.0 + 1e-6, Distance::Far),
            (4.0, Distance::Reachable),
            (3.000_1, Distance::Reachable),
            (3.0, Distance::Near),
            (2.0 + 1e-9, Distance::Near),
            (2.0, Distance::Close),
            (1.0 + 1e-9, Distance::Close),
            (1.0, Distance::Closer),
            (0.500_000_1, Distance::Closer),
            (0.5, Distance::Next),
            (0.100_000_1, Distance::Next),
            (0.1, Distance::In),
            (0.0, Distance::In),
            (1e9, Distance::Distant),
        ];
        for (m, want) in cases {
            assert_eq!(Distance::of(m), want, "{m} m");
        }
        let words: Vec<_> = Distance::ALL
            .iter()
            .map(|d| (d.word(), d.symbol()))
            .collect();
        assert_eq!(
            words,
            vec![
                ("distant", 'a'),
                ("far", 'b'),
                ("reachable", 'c'),
                ("near", 'd'),
                ("close", 'e'),
                ("closer", 'f'),
                ("next", 'g'),
                ("in", 'h')
            ]
        );
    }

    #[test]
    fn yaw_edges_open_their_band() {
        let cases = [
            (0.0, Yaw::Front),
            (44.999_999, Yaw::Front),
            (45.0, Yaw::Right),
            (134.999_999, Yaw::Right),
            (135.0, Yaw::Back),
            (224.999_999, Yaw::Back),
            (225.0, Yaw::Left),
            (314.999_999, Yaw::Left),
            (315.0, Yaw::Front),
            (359.999_999, Yaw::Front),
            (360.0, Yaw::Front),
            (-45.0, Yaw::Front),
            (-90.0, Yaw::Left),
            (405.0, Yaw::Right),
        ];
        for (b, want) in cases {
            assert_eq!(Yaw::of(b), want, "{b} deg");
        }
        let symbols: Vec<_> = Yaw::ALL.iter().map(|y| (y.word(), y.symbol())).collect();
        assert_eq!(
            symbols,
            vec![("right", 'i'), ("back", 'j'), ("left", 'k'), ("front", 'l')]
        );
    }

    #[test]
    fn pitch_zero_is_above() {
        assert_eq!(Pitch::of(0.0), Pitch::Above);
        assert_eq!(Pitch::of(-0.0), Pitch::Above);
        assert_eq!(Pitch::of(1e-9), Pitch::Above);
        assert_eq!(Pitch::of(-1e-9), Pitch::Below);
        assert_eq!((Pitch::Above.symbol(), Pitch::Below.symbol()), ('m', 'n'));
        assert_eq!(
            (Pitch::Above.word(), Pitch::Below.word()),
            ("above", "below")
        );
    }

    #[test]
    fn relation_words_and_symbols() {
        let r = Relation::of(&Spatial {
            distance: 2.5,
            rise: -0.1,
            bearing: 180.0,
        });
        assert_eq!(r.to_string(), "near below back");
        assert_eq!(format!("{r:#}"), "dnj");
    }

    #[test]
    fn token_lists() {
        let symbols = symbol_tokens();
        assert_eq!(symbols.len(), 14);
        assert_eq!(symbols.concat(), "abcdefghijklmn");
        let triples = triple_tokens();
        assert_eq!(triples.len(), 64);
        assert_eq!(triples.first().map(String::as_str), Some("ami"));
        assert_eq!(triples.last().map(String::as_str), Some("hnl"));
        let mut unique = triples.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), 64);
        assert_eq!(word_tokens().len(), 14);
    }
}
