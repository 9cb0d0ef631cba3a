//! [`FixedProposer`]: a proposer that returns candidates given in advance.
//!
//! Useful to replay a known plan (an expert's, a cached model output) through the
//! planner, to script candidates in tests, or as the last resort of a chain of proposers.
//! A candidate may carry the goal it serves (proposal text `GOAL ; PLAN`).

use super::{
    parse_proposal, Proposal, ProposalParseError, ProposalRequest, ProposerError, Subgoal,
    SubgoalProposer, SubgoalVocabulary,
};
use crate::goal::Goal;

/// Proposes the same ranked candidates for every request: the first is the best, and
/// at most the request's `max_candidates` are returned.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FixedProposer {
    candidates: Vec<(Option<Goal>, Vec<Subgoal>)>,
}

impl FixedProposer {
    /// Subgoal sequences in rank order, without goals.
    pub fn new(candidates: Vec<Vec<Subgoal>>) -> Self {
        FixedProposer {
            candidates: candidates.into_iter().map(|c| (None, c)).collect(),
        }
    }

    /// Candidates in rank order, each with the goal it serves (if any).
    pub fn with_goals(candidates: Vec<(Option<Goal>, Vec<Subgoal>)>) -> Self {
        FixedProposer { candidates }
    }

    /// One candidate.
    pub fn single(subgoals: Vec<Subgoal>) -> Self {
        FixedProposer::new(vec![subgoals])
    }

    /// Candidates written as proposal text (`0.GotoLocation(fridge) 1.CoolObject(apple)`,
    /// or with its goal: `isCool(apple) ; 0.GotoLocation(fridge) 1.CoolObject(apple)`),
    /// in rank order, verbs of `vocabulary`; the first text that does not parse is the
    /// error.
    pub fn from_texts<S: AsRef<str>>(
        texts: &[S],
        vocabulary: &SubgoalVocabulary,
    ) -> Result<Self, ProposalParseError> {
        let candidates = texts
            .iter()
            .map(|t| parse_proposal(t.as_ref(), vocabulary))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(FixedProposer { candidates })
    }

    /// The candidates' subgoals, in rank order.
    pub fn candidates(&self) -> Vec<&[Subgoal]> {
        self.candidates.iter().map(|(_, s)| s.as_slice()).collect()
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
            .map(|(rank, (goal, subgoals))| {
                let p = Proposal::new(subgoals.clone(), -(rank as f64));
                match goal {
                    Some(g) => p.with_goal(g.clone()),
                    None => p,
                }
            })
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::household::vocabulary;

    fn request(max_candidates: usize) -> ProposalRequest {
        ProposalRequest {
            goal: "chill an apple".into(),
            max_candidates,
            ..Default::default()
        }
    }

    #[test]
    fn a_proposer_failure_keeps_its_cause() {
        use std::error::Error as _;
        let cause = std::io::Error::new(std::io::ErrorKind::NotFound, "no model.safetensors");
        let e = ProposerError::failed(cause);
        assert_eq!(e.to_string(), "proposer failed: no model.safetensors");
        let source = e.source().expect("a source");
        let io = source
            .downcast_ref::<std::io::Error>()
            .expect("the io error");
        assert_eq!(io.kind(), std::io::ErrorKind::NotFound);
    }

    #[test]
    fn returns_the_candidates_in_rank_order_up_to_the_limit() {
        let p = FixedProposer::from_texts(
            &[
                "0.GotoLocation(fridge) 1.CoolObject(apple)",
                "isCool(apple) ; 0.PickupObject(apple)",
                "0.GotoLocation(countertop)",
            ],
            &vocabulary(),
        )
        .unwrap();
        let out = p.propose(&request(2)).unwrap();
        assert_eq!(out.len(), 2);
        assert_eq!(out[0].text, "0.GotoLocation(fridge) 1.CoolObject(apple)");
        assert_eq!(out[0].goal, None);
        assert_eq!(out[1].subgoals, p.candidates()[1]);
        assert_eq!(out[1].text, "isCool(apple) ; 0.PickupObject(apple)");
        assert_eq!(
            out[1].goal.as_ref().map(|g| g.to_string()).as_deref(),
            Some("isCool(apple)")
        );
        assert!(out[0].score > out[1].score);
    }

    #[test]
    fn a_malformed_text_is_an_error() {
        assert!(FixedProposer::from_texts(
            &["0.GotoLocation(fridge", "0.PickupObject(apple)"],
            &vocabulary()
        )
        .is_err());
        assert!(FixedProposer::from_texts(
            &["isCool(apple ; 0.PickupObject(apple)"],
            &vocabulary()
        )
        .is_err());
    }
}
