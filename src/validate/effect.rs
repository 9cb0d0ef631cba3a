//! Compiled effects and numeric expressions, and their evaluation in the pre-state.
//!
//! Every condition of an effect (`when`, the objects of a `forall`) and every numeric
//! right-hand side is evaluated in the state before the action; the collected deletes are
//! applied before the adds, so an atom both deleted and added ends up true.

use std::collections::HashMap;

use super::condition::{find_binding, with_key, Arg, Cond, QVar, Symbols};
use super::state::{Fact, State};
use crate::pddl::ast::{AssignOp, BinaryOp};

/// A numeric expression over slots.
#[derive(Debug, Clone)]
pub(crate) enum Expr {
    Number(f64),
    Fluent(u32, Vec<Arg>),
    Binary(BinaryOp, Box<Expr>, Box<Expr>),
    Negate(Box<Expr>),
}

/// An effect over slots.
#[derive(Debug, Clone)]
pub(crate) enum Eff {
    Add(u32, Vec<Arg>),
    Delete(u32, Vec<Arg>),
    And(Vec<Eff>),
    Forall {
        base: usize,
        vars: Vec<QVar>,
        body: Box<Eff>,
    },
    When(Cond, Box<Eff>),
    Assign(AssignOp, u32, Vec<Arg>, Expr),
}

impl Eff {
    /// An upper bound on the cases one application visits (see [`Cond::cases`]).
    pub fn cases(&self) -> f64 {
        match self {
            Eff::Add(..) | Eff::Delete(..) | Eff::Assign(..) => 1.0,
            Eff::And(es) => es.iter().map(Eff::cases).sum(),
            Eff::Forall { vars, body, .. } => {
                let bindings: f64 = vars.iter().map(|v| v.domain.len() as f64).product();
                (bindings * (1.0 + body.cases())).min(f64::MAX)
            }
            Eff::When(c, e) => c.cases() + e.cases(),
        }
    }
}

/// The changes one action makes, gathered before any is applied.
#[derive(Debug, Default)]
pub(crate) struct Changes {
    pub adds: Vec<Fact>,
    pub deletes: Vec<Fact>,
    /// Ground fluent, signed change.
    pub numeric: Vec<(Fact, f64)>,
}

/// A fluent read without a value; carries its ground text.
#[derive(Debug)]
pub(crate) struct Undefined(pub String);

/// What effects and expressions read besides the state: the values of the functions no
/// effect changes, and the names to print an undefined fluent with.
pub(crate) struct Fluents<'w> {
    /// Whether some effect changes each function (its values then live in the state).
    pub dynamic: &'w [bool],
    /// Values of the other functions, from the problem's init.
    pub statics: &'w HashMap<Fact, f64>,
    /// Names of functions and objects.
    pub syms: &'w Symbols,
}

impl Fluents<'_> {
    /// The value of the ground fluent `key` (function id, then argument objects) in
    /// `state`; a 0-ary function without a value reads 0.
    pub(crate) fn value(&self, state: &State, key: &[u32]) -> Option<f64> {
        let f = key[0] as usize;
        let value = if self.dynamic[f] {
            state.fluents.get(key)
        } else {
            self.statics.get(key)
        };
        match value {
            Some(v) => Some(*v),
            None if key.len() == 1 => Some(0.0),
            None => None,
        }
    }

    /// The value of a numeric expression in `state`.
    pub(crate) fn eval_expr(
        &self,
        expr: &Expr,
        state: &State,
        env: &[u32],
    ) -> Result<f64, Undefined> {
        Ok(match expr {
            Expr::Number(x) => *x,
            Expr::Fluent(f, args) => with_key(*f, args, env, |key| self.value(state, key))
                .ok_or_else(|| Undefined(self.print_fluent(*f, args, env)))?,
            Expr::Binary(op, a, b) => {
                let (a, b) = (
                    self.eval_expr(a, state, env)?,
                    self.eval_expr(b, state, env)?,
                );
                match op {
                    BinaryOp::Add => a + b,
                    BinaryOp::Sub => a - b,
                    BinaryOp::Mul => a * b,
                    BinaryOp::Div => a / b,
                }
            }
            Expr::Negate(a) => -self.eval_expr(a, state, env)?,
        })
    }

    fn print_fluent(&self, f: u32, args: &[Arg], env: &[u32]) -> String {
        let mut s = format!("({}", self.syms.functions[f as usize]);
        for a in args {
            s.push(' ');
            s.push_str(&a.print(env, env.len(), self.syms));
        }
        s.push(')');
        s
    }

    /// Gathers the changes of `eff` in the pre-state `state`.
    pub(crate) fn collect_effects(
        &self,
        eff: &Eff,
        state: &State,
        env: &mut [u32],
        out: &mut Changes,
    ) -> Result<(), Undefined> {
        match eff {
            Eff::Add(p, args) => out.adds.push(with_key(*p, args, env, Fact::from_key)),
            Eff::Delete(p, args) => out.deletes.push(with_key(*p, args, env, Fact::from_key)),
            Eff::And(es) => {
                for e in es {
                    self.collect_effects(e, state, env, out)?;
                }
            }
            Eff::Forall { base, vars, body } => {
                let mut failure = None;
                find_binding(*base, vars, env, &mut |env| match self
                    .collect_effects(body, state, env, out)
                {
                    Ok(()) => false,
                    Err(e) => {
                        failure = Some(e);
                        true
                    }
                });
                if let Some(e) = failure {
                    return Err(e);
                }
            }
            Eff::When(cond, body) => {
                if cond.holds(state, env) {
                    self.collect_effects(body, state, env, out)?;
                }
            }
            Eff::Assign(op, f, args, expr) => {
                let delta = self.eval_expr(expr, state, env)?;
                let key = with_key(*f, args, env, Fact::from_key);
                if self.value(state, key.key()).is_none() {
                    return Err(Undefined(self.print_fluent(*f, args, env)));
                }
                let signed = match op {
                    AssignOp::Increase => delta,
                    AssignOp::Decrease => -delta,
                };
                out.numeric.push((key, signed));
            }
        }
        Ok(())
    }
}
