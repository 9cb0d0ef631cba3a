//! Action and plan costs: one integer type for the ground task, the searches, the
//! heuristics and every plan a solver returns.
//!
//! A task states its costs as PDDL numbers (`(increase (total-cost) (len ?a ?b))` with
//! `(= (len s m) 4)`). Grounding turns each into a [`Cost`] with [`action_cost`], which
//! refuses what an integer search cannot represent exactly, as Fast Downward does:
//! fractional costs (`0.4`), negative ones, and costs above [`MAX_ACTION_COST`]. The bound
//! keeps every sum the search forms exact: a plan of fewer than 2^32 steps (far more than
//! any search can store) never reaches `u64::MAX`, which the heuristics reserve for
//! "unreachable". Heuristic sums, which may count an action many times, use
//! [`capped_add`] so that a large estimate never turns into a false dead end.
//!
//! ```
//! use roblm::task::cost::{action_cost, capped_add, plan_cost, CostError, INFINITE, MAX_ACTION_COST};
//!
//! assert_eq!(action_cost(4.0), Ok(4));
//! assert_eq!(action_cost(0.4), Err(CostError::Fractional(0.4)));
//! assert_eq!(action_cost(1e20), Err(CostError::TooLarge(1e20)));
//! assert_eq!(plan_cost([MAX_ACTION_COST, MAX_ACTION_COST]), Some(2 * MAX_ACTION_COST));
//! assert_eq!(plan_cost([u64::MAX, 1]), None);
//! assert_eq!(capped_add(INFINITE - 1, 5), INFINITE - 1);
//! ```

/// A cost: a whole number.
pub type Cost = u64;

/// The largest cost one action may have: 2^32 - 1.
pub const MAX_ACTION_COST: Cost = u32::MAX as Cost;

/// The value heuristics use for "unreachable"; no finite sum reaches it.
pub const INFINITE: Cost = Cost::MAX;

/// Why a stated number is not an action cost.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CostError {
    /// Not a whole number (`0.4`).
    #[error("{0} is not a whole number: only integer action costs are supported")]
    Fractional(f64),
    /// Below zero.
    #[error("{0} is negative: action costs must be at least 0")]
    Negative(f64),
    /// Above [`MAX_ACTION_COST`].
    #[error("{0} is larger than the largest supported action cost, {MAX_ACTION_COST}")]
    TooLarge(f64),
    /// Not a number at all (a division by zero).
    #[error("{0} is not a finite number")]
    NotFinite(f64),
}

/// The [`Cost`] of a stated number, exactly, or why it cannot be one.
pub fn action_cost(x: f64) -> Result<Cost, CostError> {
    if !x.is_finite() {
        return Err(CostError::NotFinite(x));
    }
    if x < 0.0 {
        return Err(CostError::Negative(x));
    }
    if x.fract() != 0.0 {
        return Err(CostError::Fractional(x));
    }
    if x > MAX_ACTION_COST as f64 {
        return Err(CostError::TooLarge(x));
    }
    // A whole number in 0..=2^32-1: the conversion is exact.
    Ok(x as Cost)
}

/// A plan cost computed elsewhere (the validator's, in floating point) as a [`Cost`]:
/// `None` unless it is a whole number from 0 to `Cost::MAX`.
pub fn whole(x: f64) -> Option<Cost> {
    // 2^64 is exactly representable; `Cost::MAX` is not, and rounds up to it.
    (x >= 0.0 && x.fract() == 0.0 && x < Cost::MAX as f64).then_some(x as Cost)
}

/// The sum of a plan's action costs; `None` when it does not fit (never wraps).
pub fn plan_cost(costs: impl IntoIterator<Item = Cost>) -> Option<Cost> {
    costs.into_iter().try_fold(0, Cost::checked_add)
}

/// `a + b` for heuristic estimates: saturates one below [`INFINITE`], so a large finite
/// estimate stays finite.
#[inline]
pub fn capped_add(a: Cost, b: Cost) -> Cost {
    if a == INFINITE || b == INFINITE {
        return INFINITE;
    }
    a.saturating_add(b).min(INFINITE - 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stated_numbers_become_costs_or_are_refused() {
        assert_eq!(action_cost(0.0), Ok(0));
        assert_eq!(action_cost(4294967295.0), Ok(MAX_ACTION_COST));
        assert_eq!(
            action_cost(4294967296.0),
            Err(CostError::TooLarge(4294967296.0))
        );
        assert_eq!(action_cost(-1.0), Err(CostError::Negative(-1.0)));
        assert!(matches!(
            action_cost(f64::NAN),
            Err(CostError::NotFinite(_))
        ));
        assert_eq!(
            action_cost(f64::INFINITY),
            Err(CostError::NotFinite(f64::INFINITY))
        );
        assert_eq!(action_cost(2.5), Err(CostError::Fractional(2.5)));
    }

    #[test]
    fn sums_never_wrap() {
        assert_eq!(plan_cost([]), Some(0));
        assert_eq!(
            plan_cost([10_000_000_000_000_000_000, 10_000_000_000_000_000_000]),
            None
        );
        assert_eq!(capped_add(INFINITE, 0), INFINITE);
        assert_eq!(capped_add(3, 4), 7);
        assert_eq!(capped_add(u64::MAX - 2, u64::MAX - 2), INFINITE - 1);
        assert_eq!(whole(6.0), Some(6));
        assert_eq!(whole(1.2), None);
        assert_eq!(whole(2e19), None);
        assert_eq!(whole(-1.0), None);
    }
}
