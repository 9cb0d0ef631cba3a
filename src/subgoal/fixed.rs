//! [`FixedProposer`]: a proposer that returns subgoal sequences given in advance.
//!
//! Useful to replay a known plan (an expert's, a cached model output) through the
//! planner, to script candidates in tests, or as the last resort of a chain of proposers.

use super::{
    format_plan, parse_plan, PlanParseError, Proposal, ProposalRequest, ProposerError, Subgoal,
    SubgoalProposer,
};

/// Proposes the same ranked candidates for every request: the first is the best, and
/// at most the request's `max_candidates` are returned.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FixedProposer {
    candidates: Vec<Vec<Subgoal>>,
}

impl FixedProposer {
    /// Candidates in rank order.
    pub fn new(candidates: Vec<Vec<Subgoal>>) -> Self {
        FixedProposer { candidates }
    }

    /// One candidate.
    pub fn single(subgoals: Vec<Subgoal>) -> Self {
        FixedProposer::new(vec![subgoals])
    }

    /// Candidates written as plan text (`0.GotoLocation(fridge) 1.PickupObject(apple)`),
    /// in rank order; the first text that does not parse is the error.
    pub fn from_texts<S: AsRef<str>>(texts: &[S]) -> Result<Self, PlanParseError> {
        let candidates = texts
            .iter()
            .map(|t| parse_plan(t.as_ref()))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(FixedProposer::new(candidates))
    }

    /// The candidates, in rank order.
    pub fn candidates(&self) -> &[Vec<Subgoal>] {
        &self.candidates
    }
}

impl SubgoalProposer for FixedProposer {
    fn name(&self) -> &str {
        "fixed"
    }

    fn propose(&self, request: &ProposalRequest) -> Result<Vec<Proposal>, ProposerError> {
        Ok(self
            .candidates
            .iter()
            .take(request.max_candidates)
            .enumerate()
            .map(|(rank, subgoals)| Proposal {
                subgoals: subgoals.clone(),
                score: -(rank as f64),
                text: format_plan(subgoals),
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn request(max_candidates: usize) -> ProposalRequest {
        ProposalRequest {
            goal: "chill an apple".into(),
            context: String::new(),
            scene_types: Vec::new(),
            max_candidates,
        }
    }

    #[test]
    fn returns_the_candidates_in_rank_order_up_to_the_limit() {
        let p = FixedProposer::from_texts(&[
            "0.GotoLocation(fridge) 1.CoolObject(apple)",
            "0.PickupObject(apple)",
            "0.GotoLocation(countertop)",
        ])
        .unwrap();
        let out = p.propose(&request(2)).unwrap();
        assert_eq!(out.len(), 2);
        assert_eq!(out[0].text, "0.GotoLocation(fridge) 1.CoolObject(apple)");
        assert_eq!(out[1].subgoals, p.candidates()[1]);
        assert!(out[0].score > out[1].score);
    }

    #[test]
    fn a_malformed_text_is_an_error() {
        assert!(
            FixedProposer::from_texts(&["0.GotoLocation(fridge", "0.PickupObject(apple)"]).is_err()
        );
    }
}
