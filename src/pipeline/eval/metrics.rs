//! The paper's metrics as pure functions: language-model accuracy against the expert
//! plan, and success rates.
//!
//! - *Action accuracy*: the predicted plan has the expert's number of steps and the same
//!   action at each step.
//! - *Argument accuracy*: the predicted plan's arguments, in order, are the expert's
//!   (same count, same names).
//! - *Full-plan accuracy*: both, i.e. the plans are identical.
//! - *Per-action accuracy* (the paper's Table 3): for each action type, the share of the
//!   expert's steps of that type that the prediction has at the same position with the
//!   same arguments.
//! - *Zip-style* accuracies ([`compare_plans_zip`]): the paper's reference code compares
//!   the two plans step by step only as far as the shorter one goes, so a prediction that
//!   stops early, or runs on, but agrees on the common prefix counts as right. The
//!   length-strict figures above are the ones this crate reports as accuracy; the zip
//!   figures are kept beside them to compare with the paper.
//!
//! ```
//! use roblm::pipeline::eval::metrics::compare_plans;
//! use roblm::household::HouseholdAction::*;
//! use roblm::subgoal::Subgoal;
//! let expert = [Subgoal::new(GotoLocation, &["sink"]), Subgoal::new(PickupObject, &["soapbar"])];
//! let guess = [Subgoal::new(GotoLocation, &["sink"]), Subgoal::new(PickupObject, &["cloth"])];
//! let m = compare_plans(&guess, &expert);
//! assert!(m.actions && !m.arguments && !m.full());
//! ```

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::subgoal::Subgoal;

/// How a predicted plan compares with the expert's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct PlanMatch {
    /// Same number of steps, same action at each.
    pub actions: bool,
    /// Same arguments in the same order.
    pub arguments: bool,
}

impl PlanMatch {
    /// Actions and arguments both right.
    pub fn full(&self) -> bool {
        self.actions && self.arguments
    }
}

/// Compares a predicted plan with the expert's.
pub fn compare_plans(predicted: &[Subgoal], expert: &[Subgoal]) -> PlanMatch {
    let actions = predicted.len() == expert.len()
        && predicted
            .iter()
            .zip(expert)
            .all(|(p, e)| p.action == e.action);
    let arguments = predicted
        .iter()
        .flat_map(|s| &s.args)
        .eq(expert.iter().flat_map(|s| &s.args));
    PlanMatch { actions, arguments }
}

/// Compares the plans the way the paper's reference code does: step by step over the
/// common prefix (Python's `zip`), ignoring whatever the longer plan has beyond it. An
/// empty prediction therefore matches any expert plan.
///
/// ```
/// use roblm::pipeline::eval::metrics::{compare_plans, compare_plans_zip};
/// use roblm::household::HouseholdAction::*;
/// use roblm::subgoal::Subgoal;
/// let expert = [Subgoal::new(GotoLocation, &["sink"]), Subgoal::new(CleanObject, &["cloth"])];
/// let short = [Subgoal::new(GotoLocation, &["sink"])];
/// assert!(compare_plans_zip(&short, &expert).full());
/// assert!(!compare_plans(&short, &expert).full());
/// ```
pub fn compare_plans_zip(predicted: &[Subgoal], expert: &[Subgoal]) -> PlanMatch {
    let pairs = || predicted.iter().zip(expert);
    PlanMatch {
        actions: pairs().all(|(p, e)| p.action == e.action),
        arguments: pairs().all(|(p, e)| p.args == e.args),
    }
}

/// A count of successes out of trials.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Rate {
    /// Successes.
    pub hits: usize,
    /// Trials.
    pub total: usize,
}

impl Rate {
    /// Adds one trial.
    pub fn add(&mut self, hit: bool) {
        self.total += 1;
        self.hits += usize::from(hit);
    }

    /// `hits / total`, 0 when there were no trials.
    pub fn value(&self) -> f64 {
        if self.total == 0 {
            0.0
        } else {
            self.hits as f64 / self.total as f64
        }
    }
}

/// Accuracy counts over many (prediction, expert) pairs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Accuracy {
    /// Action accuracy.
    pub actions: Rate,
    /// Argument accuracy.
    pub arguments: Rate,
    /// Full-plan accuracy.
    pub full: Rate,
    /// Per-action accuracy, over the expert's steps of each action.
    pub per_action: BTreeMap<String, Rate>,
    /// Zip-style action accuracy ([`compare_plans_zip`]).
    pub zip_actions: Rate,
    /// Zip-style argument accuracy.
    pub zip_arguments: Rate,
    /// Zip-style full-plan accuracy.
    pub zip_full: Rate,
}

impl Accuracy {
    /// Adds one sample.
    pub fn add(&mut self, predicted: &[Subgoal], expert: &[Subgoal]) {
        let m = compare_plans(predicted, expert);
        self.actions.add(m.actions);
        self.arguments.add(m.arguments);
        self.full.add(m.full());
        let z = compare_plans_zip(predicted, expert);
        self.zip_actions.add(z.actions);
        self.zip_arguments.add(z.arguments);
        self.zip_full.add(z.full());
        for (i, e) in expert.iter().enumerate() {
            self.per_action
                .entry(e.action.clone())
                .or_default()
                .add(predicted.get(i) == Some(e));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::household::HouseholdAction::{self, *};

    fn sg(a: HouseholdAction, args: &[&str]) -> Subgoal {
        Subgoal::new(a, args)
    }

    fn expert() -> Vec<Subgoal> {
        vec![
            sg(GotoLocation, &["countertop"]),
            sg(PickupObject, &["apple"]),
            sg(GotoLocation, &["sinkbasin"]),
            sg(CleanObject, &["apple"]),
        ]
    }

    #[test]
    fn identical_plans_match_fully() {
        let m = compare_plans(&expert(), &expert());
        assert!(m.actions && m.arguments && m.full());
    }

    #[test]
    fn a_wrong_argument_keeps_action_accuracy() {
        let mut p = expert();
        p[1].args[0] = "tomato".into();
        let m = compare_plans(&p, &expert());
        assert!(m.actions);
        assert!(!m.arguments);
    }

    #[test]
    fn a_wrong_action_keeps_argument_accuracy() {
        let mut p = expert();
        p[3].action = HeatObject.to_string();
        let m = compare_plans(&p, &expert());
        assert!(!m.actions);
        assert!(m.arguments);
    }

    #[test]
    fn a_missing_step_breaks_both_counts() {
        let p = &expert()[..3];
        let m = compare_plans(p, &expert());
        assert!(!m.actions && !m.arguments);
        let longer = [expert(), vec![sg(ToggleObject, &["desklamp"])]].concat();
        let m = compare_plans(&longer, &expert());
        assert!(!m.actions && !m.arguments);
    }

    #[test]
    fn arguments_are_compared_in_order_across_steps() {
        // Same multiset of arguments, different order.
        let p = vec![
            sg(GotoLocation, &["sinkbasin"]),
            sg(PickupObject, &["apple"]),
            sg(GotoLocation, &["countertop"]),
            sg(CleanObject, &["apple"]),
        ];
        assert!(!compare_plans(&p, &expert()).arguments);
        // A two-argument step: the count matters.
        let a = [sg(PutObject, &["apple", "fridge"])];
        let b = [sg(PutObject, &["apple"])];
        assert!(!compare_plans(&b, &a).arguments);
    }

    #[test]
    fn empty_prediction_against_empty_expert_is_right() {
        assert!(compare_plans(&[], &[]).full());
        assert!(!compare_plans(&[], &expert()).actions);
    }

    #[test]
    fn accuracy_counts_samples_and_per_action_positions() {
        let mut acc = Accuracy::default();
        acc.add(&expert(), &expert());
        let mut wrong = expert();
        wrong[0].args[0] = "diningtable".into();
        acc.add(&wrong, &expert());
        acc.add(&[], &expert());
        assert_eq!(acc.actions, Rate { hits: 2, total: 3 });
        assert_eq!(acc.arguments, Rate { hits: 1, total: 3 });
        assert_eq!(acc.full, Rate { hits: 1, total: 3 });
        // GotoLocation: 2 expert steps per sample; right 2 + 1 + 0 of 6.
        assert_eq!(acc.per_action["GotoLocation"], Rate { hits: 3, total: 6 });
        assert_eq!(acc.per_action["CleanObject"], Rate { hits: 2, total: 3 });
        assert!(!acc.per_action.contains_key("PutObject"));
    }

    #[test]
    fn zip_comparison_ignores_what_the_longer_plan_adds() {
        let short = &expert()[..2];
        assert!(compare_plans_zip(short, &expert()).full());
        let longer = [expert(), vec![sg(ToggleObject, &["desklamp"])]].concat();
        assert!(compare_plans_zip(&longer, &expert()).full());
        assert!(compare_plans_zip(&[], &expert()).full());
        // A difference inside the common prefix still counts, per step.
        let mut p = expert();
        p[2].args[0] = "bathtubbasin".into();
        let z = compare_plans_zip(&p[..3], &expert());
        assert!(z.actions && !z.arguments);
        p[0].action = PickupObject.to_string();
        assert!(!compare_plans_zip(&p, &expert()).actions);
        // A step with an extra argument differs even where the words agree so far.
        let a = [sg(PutObject, &["apple", "fridge"])];
        let b = [sg(PutObject, &["apple"])];
        assert!(!compare_plans_zip(&b, &a).arguments);
    }

    #[test]
    fn accuracy_counts_zip_matches_beside_the_strict_ones() {
        let mut acc = Accuracy::default();
        acc.add(&expert()[..2], &expert());
        acc.add(&expert(), &expert());
        assert_eq!(acc.full, Rate { hits: 1, total: 2 });
        assert_eq!(acc.zip_full, Rate { hits: 2, total: 2 });
        assert_eq!(acc.zip_actions, Rate { hits: 2, total: 2 });
    }

    #[test]
    fn a_rate_without_trials_is_zero() {
        assert_eq!(Rate::default().value(), 0.0);
        let mut r = Rate::default();
        r.add(true);
        r.add(false);
        assert_eq!(r.value(), 0.5);
    }
}
