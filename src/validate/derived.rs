//! Derived predicates (`:derived`): stratification and the fixpoint that closes a state.
//!
//! Rules are grouped into strata so that a predicate used under negation is complete
//! before any rule reading it runs; within a stratum the rules run to a fixpoint (the
//! least one, as the bodies are monotone in that stratum's predicates).

use super::condition::{solve_stages, Cond, QVar};
use super::state::{Fact, State};

/// One rule `(:derived (head ?params) body)`; the parameters occupy slots `0..params.len()`.
#[derive(Debug, Clone)]
pub(crate) struct Rule {
    pub head: u32,
    pub params: Vec<QVar>,
    pub body: Cond,
    /// The conjuncts of `body` by the last parameter they read (see `stage`).
    pub stages: Vec<Vec<std::sync::Arc<Cond>>>,
    /// Environment size (parameters plus quantified variables).
    pub slots: usize,
}

/// All rules, in evaluation order.
#[derive(Debug, Clone, Default)]
pub(crate) struct Axioms {
    rules: Vec<Rule>,
    /// Rule indices per stratum, lowest first.
    strata: Vec<Vec<usize>>,
}

impl Axioms {
    /// Stratifies `rules`. `derived[p]` tells which predicates are derived. On failure
    /// returns a predicate that depends negatively on itself.
    pub fn new(rules: Vec<Rule>, derived: &[bool]) -> Result<Axioms, u32> {
        let n = derived.len();
        let mut level = vec![0usize; n];
        // Dependencies (head, body predicate, negative?) on derived predicates only.
        let mut deps = Vec::new();
        for r in &rules {
            r.body.visit_atoms(true, &mut |p, positive| {
                if derived[p as usize] {
                    deps.push((r.head as usize, p as usize, !positive));
                }
            });
        }
        let bound = derived.iter().filter(|d| **d).count();
        loop {
            let mut changed = false;
            for &(head, body, negative) in &deps {
                let need = level[body] + usize::from(negative);
                if level[head] < need {
                    level[head] = need;
                    changed = true;
                    if need > bound {
                        return Err(head as u32);
                    }
                }
            }
            if !changed {
                break;
            }
        }
        let top = rules.iter().map(|r| level[r.head as usize]).max();
        let mut strata = vec![Vec::new(); top.map_or(0, |t| t + 1)];
        for (i, r) in rules.iter().enumerate() {
            strata[level[r.head as usize]].push(i);
        }
        Ok(Axioms { rules, strata })
    }

    /// True when there are no rules.
    pub fn is_empty(&self) -> bool {
        self.rules.is_empty()
    }

    /// Recomputes `state.derived` from its basic atoms.
    pub fn close(&self, state: &mut State) {
        state.derived.clear();
        if self.rules.is_empty() {
            return;
        }
        for stratum in &self.strata {
            loop {
                let mut new = Vec::new();
                for &ri in stratum {
                    let rule = &self.rules[ri];
                    let mut env = vec![0u32; rule.slots.max(1)];
                    let st: &State = state;
                    let n = rule.params.len();
                    let mut key = vec![rule.head; n + 1];
                    solve_stages(
                        0,
                        &rule.params,
                        &rule.stages,
                        0,
                        true,
                        st,
                        &mut env,
                        &mut |env| {
                            key[1..].copy_from_slice(&env[..n]);
                            if !st.derived.contains(&key[..]) {
                                new.push(Fact::from_key(&key));
                            }
                            false
                        },
                    );
                }
                let before = state.derived.len();
                state.derived.extend(new);
                if state.derived.len() == before {
                    break;
                }
            }
        }
    }
}
