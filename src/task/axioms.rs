//! Derived predicates: stratification of the rules into layers.
//!
//! A derived predicate that depends negatively on another must be computed after it, so
//! each gets a stratum: at least that of every predicate its bodies use positively, and
//! above that of every one they use negatively. Rules are then evaluated layer by layer
//! to a fixpoint ([`Task::evaluate_axioms`](super::Task::evaluate_axioms)), which gives
//! the standard semantics of stratified negation.

use super::normalize::{LFormula, Normalized, PredKind};
use super::Error;

fn body_atoms(f: &LFormula, out: &mut Vec<(u32, bool)>) {
    match f {
        LFormula::Atom { pred, positive, .. } => out.push((*pred, *positive)),
        LFormula::And(fs) | LFormula::Or(fs) => fs.iter().for_each(|g| body_atoms(g, out)),
        LFormula::Exists(_, g) | LFormula::Forall(_, g) => body_atoms(g, out),
        LFormula::True | LFormula::False | LFormula::Eq { .. } => {}
    }
}

/// The stratum of every predicate (0 for non-derived ones).
pub(crate) fn stratify(norm: &Normalized) -> Result<Vec<u32>, Error> {
    let preds = &norm.symbols.predicates;
    let mut stratum = vec![0u32; preds.len()];
    let mut edges: Vec<(u32, u32, bool)> = Vec::new();
    for a in &norm.axioms {
        let mut atoms = Vec::new();
        body_atoms(&a.body, &mut atoms);
        for (q, positive) in atoms {
            if preds[q as usize].kind == PredKind::Derived {
                edges.push((a.pred, q, positive));
            }
        }
    }
    let limit = preds.len() as u32 + 1;
    loop {
        let mut changed = false;
        for &(p, q, positive) in &edges {
            let need = stratum[q as usize] + u32::from(!positive);
            if stratum[p as usize] < need {
                stratum[p as usize] = need;
                changed = true;
                if need > limit {
                    return Err(Error::Unsupported(format!(
                        "derived predicate `{}` depends negatively on itself (not stratifiable)",
                        preds[p as usize].name
                    )));
                }
            }
        }
        if !changed {
            break;
        }
    }
    Ok(stratum)
}
