//! The household domain the crate ships (`domains/household/domain.pddl`, ALFRED's
//! predicates and actions): its text, parsed once, the type objects it declares as
//! constants (problems must not declare them again), and the parts every problem of it
//! shares (the cost function, location distances, the metric).

use std::sync::OnceLock;

use crate::pddl::ast::{
    Condition, FunctionTerm, InitElement, Metric, MetricDirection, Name, NumericExpr, Problem,
    Span, Term, TypedName,
};
use crate::pddl::Domain;

/// The household domain's PDDL text (shipped in the crate).
pub fn domain_text() -> &'static str {
    include_str!("../../domains/household/domain.pddl")
}

/// Type objects the domain declares as constants.
pub const DOMAIN_CONSTANTS: [&str; 5] = [
    "SinkBasinType",
    "MicrowaveType",
    "FridgeType",
    "KnifeType",
    "ButterKnifeType",
];

/// The household domain, parsed once (the error is the parser's message).
pub fn domain() -> Result<Domain, String> {
    static DOMAIN: OnceLock<Result<Domain, String>> = OnceLock::new();
    DOMAIN
        .get_or_init(|| {
            crate::pddl::parse_domain(domain_text(), "domains/household/domain.pddl")
                .map_err(|e| e.to_string())
        })
        .clone()
}

/// `(totalCost)`, the function the household domain's metric minimises.
pub fn total_cost() -> FunctionTerm {
    FunctionTerm {
        function: Name::new("totalCost"),
        args: Vec::new(),
        span: Span::default(),
    }
}

/// `(= (distance a b) d)` for every ordered pair of `locations`, `d = distance(a, b)`.
pub fn distances(locations: &[String], distance: impl Fn(usize, usize) -> f64) -> Vec<InitElement> {
    let mut out = Vec::with_capacity(locations.len() * locations.len());
    for (a, from) in locations.iter().enumerate() {
        for (b, to) in locations.iter().enumerate() {
            out.push(InitElement::FunctionValue(
                FunctionTerm {
                    function: Name::new("distance"),
                    args: vec![
                        Term::Const(Name::new(from.as_str())),
                        Term::Const(Name::new(to.as_str())),
                    ],
                    span: Span::default(),
                },
                distance(a, b),
            ));
        }
    }
    out
}

/// A problem of the household domain minimising `(totalCost)`.
pub fn problem(
    name: &str,
    objects: Vec<TypedName>,
    init: Vec<InitElement>,
    goal: Condition,
) -> Problem {
    Problem {
        name: Name::new(name),
        domain: Name::new("put_task"),
        domain_span: Span::default(),
        requirements: Vec::new(),
        objects,
        init,
        goal,
        metric: Some(Metric {
            direction: MetricDirection::Minimize,
            expr: NumericExpr::Function(total_cost()),
        }),
    }
}
