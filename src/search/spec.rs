//! FD-style search strings, parsed into the same typed [`SearchConfig`].
//!
//! Accepted: `astar(h)`, `eager_greedy([h, ...], preferred=[h, ...], boost=N)`,
//! `lazy_greedy(...)` (same options), `eager_wastar([h], w=N)`, `lazy_wastar([h], w=N,
//! preferred=[h])`, with heuristics `blind()`, `goalcount()`, `hmax()`, `add()`, `ff()`,
//! `lmcut()`, `lmcount()` (or FD's `landmark_sum(lm_factory=...)`; the factory is read
//! and ignored: landmarks come from [`landmarks`](super::heuristics::landmarks)), each
//! taking `cost_type=normal|one|plusone` (or FD's `transform=adapt_costs(one)`).
//! Engines also take `cost_type`, `reopen_closed` and `boost`. `lama-first` names
//! [`SearchConfig::lama_first`].
//!
//! ```
//! use roblm::search::SearchConfig;
//! let c = SearchConfig::parse("lazy_greedy([ff()], preferred=[ff()])").unwrap();
//! assert_eq!(c.preferred.len(), 1);
//! assert!(SearchConfig::parse("astar(lmcut())").is_ok());
//! assert!(SearchConfig::parse("astar(nope())").is_err());
//! ```

use super::engine::{ConfigError, SearchConfig};
use super::heuristics::{CostType, HeuristicKind, HeuristicSpec};

#[derive(Debug, Clone)]
enum Value {
    Call(String, Vec<(Option<String>, Value)>, usize),
    List(Vec<Value>, usize),
    Number(f64, usize),
    Ident(String, usize),
}

impl Value {
    fn pos(&self) -> usize {
        match self {
            Value::Call(_, _, p) | Value::List(_, p) | Value::Number(_, p) | Value::Ident(_, p) => {
                *p
            }
        }
    }
}

struct Parser<'s> {
    s: &'s [u8],
    i: usize,
}

fn err(position: usize, message: impl Into<String>) -> ConfigError {
    ConfigError::Spec {
        position,
        message: message.into(),
    }
}

impl<'s> Parser<'s> {
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }
    fn eat(&mut self, c: u8) -> bool {
        self.ws();
        if self.s.get(self.i) == Some(&c) {
            self.i += 1;
            true
        } else {
            false
        }
    }
    fn ident(&mut self) -> Option<String> {
        self.ws();
        let start = self.i;
        while self.i < self.s.len()
            && (self.s[self.i].is_ascii_alphanumeric()
                || matches!(self.s[self.i], b'_' | b'-' | b'.'))
        {
            self.i += 1;
        }
        (self.i > start).then(|| String::from_utf8_lossy(&self.s[start..self.i]).to_lowercase())
    }
    fn value(&mut self) -> Result<Value, ConfigError> {
        self.ws();
        let pos = self.i;
        if self.eat(b'[') {
            let mut items = Vec::new();
            if !self.eat(b']') {
                loop {
                    items.push(self.value()?);
                    if self.eat(b']') {
                        break;
                    }
                    if !self.eat(b',') {
                        return Err(err(self.i, "expected `,` or `]`"));
                    }
                }
            }
            return Ok(Value::List(items, pos));
        }
        let Some(word) = self.ident() else {
            return Err(err(pos, "expected a name, a number or a list"));
        };
        if let Ok(x) = word.parse::<f64>() {
            return Ok(Value::Number(x, pos));
        }
        if !self.eat(b'(') {
            return Ok(Value::Ident(word, pos));
        }
        let mut args = Vec::new();
        if !self.eat(b')') {
            loop {
                self.ws();
                let save = self.i;
                let key = match self.ident() {
                    Some(k) if self.eat(b'=') => Some(k),
                    _ => {
                        self.i = save;
                        None
                    }
                };
                args.push((key, self.value()?));
                if self.eat(b')') {
                    break;
                }
                if !self.eat(b',') {
                    return Err(err(self.i, "expected `,` or `)`"));
                }
            }
        }
        Ok(Value::Call(word, args, pos))
    }
}

fn cost_type(v: &Value) -> Result<CostType, ConfigError> {
    match v {
        Value::Ident(s, p) | Value::Call(s, _, p)
            if s == "adapt_costs" || s == "one" || s == "normal" || s == "plusone" =>
        {
            let name = match v {
                Value::Call(_, args, _) if s == "adapt_costs" => match args.first() {
                    Some((_, Value::Ident(x, _))) => x.clone(),
                    _ => return Err(err(*p, "adapt_costs needs one|normal|plusone")),
                },
                _ => s.clone(),
            };
            match name.as_str() {
                "one" => Ok(CostType::One),
                "normal" => Ok(CostType::Normal),
                "plusone" => Ok(CostType::PlusOne),
                _ => Err(err(*p, format!("unknown cost type `{name}`"))),
            }
        }
        Value::Call(s, _, p) if s == "no_transform" => {
            let _ = p;
            Ok(CostType::Normal)
        }
        other => Err(err(
            other.pos(),
            "expected a cost type (normal, one, plusone)",
        )),
    }
}

fn heuristic(v: &Value) -> Result<HeuristicSpec, ConfigError> {
    let (name, args, pos) = match v {
        Value::Call(n, a, p) => (n.as_str(), a.as_slice(), *p),
        Value::Ident(n, p) => (n.as_str(), &[][..], *p),
        other => return Err(err(other.pos(), "expected a heuristic such as ff()")),
    };
    let kind = match name {
        "blind" => HeuristicKind::Blind,
        "goalcount" | "goal_count" => HeuristicKind::GoalCount,
        "hmax" => HeuristicKind::HMax,
        "add" | "hadd" => HeuristicKind::HAdd,
        "ff" => HeuristicKind::Ff,
        "lmcut" => HeuristicKind::LmCut,
        "lmcount" | "landmark_sum" => HeuristicKind::LmCount,
        _ => return Err(err(pos, format!("unknown heuristic `{name}`"))),
    };
    let mut spec = HeuristicSpec::new(kind);
    for (k, v) in args {
        let landmarks = kind == HeuristicKind::LmCount;
        match k.as_deref() {
            Some("cost_type") | Some("transform") => spec.cost_type = cost_type(v)?,
            // FD's landmark factories and `pref` name how its landmarks are found and
            // whether they prefer operators; here landmarks always come from the
            // relaxation (see `heuristics::landmarks`) and `preferred=[...]` decides.
            None | Some("lm_factory") if landmarks && landmark_factory(v) => {}
            Some("pref") if landmarks => {
                boolean(v)?;
            }
            Some(other) => return Err(err(v.pos(), format!("unknown option `{other}` of {name}"))),
            None => return Err(err(v.pos(), format!("{name} takes only named options"))),
        }
    }
    Ok(spec)
}

/// An FD landmark factory (`lm_rhw()`, `lm_zg()`, `lm_reasonable_orders_hps(...)`...).
fn landmark_factory(v: &Value) -> bool {
    matches!(v, Value::Call(n, _, _) | Value::Ident(n, _) if n.starts_with("lm_"))
}

fn heuristics(v: &Value) -> Result<Vec<HeuristicSpec>, ConfigError> {
    match v {
        Value::List(items, _) => items.iter().map(heuristic).collect(),
        other => Ok(vec![heuristic(other)?]),
    }
}

fn number(v: &Value) -> Result<u64, ConfigError> {
    match v {
        Value::Number(x, _) if *x >= 0.0 && x.fract() == 0.0 => Ok(*x as u64),
        other => Err(err(other.pos(), "expected a non-negative integer")),
    }
}

fn boolean(v: &Value) -> Result<bool, ConfigError> {
    match v {
        Value::Ident(s, _) if s == "true" => Ok(true),
        Value::Ident(s, _) if s == "false" => Ok(false),
        other => Err(err(other.pos(), "expected true or false")),
    }
}

impl SearchConfig {
    /// Parses an FD-style search string (see [the module docs](self)).
    pub fn parse(text: &str) -> Result<SearchConfig, ConfigError> {
        let t = text.trim();
        if t.eq_ignore_ascii_case("lama-first") || t.eq_ignore_ascii_case("lama_first") {
            return Ok(SearchConfig::lama_first());
        }
        let mut p = Parser {
            s: t.as_bytes(),
            i: 0,
        };
        let v = p.value()?;
        p.ws();
        if p.i != t.len() {
            return Err(err(p.i, "unexpected text after the search"));
        }
        let Value::Call(name, args, pos) = &v else {
            return Err(err(
                v.pos(),
                "expected a search such as lazy_greedy([ff()])",
            ));
        };
        let positional: Vec<&Value> = args
            .iter()
            .filter(|(k, _)| k.is_none())
            .map(|(_, v)| v)
            .collect();
        let first = positional
            .first()
            .ok_or_else(|| err(*pos, format!("{name} needs its evaluators")))?;
        let evals = heuristics(first)?;
        if positional.len() > 1 {
            return Err(err(
                positional[1].pos(),
                "only one positional argument is accepted",
            ));
        }
        let single = |evals: &Vec<HeuristicSpec>| -> Result<HeuristicSpec, ConfigError> {
            match evals.as_slice() {
                [h] => Ok(*h),
                _ => Err(err(
                    first.pos(),
                    format!("{name} takes exactly one evaluator"),
                )),
            }
        };
        let mut config = match name.as_str() {
            "astar" => SearchConfig::astar(single(&evals)?),
            "eager_greedy" => SearchConfig {
                evaluators: evals.clone(),
                ..SearchConfig::eager_greedy(evals[0])
            },
            "lazy_greedy" => SearchConfig {
                evaluators: evals.clone(),
                ..SearchConfig::lazy_greedy(evals[0])
            },
            "eager_wastar" => SearchConfig::eager_wastar(single(&evals)?, 1),
            "lazy_wastar" => SearchConfig::lazy_wastar(single(&evals)?, 1),
            "eager" | "lazy" => {
                return Err(err(*pos, format!("`{name}` with an explicit open list is not supported; use eager_greedy, lazy_greedy, eager_wastar, lazy_wastar or astar")));
            }
            _ => return Err(err(*pos, format!("unknown search `{name}`"))),
        };
        if name.ends_with("wastar") {
            config.h_weight = 1;
        }
        for (k, v) in args {
            let Some(k) = k else { continue };
            match k.as_str() {
                "preferred" => {
                    for h in heuristics(v)? {
                        config = config.with_preferred(h);
                    }
                }
                "w" if name.ends_with("wastar") => config.h_weight = number(v)?,
                "boost" => config.boost = number(v)?,
                "reopen_closed" => config.reopen_closed = boolean(v)?,
                "cost_type" => config.cost_type = cost_type(v)?,
                "mpd"
                | "verbosity"
                | "bound"
                | "max_time"
                | "pruning"
                | "randomize_successors"
                | "preferred_successors_first" => {
                    log::warn!("search option `{k}` is ignored");
                }
                _ => return Err(err(v.pos(), format!("unknown option `{k}` of {name}"))),
            }
        }
        if name.ends_with("wastar") && !args.iter().any(|(k, _)| k.as_deref() == Some("w")) {
            config.h_weight = 1;
        }
        Ok(config)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn landmark_strings_parse_as_the_named_configurations() {
        let one = "transform=adapt_costs(one)";
        let text = format!(
            "lazy_greedy([ff({one}), add({one}), lmcount({one})], preferred=[ff({one}), add({one})], boost=1000)"
        );
        assert_eq!(
            SearchConfig::parse(&text).unwrap(),
            SearchConfig::ff_add_landmarks()
        );
        assert_eq!(
            SearchConfig::parse("lama-first").unwrap(),
            SearchConfig::lama_first()
        );
        // Fast Downward's own spelling of the landmark count.
        let fd = SearchConfig::parse(
            "lazy_greedy([landmark_sum(lm_factory=lm_reasonable_orders_hps(lm_rhw()), \
             transform=adapt_costs(one), pref=false)])",
        )
        .unwrap();
        assert_eq!(
            fd.evaluators,
            [HeuristicSpec::new(HeuristicKind::LmCount).cost_type(CostType::One)]
        );
        // A factory is only read for the landmark count.
        assert!(SearchConfig::parse("lazy_greedy([ff(lm_rhw())])").is_err());
        assert!(SearchConfig::parse("lazy_greedy([lmcount(pref=maybe)])").is_err());
    }
}
