//! The household domain the crate ships (`domains/household/domain.pddl`, ALFRED's
//! predicates and actions): its text, parsed once, and the type objects it declares as
//! constants (problems must not declare them again).

use std::sync::OnceLock;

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
